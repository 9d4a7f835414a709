"""Hydra entry point: one closed-loop run per job, written to a fixed folder.

    python -m replication.simulate trajectory=eight speed=0.5 controller=proposed neso=true
    python -m replication.simulate -m controller=proposed,group1,group2 trajectory=circle,eight,square \
        speed=0.25,0.5,1.0 neso=false,true

Each job writes ``${out_dir}/${run_name}/result.npz`` (no timestamps), so Make can depend on it.
``run(cfg)`` is pure: config in, SimResult out; the decorated ``main`` only saves.
"""
from __future__ import annotations

from pathlib import Path

import hydra
from omegaconf import DictConfig

from .params import RunParams
from .result import SimResult
from .simulation import run_params


def run(cfg) -> SimResult:
    """Validate ``cfg`` (ConfigError before any simulation) and simulate it."""
    params = RunParams.from_cfg(cfg)
    return run_params(params, label=str(cfg.get("run_name", "")))


def result_path(cfg) -> Path:
    return Path(cfg.out_dir) / cfg.run_name / "result.npz"


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> None:
    res = run(cfg)
    path = res.save(result_path(cfg))
    print(f"{cfg.run_name}: RMS_xy = {res.metrics['RMS_xy']:.5f} m, RMS_theta = {res.metrics['RMS_theta']:.5f} rad -> {path}")


if __name__ == "__main__":
    main()
