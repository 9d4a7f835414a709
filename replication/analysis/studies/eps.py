"""epsilon of Lemma 1: RMS_xy against eps on the three paths."""

from __future__ import annotations

import pandas as pd

from .common import StudySummary, failures_text, fixed_text
from .plotting import by_param, default_of

KEY = "controller.kinematic.eps"


def summarize(df: pd.DataFrame) -> StudySummary:
    fig, _ = by_param(df, KEY)
    ok = df[df.status == "ok"]
    d0 = default_of(KEY, df)
    parts = []
    for traj, g in ok.groupby("trajectory_name"):
        best = g.loc[g.RMS_xy.idxmin()]
        at = g[g[KEY] == d0].RMS_xy
        above = f", {100 * (at.iloc[0] / best.RMS_xy - 1):.0f} % above it at {d0:g}" if len(at) else ""
        parts.append(f"{traj} at {best[KEY]:g} ({best.RMS_xy:.3f} m{above})")
    text = f"Lowest RMS_xy at epsilon = {'; '.join(parts)} (Table 2: {d0:g}). {failures_text(df, 'diverged')}."
    caption = (
        f"RMS_xy against epsilon of Lemma 1 (one epsilon for Theorems 1 and 2; dotted: Table 2's {d0:g}), one panel "
        f"per path, the strip above each for runs that diverged ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
