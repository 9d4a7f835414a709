"""Run many configurations in one process: the 54 cells of Tables 3-8, or any list of override sets.

    python -m replication batch                       # the 54 table runs -> results/runs/<run_name>/result.npz
    python -m replication batch --experiment circle   # the 18 runs of conf/experiment/circle.yaml
    python -m replication batch --workers 2 sim.step=1e-4

One process compiles the loop once and runs the jobs on threads (the compiled loop releases the GIL),
which is what makes the full replication take seconds.  Every config is composed and validated
before the first simulation starts.  ``python -m replication simulate -m ...`` (Hydra multirun) runs
the same jobs one process per job and writes the same files.
"""

from __future__ import annotations

import argparse
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult
from ..engine.simulation import SimulationDiverged, compile_loop, run_params
from ..outputs import require_writable
from ..paper import STRATEGIES
from .compose import compose_all, table_overrides


def run_many(
    cfgs: list, workers: int = 2, keep_going: bool = False, on_result=None
) -> list[SimResult | SimulationDiverged]:
    """Validate every config first (ConfigError before any run), then simulate them (simulate_many)."""
    params = [RunParams.from_cfg(c) for c in cfgs]
    return simulate_many(params, [str(c.run_name) for c in cfgs], workers, keep_going, on_result)


def simulate_many(
    params: list[RunParams], labels: list[str], workers: int = 2, keep_going: bool = False, on_result=None
) -> list[SimResult | SimulationDiverged]:
    """Simulate validated parameters on ``workers`` threads (the compiled loop releases the GIL).

    With ``keep_going`` a diverged run is returned as its SimulationDiverged instead of raising.
    ``on_result(i, result)`` is called in the worker thread as each run finishes (batch.main saves it
    there, so an interrupted batch keeps what it finished; the sweeps write their job's files there).
    """

    def one(i):
        try:
            res = run_params(params[i], labels[i])
        except SimulationDiverged as exc:
            if not keep_going:
                raise
            res = exc
        if on_result is not None:
            on_result(i, res)
        return res

    if params:
        compile_loop(params[0])  # here, in the main thread, where Ctrl-C can stop the compilation
    pool = ThreadPoolExecutor(max_workers=max(1, workers))
    try:
        results = list(pool.map(one, range(len(params))))
    except BaseException:  # Ctrl-C or a divergence: the running runs finish their files, no new run starts
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown()
    return results


def warm() -> None:
    """Compile the closed loop once, so that parallel Make recipes only read the numba cache (the proofs'
    reduced loops of analysis/theory.py are compiled by the one recipe that runs them)."""
    run_many(compose_all([[f"controller={c}", "sim.laps=0.002"] for c in STRATEGIES]), workers=1)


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
    cfgs = compose_all(table_overrides(a.overrides, a.experiment))

    def save(i, res):
        cfg = cfgs[i]
        res.save(Path(cfg.out_dir) / cfg.run_name / "result.npz")
        print(f"{cfg.run_name:40s} RMS_xy = {res.metrics['RMS_xy']:.5f}  RMS_theta = {res.metrics['RMS_theta']:.5f}")

    try:
        for out in {str(c.out_dir) for c in cfgs}:  # before any simulation: can the results be written?
            require_writable(out)
        run_many(cfgs, a.workers, on_result=save)
    except (ConfigError, SimulationDiverged) as exc:  # every config is validated before the first run
        print(f"error: {exc}", file=sys.stderr)
        return 2 if isinstance(exc, ConfigError) else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
