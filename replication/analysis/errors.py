"""The per-cell error band, measured on each run's own refinement and seeds (band.py says how it is used).

For every run of a set (the 54 table cells of a reading, or the cells a factor of the search changes), and
for every feature the claims compare (features.py), one row:

    value      the feature of the run as configured (its step h, its seed: the table's run)
    ref        the same run at h / REFINEMENT, the converged reference (measured, not derived from an assumed
               order: the non-smooth sig^(1/2), sat and sampled-noise terms break RK4's order); a reading
               with its own integrator (the digital one: the exponential integrator at the sample period)
               refines that integrator's step, the controller's sample period unchanged
    step_err   |value - ref|
    s<seed>    the feature on each seed of band.SEEDS (NaN for a seed not run: the alternative readings'
               cells run the first band.ALTERNATIVE_SEEDS of them), paired across cells by seed
    record_dt  the record interval [s] (a settling time's resolution)

The variations are made on the validated parameters (dataclasses.replace of RunParams.sim.step and
RunParams.seed), never by composing override strings again.  Every run goes through the run store
(store.py), so the reading search and the convergence study find the runs they share.

    python -m replication errors [--reading default] [--out results/band.csv]      # the 54 cells of a reading

The cells each alternative reading changes are measured by alternative_band.py, apart, so that the core's
band depends on neither the reading factors nor the sensitivity table's variants.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys

import pandas as pd

from ..engine.params import RunParams
from ..outputs import write_text
from ..running.compose import cell_key, compose_all, table_overrides
from .band import BAND_CSV, KEY, REFINEMENT, SEED_COLS, SEEDS
from .store import features_of


def with_step(p: RunParams, h: float) -> RunParams:
    """The run ``p`` integrated at step h [s]."""
    return dataclasses.replace(p, sim=dataclasses.replace(p.sim, step=h))


def refined(p: RunParams, k: int = REFINEMENT) -> RunParams:
    """The run ``p`` with its integration step divided by k."""
    return with_step(p, p.sim.step / k)


def reseeded(p: RunParams, seed: int) -> RunParams:
    return dataclasses.replace(p, seed=seed)


def measure(
    runs: list[tuple[tuple, RunParams]],
    label: str,
    seeds: tuple[int, ...] = SEEDS,
    refinement: int = REFINEMENT,
    simulate=None,
) -> pd.DataFrame:
    """The error rows (module docstring) of runs [(cell key, parameters)]: each run, its step divided by
    ``refinement`` and its ``seeds`` (the others' columns NaN); ``simulate`` (parameters -> features, the
    run store's features_of by default)."""
    params = [p for _, p in runs]
    asked = params + [refined(p, refinement) for p in params] + [reseeded(p, s) for p in params for s in seeds]
    feats = (simulate or features_of)(asked, label=label)
    n = len(runs)
    rows = []
    for i, (key, p) in enumerate(runs):
        base, ref = feats[i], feats[n + i]
        per_seed = dict(zip(seeds, feats[2 * n + i * len(seeds) : 2 * n + (i + 1) * len(seeds)]))
        # a seed that diverged: every feature infinite (no comparison with this cell is decided)
        per_seed = {s: {f: math.inf for f in base} if math.isnan(g["RMS_xy"]) else g for s, g in per_seed.items()}
        for f in sorted(set(base) | set(ref)):
            x, r = base.get(f, math.nan), ref.get(f, math.nan)
            rows.append(
                dict(zip(KEY, key))
                | {"feature": f, "value": x, "ref": r, "step_err": _step_err(x, r)}
                | {f"s{s}": per_seed[s].get(f, math.nan) if s in per_seed else math.nan for s in SEEDS}
                | {"step": p.sim.step, "refinement": refinement, "record_dt": p.sim.record_dt, "seed": p.seed}
            )
    return pd.DataFrame(rows)


def _step_err(x: float, ref: float) -> float:
    """|x - ref|; 0 where both are the same (infinite: never settles at either step), infinite where only one
    is finite (a run that settles or diverges at one step only)."""
    if x == ref:
        return 0.0
    return abs(x - ref) if math.isfinite(x) and math.isfinite(ref) else math.inf


def reading_cells(reading: str = "default") -> list[tuple[tuple, RunParams]]:
    """The 54 table cells of a reading: (cell key, validated parameters)."""
    extra = [] if reading == "default" else [f"reading={reading}"]
    return [(cell_key(c), RunParams.from_cfg(c)) for c in compose_all(table_overrides(extra))]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reading", default="default", help="a conf/reading option: its 54 table cells")
    ap.add_argument("--out", default=None)
    ap.add_argument("--seeds", type=int, default=len(SEEDS), help="how many of band.SEEDS (a quick check: fewer)")
    ap.add_argument("--refinement", type=int, default=REFINEMENT, help="the reference step is h / this")
    a = ap.parse_args(argv)
    E = measure(reading_cells(a.reading), f"band {a.reading}", SEEDS[: a.seeds], a.refinement)
    out = a.out or band_path(a.reading)
    write_text(out, E.to_csv(index=False, float_format="%.9g"))
    print(summary(E), file=sys.stderr)
    return 0


def band_path(reading: str) -> str:
    """Where the band of a reading's 54 cells is written: results/band.csv for the defaults."""
    return BAND_CSV if reading == "default" else f"results/{reading}/band.csv"


def summary(E: pd.DataFrame) -> str:
    """One line per feature: the median and largest relative step error and seed sd over the cells."""
    lines = []
    for f, g in E.groupby("feature"):
        ref = g.value.abs()
        step = (g.step_err / ref).replace(math.inf, math.nan)
        sd = g[[c for c in SEED_COLS if c in g]].std(axis=1, ddof=1) / ref
        lines.append(
            f"{f:13s} step err median {100 * step.median():.3g} % max {100 * step.max():.3g} %; "
            f"seed sd median {100 * sd.median():.3g} % max {100 * sd.max():.3g} %"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
