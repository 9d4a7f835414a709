"""Shared fixtures: configs composed with Hydra's compose API (GlobalHydra cleared around each use)."""
from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from replication.catalog import CONF_DIR
from replication.params import RunParams


@pytest.fixture
def compose_cfg():
    """compose_cfg(*overrides) -> DictConfig of conf/config.yaml with the overrides applied."""

    def _compose(*overrides: str):
        GlobalHydra.instance().clear()
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose("config", overrides=list(overrides))
        GlobalHydra.instance().clear()
        return cfg

    return _compose


@pytest.fixture
def params_of(compose_cfg):
    """params_of(*overrides) -> validated RunParams."""
    return lambda *o: RunParams.from_cfg(compose_cfg(*o))
