"""The sat() boundary layer of Remark 5: RMS_xy and the total variation of u."""

from __future__ import annotations

import pandas as pd
from matplotlib.ticker import NullFormatter

from .common import StudySummary, panels


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    fig, ax = panels(2)
    for traj, mk in zip(sorted(ok.trajectory_name.unique()), "os^"):
        d = ok[ok.trajectory_name == traj].sort_values("controller.dynamic.sat_layer")
        x = d["controller.dynamic.sat_layer"].replace(0.0, 1e-3)
        ax[0].plot(x, d.RMS_xy, marker=mk, label=traj)
        ax[1].plot(x, d.u_total_variation, marker=mk, label=traj)
    for a, y in zip(ax, ("RMS_xy [m]", "total variation of u_r [V]")):
        a.set_xscale("log")
        a.xaxis.set_minor_formatter(NullFormatter())
        a.set_xlabel("sat layer (0 plotted at 1e-3)")
        a.set_ylabel(y)
    ax[0].legend(frameon=False)
    g = ok.groupby("controller.dynamic.sat_layer")[["RMS_xy", "u_total_variation"]].mean()
    text = (
        "Mean over the paths: "
        + "; ".join(
            f"layer {k:g}: RMS_xy {r.RMS_xy:.4f} m, TV(u_r) {r.u_total_variation:.0f} V" for k, r in g.iterrows()
        )
        + "."
    )
    return StudySummary(fig, text)
