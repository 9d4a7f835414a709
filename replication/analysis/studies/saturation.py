"""Input saturation (beyond the paper): RMS against the armature-voltage limit."""

from __future__ import annotations

import math

import pandas as pd

from .common import StudySummary, by_param


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"].copy()
    plotted = df.assign(**{"sim.u_max": df["sim.u_max"].replace(math.inf, 100.0)})
    fig = by_param(plotted, "sim.u_max", logx=True, fixed="top speed, NESO on, h = 1e-4 s")
    for a in fig.axes:
        a.set_xticks([6, 12, 24, 100], ["6", "12", "24", "none"])
    peak = ok[ok["sim.u_max"] == math.inf].pivot_table(index="strategy", columns="trajectory_name", values="u_peak")
    rms = ok.pivot_table(index=["strategy", "trajectory_name"], columns="sim.u_max", values="RMS_xy")
    text = (
        "Peak |u| without a limit [V]: "
        + "; ".join(f"{c} " + ", ".join(f"{t} {peak.loc[c, t]:.0f}" for t in peak.columns) for c in peak.index)
        + ". RMS_xy with a 12 V limit relative to none: "
        + "; ".join(f"{c} {t} {rms.loc[(c, t), 12.0] / rms.loc[(c, t), math.inf]:.2f}" for c, t in rms.index)
        + f". {int((df.status == 'failed').sum())} jobs failed."
    )
    return StudySummary(fig, text)
