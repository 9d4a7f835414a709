"""Shared fixtures: configs composed with Hydra's compose API (GlobalHydra cleared around each use, in
replication.compose)."""

from __future__ import annotations

import pytest

from replication.engine.params import RunParams
from replication.running.compose import compose_all


@pytest.fixture
def compose_cfg():
    """compose_cfg(*overrides) -> DictConfig of conf/config.yaml with the overrides applied."""
    return lambda *overrides: compose_all([list(overrides)])[0]


@pytest.fixture
def params_of(compose_cfg):
    """params_of(*overrides) -> validated RunParams."""
    return lambda *o: RunParams.from_cfg(compose_cfg(*o))
