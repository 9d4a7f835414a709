"""Shared helpers: Hydra composition (GlobalHydra cleared around each use) and error-to-pose maps."""
from __future__ import annotations

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from replication.batch import CONF_DIR
from replication.params import RunParams
from replication.trajectory import reference


@pytest.fixture
def compose_cfg():
    """compose_cfg(*overrides) -> DictConfig of conf/config.yaml with the overrides applied."""

    def _compose(*overrides: str):
        GlobalHydra.instance().clear()
        with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
            cfg = compose("config", overrides=list(overrides))
        GlobalHydra.instance().clear()
        return cfg

    return _compose


@pytest.fixture
def params_of(compose_cfg):
    """params_of(*overrides) -> validated RunParams."""
    return lambda *o: RunParams.from_cfg(compose_cfg(*o))


def pose_for_error(e, kernel, t: float = 0.0) -> np.ndarray:
    """Robot pose q with R(theta)(q_ref(t) - q) = e, i.e. the inverse of eq. (14)."""
    xr, yr, thr, _, _ = reference(t, kernel)
    th = thr - e[2]
    c, s = np.cos(th), np.sin(th)
    return np.array([xr - (c * e[0] - s * e[1]), yr - (s * e[0] + c * e[1]), th])
