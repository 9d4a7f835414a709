"""Run many configurations in one process: the 54 cells of Tables 3-8, or any list of override sets.

    python -m replication.batch                       # the 54 table runs -> results/runs/<run_name>/result.npz
    python -m replication.batch --experiment circle   # the 18 runs of conf/experiment/circle.yaml
    python -m replication.batch --workers 2 sim.step=1e-4

One process compiles the loop once and runs the jobs on threads (the compiled loop releases the GIL),
which is what makes the full replication take seconds.  Every config is composed and validated
before the first simulation starts.  ``python -m replication.simulate -m ...`` (Hydra multirun) runs
the same jobs one process per job and writes the same files.
"""
from __future__ import annotations

import argparse
import itertools
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import OmegaConf

from .params import RunParams
from .result import SimResult
from .simulation import SimulationDiverged, run_params

CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")
STRATEGIES = ("group2", "group1", "proposed")        # column order of Tables 3-8
# the paper's three speeds per path, from conf/trajectory/<path>.yaml (the single source)
SPEEDS = {t: tuple(float(v) for v in OmegaConf.load(Path(CONF_DIR) / "trajectory" / f"{t}.yaml").speeds)
          for t in ("circle", "eight", "square")}
TABLE = {("circle", False): 3, ("eight", False): 4, ("square", False): 5,
         ("circle", True): 6, ("eight", True): 7, ("square", True): 8}


def experiment_overrides(name: str, extra: list[str] | tuple[str, ...] = (), group: str = "experiment") -> list[list[str]]:
    """One override list per job of ``conf/<group>/<name>.yaml``: the product of its
    ``hydra.sweeper.params`` (what ``-m`` would launch), or the union of its ``experiment_runs``."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[f"+{group}={name}", *extra], return_hydra_config=True)
    GlobalHydra.instance().clear()
    if "experiment_runs" in cfg:
        return [o for sub in cfg.experiment_runs for o in experiment_overrides(str(sub), extra, group)]
    params = cfg.hydra.sweeper.params or {}
    keys = list(params)
    grid = itertools.product(*[_sweep_values(str(params[k])) for k in keys])
    return [[f"+{group}={name}", *(f"{k}={v}" for k, v in zip(keys, values)), *extra] for values in grid]


def _sweep_values(spec: str) -> list[str]:
    """The values of one sweep parameter, parsed by Hydra's own override grammar (lists, range(), ...)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    ov = OverridesParser.create().parse_override(f"k={spec}")
    if not ov.is_sweep_override():
        return [spec]
    return list(ov.sweep_string_iterator())


def table_overrides(extra: list[str] | tuple[str, ...] = ()) -> list[list[str]]:
    """The 54 runs of Tables 3-8 (Section 4.4 = the circle, eight and square experiments)."""
    return experiment_overrides("rms", extra)


def cell_key(cfg) -> tuple[str, str, float, bool]:
    """(trajectory, strategy, speed, neso) of a composed config: the table cell it fills."""
    return str(cfg.trajectory.name), str(cfg.controller.name), float(cfg.speed), bool(cfg.neso)


def compose_all(override_sets: list[list[str]]) -> list:
    """Compose (and so type-check) one config per override set with Hydra's compose API."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfgs = [compose("config", overrides=list(o)) for o in override_sets]
    GlobalHydra.instance().clear()
    return cfgs


def run_many(cfgs: list, workers: int = 2, keep_going: bool = False) -> list[SimResult | SimulationDiverged]:
    """Validate every config first (ConfigError before any run), then simulate on ``workers`` threads.

    With ``keep_going`` a diverged run is returned as its SimulationDiverged instead of raising.
    """
    params = [RunParams.from_cfg(c) for c in cfgs]
    labels = [str(c.run_name) for c in cfgs]

    def one(pl):
        try:
            return run_params(*pl)
        except SimulationDiverged as exc:
            if keep_going:
                return exc
            raise

    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(one, zip(params, labels)))


def warm() -> None:
    """Compile every compiled loop once, so that parallel Make recipes only read the numba cache."""
    from . import theory

    run_many(compose_all([[f"controller={c}", "sim.laps=0.002"] for c in STRATEGIES]), workers=1)
    theory.kinematic_run(theory.with_kinematic(), (0.1, 0.1, 0.1), 0.01)
    theory.reach_times(theory.with_dynamic(), 0.05, 1e-3)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--experiment", default="rms", help="conf/experiment/<name>.yaml (default: all 54 table runs)")
    ap.add_argument("--warm", action="store_true",
                    help="only compile (fill the numba cache) with one short run of every loop, then exit")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides applied to every run")
    a = ap.parse_args(argv)
    if a.warm:
        warm()
        return 0
    cfgs = compose_all(experiment_overrides(a.experiment, a.overrides))
    results = run_many(cfgs, a.workers)
    for cfg, res in zip(cfgs, results):
        res.save(Path(cfg.out_dir) / cfg.run_name / "result.npz")
        print(f"{cfg.run_name:40s} RMS_xy = {res.metrics['RMS_xy']:.5f}  RMS_theta = {res.metrics['RMS_theta']:.5f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
