"""Step-convergence study that fixes the default integration step (deviation D-STEP).

    python -m replication convergence [--steps 2e-3 1e-3 5e-4 2.5e-4 1.25e-4]

Runs all 54 table cells at each step h and compares each RMS with the run at h/2.  The criterion of the
simulation-core issue: the default step is the largest h for which every RMS_xy and RMS_theta of the 54
runs changes by less than 1 % when h is halved.  Prints one line per step and writes
``results/convergence.csv`` (one row per run and step).
"""

from __future__ import annotations

import argparse
import math
import sys

import pandas as pd

from ..engine.result import run_name
from ..engine.sim_params import SimParams
from ..outputs import write_text
from ..paper import cells
from .errors import reading_cells, with_step
from .store import features_of

TOLERANCE = 0.01
# the RMS values reported per step (whole run, after convergence, in and before the window)
FEATURES = ["RMS_xy", "RMS_theta", "steady_xy", "steady_theta", "win_err", "win_theta", "pre_err"]


def study(steps: list[float], workers: int = 2) -> pd.DataFrame:
    """One row per table cell and step h of ``steps``: the cell's run (the default reading) with its step
    replaced by h (the validated parameters, errors.with_step)."""
    runs = reading_cells()
    rows = []
    for h in steps:
        params = [with_step(p, h) for _, p in runs]
        feats = features_of(params, workers, f"convergence h = {h:g} s")
        for (key, _), f in zip(runs, feats):
            rows.append(
                {
                    "run": run_name(*key),
                    **dict(zip(("trajectory", "strategy", "speed", "neso"), key)),
                    "step": h,
                    "default": h == SimParams().step,
                    "diverged": math.isnan(f["RMS_xy"]),
                    **{k: f.get(k, math.nan) for k in FEATURES},
                }
            )
    # rows in the tables' cell order (the sweep's job order is Hydra's, alphabetical for glob(*))
    order = {run_name(*c): i for i, c in enumerate(cells())}
    df = pd.DataFrame(rows)
    df = df.iloc[sorted(range(len(df)), key=lambda i: (-df.step.iloc[i], order[df.run.iloc[i]]))].reset_index(drop=True)
    wide = df.pivot(index="run", columns="step")
    out = []
    for a, b in zip(steps[:-1], steps[1:]):
        for m in ("RMS_xy", "RMS_theta"):
            rel = (wide[(m, a)] - wide[(m, b)]).abs() / wide[(m, b)].abs()
            df.loc[df.step == a, f"rel_change_{m}"] = df.loc[df.step == a, "run"].map(rel).values
        per_run = df.loc[df.step == a].set_index("run")[["rel_change_RMS_xy", "rel_change_RMS_theta"]]
        per_run = per_run.fillna(math.inf).max(axis=1)  # a diverged run (NaN) never counts as converged
        out.append((a, b, float(per_run.max()), per_run.idxmax()))
    for a, b, worst, run in out:
        verdict = "converged" if worst < TOLERANCE else "not converged"
        if math.isinf(worst):
            verdict = "diverged at one of the two steps"
        print(f"h = {a:.4g} s -> h/2 = {b:.4g} s: worst relative RMS change {100 * worst:.3f} % ({run}) {verdict}")
    ok = [a for a, _, worst, _ in out if worst < TOLERANCE]
    print(f"largest step meeting the {100 * TOLERANCE:.0f} % criterion: {max(ok) if ok else 'none'}")
    return df


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=float, nargs="+", default=[2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4])
    ap.add_argument("--out", default="results/convergence.csv")
    a = ap.parse_args(argv)
    df = study(sorted(a.steps, reverse=True))
    write_text(a.out, df.to_csv(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
