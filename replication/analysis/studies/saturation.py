"""Input saturation (beyond the paper): RMS against the armature-voltage limit."""

from __future__ import annotations

import math

import pandas as pd

from ...paper import STRATEGIES
from ...style import name
from .common import StudySummary, failures_text, fixed_text
from .plotting import by_param

KEY = "sim.u_max"
NONE_AT = 100.0  # [V] where "no limit" is drawn on the log axis
SAME = 0.01  # a relative change of RMS_xy below this is "unchanged"


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    plotted = df.assign(**{KEY: df[KEY].replace(math.inf, NONE_AT)})
    fig, axes = by_param(plotted, KEY, logx=True)
    limits = sorted(v for v in df[KEY].unique() if math.isfinite(v))
    for a in axes:
        a.set_xticks([*limits, NONE_AT], [f"{v:g}" for v in limits] + ["none"])
    peak = ok[ok[KEY] == math.inf].pivot_table(index="strategy", columns="trajectory_name", values="u_peak")
    rms = ok.pivot_table(index=["trajectory_name", "strategy"], columns=KEY, values="RMS_xy")
    lim = 12.0 if 12.0 in limits else limits[len(limits) // 2]
    change = (rms[lim] / rms[math.inf] - 1).unstack()
    per_path = []
    for traj, row in change.iterrows():
        same = [c for c in STRATEGIES if abs(row[c]) < SAME]
        moved = [f"{name(c)} {100 * row[c]:+.0f} %" for c in STRATEGIES if c not in same]
        per_path.append(
            f"{traj}: "
            + ", ".join(moved + ([f"{'/'.join(name(c) for c in same)} within {100 * SAME:g} %"] if same else []))
        )
    text = (
        "Peak |u| without a limit [V]: "
        + "; ".join(name(c) + " " + ", ".join(f"{t} {peak.loc[c, t]:.0f}" for t in peak.columns) for c in STRATEGIES)
        + f". RMS_xy with a {lim:g} V limit against none: "
        + "; ".join(per_path)
        + f". {failures_text(df, 'diverged')}."
    )
    caption = (
        f"RMS_xy against the armature-voltage limit u_max (log axis; 'none': no limit, the paper's runs), one panel "
        f"per path, the strip above each for runs that diverged ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
