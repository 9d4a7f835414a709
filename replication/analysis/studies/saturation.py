"""Input saturation (beyond the paper): RMS against the armature-voltage limit, "none" (no limit, the paper's
runs) in a narrow panel of its own right of the log axis."""

from __future__ import annotations

import math

import pandas as pd

from ...style import colour, name
from .common import StudySummary, failures_text, fixed_text, strategies
from .plotting import grid, lines, marker_of, side_panel, top_legend

KEY = "sim.u_max"
SAME = 0.01  # a relative change of RMS_xy below this is "unchanged"


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    present = strategies(df)
    limits = sorted(v for v in df[KEY].unique() if math.isfinite(v))
    trajs = sorted(df.trajectory_name.dropna().unique())
    fig, ax, strips = grid(1, len(trajs), 2.7)
    for j, traj in enumerate(trajs):
        a, d = ax[0, j], df[df.trajectory_name == traj]
        finite = d[d[KEY].map(math.isfinite)]
        lines(a, strips[0, j], finite, KEY, "RMS_xy", logx=True, first=j == 0)
        a.set_xticks(limits, [f"{v:g}" for v in limits])
        a.minorticks_off()
        none = side_panel(a, "right")
        nd = d[(d.status == "ok") & ~d[KEY].map(math.isfinite)]
        for c in present:
            r = nd[nd.strategy == c]
            none.plot([0.0] * len(r), r.RMS_xy, ls="", marker=marker_of(ok), ms=3, color=colour(c))
        none.set_xticks([0.0], ["none"])
        strips[0, j].set_title(traj)
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    peak = ok[ok[KEY] == math.inf].pivot_table(index="strategy", columns="trajectory_name", values="u_peak")
    rms = ok.pivot_table(index=["trajectory_name", "strategy"], columns=KEY, values="RMS_xy")
    lim = 12.0 if 12.0 in limits else limits[len(limits) // 2]
    change = (rms[lim] / rms[math.inf] - 1).unstack()
    per_path = []
    for traj, row in change.iterrows():
        same = [c for c in present if abs(row[c]) < SAME]
        moved = [f"{name(c)} {100 * row[c]:+.0f} %" for c in present if c not in same]
        per_path.append(
            f"{traj}: "
            + ", ".join(moved + ([f"{'/'.join(name(c) for c in same)} within {100 * SAME:g} %"] if same else []))
        )
    first = []
    for (traj, c), r in rms.iterrows():
        hit = [u for u in limits if abs(r[u] / r[math.inf] - 1) >= SAME]
        first.append(f"{name(c)} {traj} {max(hit):g} V" if hit else f"{name(c)} {traj} none")
    text = (
        "Peak |u| without a limit [V]: "
        + "; ".join(name(c) + " " + ", ".join(f"{t} {peak.loc[c, t]:.0f}" for t in peak.columns) for c in present)
        + f". RMS_xy with a {lim:g} V limit against none: "
        + "; ".join(per_path)
        + f". The highest limit that moves RMS_xy by {100 * SAME:g} % or more: "
        + ", ".join(first)
        + f". {failures_text(df, 'diverged')}."
    )
    caption = (
        "RMS_xy against the armature-voltage limit u_max (log axis, the limits tested as ticks; right of the break: "
        f"no limit, the paper's runs), one panel per path, the strip above each for runs that diverged "
        f"({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
