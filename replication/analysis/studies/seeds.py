"""The spread of a study's runs over its disturbance seeds: the mean, sd and standard error per combination of
the other swept values, and which steps between neighbouring values the seeds do not explain.  Under the
force reading one seed's RMS moves by more than many effects (REPORT section 4's seed spread): a study that
sweeps seeds states its effects against this, never against a single run."""

from __future__ import annotations

import numpy as np
import pandas as pd

BEYOND = 2.0  # two means differ when they are further apart than this many standard errors of their difference


def seed_means(d: pd.DataFrame, keys: list[str], y: str) -> pd.DataFrame:
    """Per combination of ``keys``: the mean of y over the seeds, its sample sd, the number of seeds and the
    standard error of the mean (sd / sqrt(n); NaN with one seed)."""
    g = d.groupby(keys)[y]
    out = pd.DataFrame({"mean": g.mean(), "sd": g.std(ddof=1), "n": g.size()})
    return out.assign(se=out.sd / np.sqrt(out.n)).reset_index()


def seed_steps(x, mean, se) -> list[tuple[float, float, float, bool]]:
    """Per step between neighbouring values of x (sorted): (from, to, change of the mean, whether it
    exceeds BEYOND standard errors of the difference; never with a single seed, whose error is unknown)."""
    x, mean, se = (np.asarray(v, dtype=float) for v in (x, mean, se))
    out = []
    for i in range(len(x) - 1):
        diff, err = mean[i + 1] - mean[i], float(np.hypot(se[i], se[i + 1]))
        out.append((float(x[i]), float(x[i + 1]), float(diff), bool(np.isfinite(err) and abs(diff) > BEYOND * err)))
    return out
