"""NESO bandwidth omega0 under the force disturbance."""

from __future__ import annotations

import pandas as pd

from ...paper import STRATEGIES
from ...style import name
from .common import StudySummary, failures_text, fixed_text
from .plotting import by_param, default_of

KEY = "observer.omega0"


def summarize(df: pd.DataFrame) -> StudySummary:
    fig, _ = by_param(df, KEY, logx=True)
    ok = df[df.status == "ok"]
    g = ok.groupby(["strategy", KEY]).RMS_xy.mean().unstack()
    failed = df[df.status == "failed"].groupby([KEY, "strategy"]).size()
    runs_per = df.groupby([KEY, "strategy"]).size()
    text = (
        "Mean RMS_xy over the paths [m] by omega0: "
        + "; ".join(
            name(c) + " " + ", ".join(f"{w:g}: {v:.3f}" for w, v in g.loc[c].dropna().items())
            for c in STRATEGIES
            if c in g.index
        )
        + ". Diverged: "
        + (", ".join(f"{name(c)} at {w:g} ({n} of {runs_per[(w, c)]})" for (w, c), n in failed.items()) or "none")
        + f" ({failures_text(df, 'diverged')})."
    )
    caption = (
        f"RMS_xy against the NESO bandwidth omega0 (log axis; dotted: the default {default_of(KEY, df):g} rad/s), one "
        f"panel per path, the strip above each for runs that diverged ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
