"""epsilon of Lemma 1: RMS_xy against eps on the three paths."""

from __future__ import annotations

import pandas as pd

from .common import StudySummary, by_param


def summarize(df: pd.DataFrame) -> StudySummary:
    fig = by_param(df, "controller.kinematic.eps", fixed="proposed, 0.5 m/s, NESO on")
    ok = df[df.status == "ok"]
    best = ok.loc[ok.groupby("trajectory_name").RMS_xy.idxmin()][
        ["trajectory_name", "controller.kinematic.eps", "RMS_xy"]
    ]
    text = (
        "Lowest RMS_xy at epsilon = "
        + ", ".join(f"{r.trajectory_name}: {r._2}" for r in best.itertuples())
        + " (Table 2: 0.5)."
    )
    return StudySummary(fig, text)
