"""NESO bandwidth omega0 under the force disturbance."""

from __future__ import annotations

import pandas as pd

from .common import StudySummary, by_param


def summarize(df: pd.DataFrame) -> StudySummary:
    fig = by_param(df, "observer.omega0", logx=True, fixed="force disturbance, NESO on")
    ok = df[df.status == "ok"]
    g = ok.groupby(["strategy", "observer.omega0"]).RMS_xy.mean().unstack()
    failed = df[df.status == "failed"].groupby("observer.omega0").size()
    text = (
        "Under the force reading, mean RMS_xy (circle, square) by omega0: "
        + "; ".join(f"{c} " + ", ".join(f"{w:g}: {v:.3f}" for w, v in g.loc[c].items()) for c in g.index)
        + ". Failed (diverged) "
        "jobs by omega0: " + (", ".join(f"{w:g}: {n}" for w, n in failed.items()) or "none") + "."
    )
    return StudySummary(fig, text)
