"""How fast the simulations run on this machine (``make bench``): prints its figures, writes nothing.

    python -m replication bench

1. the first call of the compiled loop: its compilation, or its load from the cache folder;
2. the compiled loop alone (no Python around it) on the 54 table runs, best of 3: nanoseconds per RK4
   step (four closed-loop evaluations) for each strategy;
3. the 54 runs of Tables 3-8 as ``make results`` runs them (composition, validation, simulation, on 1 and
   on 2 threads): wall time.

Timings are only as good as the machine is idle: run it alone.  No test depends on them.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from .engine.params import RunParams
from .running.batch import run_many
from .running.compose import compose_all, table_overrides


def _loop_alone(params: list[RunParams]) -> dict[str, float]:
    """{strategy: ns per RK4 step of integrate() alone}, best of 3 rounds over the strategy's runs."""
    from .engine.simulation import initial_state, integrate, measurement_noise
    from .model.disturbance import noise_sequence

    jobs = []
    for p in params:
        k, h = p.kernel(), p.sim.step
        n = round(p.duration / h)
        hold, record, sample = (
            round(x / h) for x in (p.disturbance.sample_time, p.sim.record_dt, p.digital.sample_time)
        )
        noise = noise_sequence(p, p.duration)
        jobs.append(
            (p.controller.name, n, (initial_state(p, k), k, noise, hold, h, n, record, measurement_noise(p), sample))
        )
    best: dict[str, float] = {}
    for _ in range(3):
        for name in sorted({j[0] for j in jobs}):
            t = steps = 0
            for who, n, args in jobs:
                if who == name:
                    t0 = time.perf_counter()
                    integrate(*args)
                    t, steps = t + time.perf_counter() - t0, steps + n
            best[name] = min(best.get(name, float("inf")), 1e9 * t / steps)
    return best


def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    print(f"machine: {os.cpu_count()} cores (figures are wall times: run alone)")
    t0 = time.perf_counter()
    run_many(compose_all([["sim.laps=0.001"]]), 1)
    print(f"first call of the compiled loop (compilation, or load from the cache): {time.perf_counter() - t0:.1f} s")

    overrides = table_overrides()
    params = [RunParams.from_cfg(c) for c in compose_all(overrides)]
    per_step = _loop_alone(params)
    print(
        "compiled loop alone, best of 3: " + ", ".join(f"{k} {v:.0f} ns" for k, v in per_step.items()) + " per RK4 step"
    )

    for workers in (1, 2):
        t0 = time.perf_counter()
        results = run_many(compose_all(overrides), workers)
        wall = time.perf_counter() - t0
        steps = sum(r.metrics["steps"] for r in results)
        print(f"the {len(results)} table runs ({steps:,} RK4 steps) on {workers} thread(s): {wall:.1f} s wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
