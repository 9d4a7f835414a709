"""The sat() boundary layer of Remark 5: RMS_xy and the total variation of u."""

from __future__ import annotations

import pandas as pd
from matplotlib.ticker import NullFormatter

from ...style import DEFAULT, MARKERS, name, plot, top_legend
from .common import StudySummary, failures_text, fixed_text
from .plotting import default_of, failure_strip, grid, side_panel

KEY = "controller.dynamic.sat_layer"


def summarize(df: pd.DataFrame) -> StudySummary:
    """The proposed strategy's RMS_xy and total variation of u_r against the layer; paths by marker; a layer
    of 0 (sgn) in a narrow panel left of the log axis."""
    ok = df[df.status == "ok"]
    fig, ax, strips = grid(1, 2, 2.6)
    layers = sorted(v for v in df[KEY].unique() if v > 0)
    for j, (a, (y, label)) in enumerate(
        zip(ax[0], (("RMS_xy", "RMS$_{xy}$ [m]"), ("u_total_variation", "total variation of $u_r$ [V]")))
    ):
        a.set_xscale("log")
        a.set_ylabel(label)
        zero = side_panel(a, "left") if (df[KEY] == 0).any() else None
        for traj in sorted(ok.trajectory_name.unique()):
            d = ok[ok.trajectory_name == traj].sort_values(KEY)
            kw = dict(marker=MARKERS[traj], ms=4, label=f"{name('proposed')}, {traj}")
            plot(a, d[KEY][d[KEY] > 0], d[y][d[KEY] > 0], "proposed", **kw)
            if zero is not None:
                plot(zero, [0.0] * int((d[KEY] == 0).sum()), d[y][d[KEY] == 0], "proposed", ls="", **kw)
        a.set_xticks(layers, [f"{v:g}" for v in layers])
        a.xaxis.set_minor_formatter(NullFormatter())
        a.axvline(default_of(KEY, df), **DEFAULT, label="default")
        a.set_xlabel("sat() boundary layer")
        if zero is not None:
            zero.set_xticks([0.0], ["0 (sgn)"])
        bad = df[df.status == "failed"]
        failure_strip(strips[0, j], {"proposed": list(bad[KEY][bad[KEY] > 0])}, first=j == 0, rows=["proposed"])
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
        f"The sat() boundary layer of Remark 5 (log axis; left of the break: 0, sgn as printed; dotted: the "
        f"default): RMS_xy (left) and the "
        f"total variation of u_r over the run (right), paths by marker, the strip above each panel for runs that "
        f"diverged ({fixed_text(df)}; c4 raised above Table 2's value so that the switching term matters, see "
        f"conf/study/sat_layer.yaml). Finding: {text}"
    )
    return StudySummary(fig, caption)
