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
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .catalog import STRATEGIES
from .compose import compose_all, experiment_overrides
from .params import ConfigError, RunParams
from .result import SimResult
from .simulation import SimulationDiverged, run_params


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
    ap.add_argument(
        "--warm",
        action="store_true",
        help="only compile (fill the numba cache) with one short run of every loop, then exit",
    )
    ap.add_argument("overrides", nargs="*", help="Hydra overrides applied to every run")
    a = ap.parse_args(argv)
    if a.warm:
        warm()
        return 0
    cfgs = compose_all(experiment_overrides(a.experiment, a.overrides))
    try:
        results = run_many(cfgs, a.workers)
    except (ConfigError, SimulationDiverged) as exc:   # every config is validated before the first run
        print(f"error: {exc}", file=sys.stderr)
        return 2 if isinstance(exc, ConfigError) else 1
    for cfg, res in zip(cfgs, results):
        res.save(Path(cfg.out_dir) / cfg.run_name / "result.npz")
        print(f"{cfg.run_name:40s} RMS_xy = {res.metrics['RMS_xy']:.5f}  RMS_theta = {res.metrics['RMS_theta']:.5f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
