"""The sat() boundary layer of Remark 5: RMS_xy and the total variation of u."""

from __future__ import annotations

import pandas as pd
from matplotlib.ticker import NullFormatter

from ...style import DEFAULT, MARKERS, name, plot, top_legend
from .common import StudySummary, failures_text, fixed_text
from .plotting import default_of, failure_strip, grid

KEY = "controller.dynamic.sat_layer"
ZERO_AT = 1e-3  # where a layer of 0 (sgn) is drawn on the log axis


def summarize(df: pd.DataFrame) -> StudySummary:
    """The proposed strategy's RMS_xy and total variation of u_r against the layer; paths by marker."""
    ok = df[df.status == "ok"]
    fig, ax, strips = grid(1, 2, 2.6)
    layers = sorted(df[KEY].unique())
    shown = [ZERO_AT if v == 0 else v for v in layers]
    for traj in sorted(ok.trajectory_name.unique()):
        d = ok[ok.trajectory_name == traj].sort_values(KEY)
        x = d[KEY].replace(0.0, ZERO_AT)
        for a, y in zip(ax[0], ("RMS_xy", "u_total_variation")):
            plot(a, x, d[y], "proposed", marker=MARKERS[traj], ms=4, label=f"{name('proposed')}, {traj}")
    for j, (a, y) in enumerate(zip(ax[0], ("RMS$_{xy}$ [m]", "total variation of $u_r$ [V]"))):
        a.set_xscale("log")
        a.set_xticks(shown, [f"{v:g}" for v in layers])
        a.xaxis.set_minor_formatter(NullFormatter())
        a.axvline(default_of(KEY, df), **DEFAULT, label="default")
        a.set_xlabel("sat() boundary layer (0 = sgn)")
        a.set_ylabel(y)
        bad = df[df.status == "failed"]
        failure_strip(strips[0, j], {"proposed": list(bad[KEY].replace(0.0, ZERO_AT))}, first=j == 0, rows=["proposed"])
    top_legend(fig, list(ax.flat), ncol=4)
    g = ok.groupby(KEY)[["RMS_xy", "u_total_variation"]].mean()
    spread = ok.groupby("trajectory_name").RMS_xy.agg(lambda s: s.max() / s.min() - 1)
    text = (
        "Mean over the paths: "
        + "; ".join(
            f"layer {k:g}: RMS_xy {r.RMS_xy:.4f} m, TV(u_r) {r.u_total_variation:.0f} V" for k, r in g.iterrows()
        )
        + f". Over the layers RMS_xy moves by at most {100 * spread.max():.2g} % on any path. "
        + f"{failures_text(df, 'diverged')}."
    )
    caption = (
        f"The sat() boundary layer of Remark 5 (0: sgn as printed; dotted: the default): RMS_xy (left) and the "
        f"total variation of u_r over the run (right), paths by marker, the strip above each panel for runs that "
        f"diverged ({fixed_text(df)}; c4 raised above Table 2's value so that the switching term matters, see "
        f"conf/study/sat_layer.yaml). Finding: {text}"
    )
    return StudySummary(fig, caption)
