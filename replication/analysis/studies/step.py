"""Integration step: how RMS_xy converges as h falls (log-log), unstable steps as failed jobs."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...style import FLOOR_BAND, GUIDE, MUTED, name, plot, top_legend
from .common import StudySummary, fixed_text, strategies
from .plotting import axis_label, default_of, failure_strip, grid, marker_of

KEY = "sim.step"
ORDERS = (1, 4)  # reference slopes drawn: first order and RK4's fourth
# a change below this fraction of the RMS is round-off and sampling, not convergence: no order is read from it
# (1e-6 is far below every tie band and far above the summation's round-off)
AT_FLOOR = 1e-6


def summarize(df: pd.DataFrame) -> StudySummary:
    """|RMS_xy(h) - RMS_xy(h_min)| against h on log-log axes, one panel per path; the slope between the two
    smallest steps above h_min is the observed order."""
    trajs = sorted(df.trajectory_name.dropna().unique())
    fig, ax, strips = grid(1, len(trajs), 2.7)
    ok = df[df.status == "ok"]
    hmin = ok[KEY].min()
    rms = ok.pivot_table(index=[KEY], columns=["trajectory_name", "strategy"], values="RMS_xy")
    change = (rms - rms.loc[hmin]).abs().drop(index=hmin)
    orders, zero = {}, []
    present = strategies(df)
    for j, traj in enumerate(trajs):
        a, d = ax[0, j], df[df.trajectory_name == traj]
        for c in present:
            diff = change[(traj, c)].dropna()
            zero += [(traj, c, h) for h in diff.index[diff == 0]]
            diff = diff[diff > 0]
            plot(a, diff.index, diff.to_numpy(), c, marker=marker_of(ok), ms=3)
            if len(diff) >= 2:
                h0, h1 = diff.index[:2]
                floor = AT_FLOOR * float(rms.loc[hmin, (traj, c)])
                at_floor = diff[h0] < floor or diff[h1] < floor
                orders[traj, c] = None if at_floor else float(np.log(diff[h1] / diff[h0]) / np.log(h1 / h0))
        hs = np.array(sorted(v for v in d[KEY].unique() if v > hmin))
        top = float(change[traj].max().max())
        for p in ORDERS:
            guide = top * (hs / hs.max()) ** p
            a.plot(hs, guide, **GUIDE)
            a.annotate(
                f"slope {p}",
                (hs[0], guide[0]),
                xytext=(2, 0),
                textcoords="offset points",
                fontsize=5.5,
                color=MUTED,
                va="bottom",
            )
        a.set_xscale("log")
        a.set_yscale("log")
        floor = AT_FLOOR * float(rms.loc[hmin, traj].max())  # the panel's highest "at the floor" threshold
        bottom = min(a.get_ylim()[0], floor / 10)
        a.axhspan(bottom, floor, **FLOOR_BAND, label=f"at the floor: a change below {AT_FLOOR:g} of the RMS")
        a.set_ylim(bottom, None)
        a.set_xticks(hs, [f"{v:g}" for v in hs])
        a.minorticks_off()
        a.set_xlabel(axis_label(KEY, df))
        failed = d[d.status == "failed"]
        failure_strip(strips[0, j], {c: list(failed[failed.strategy == c][KEY]) for c in present}, first=j == 0)
        strips[0, j].set_title(traj)
    ax[0, 0].set_ylabel(f"|RMS$_{{xy}}$(h) - RMS$_{{xy}}$({hmin:g} s)| [m]")
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    failed = df[df.status == "failed"]
    h0 = default_of(KEY, df)
    at_default = float((change.loc[h0] / rms.loc[hmin]).max())
    text = (
        f"{len(failed)} of {len(df)} jobs failed (diverged): "
        + (
            "; ".join(f"{name(r.strategy)} {r.trajectory_name} at h = {r[KEY]:g} s" for _, r in failed.iterrows())
            or "none"
        )
        + ". Observed order between the two smallest steps above the finest: "
        + "; ".join(
            f"{traj} " + ", ".join(f"{name(c)} {_order_text(orders[traj, c])}" for c in present if (traj, c) in orders)
            for traj in trajs
        )
        + f" (at the floor: a change below {AT_FLOOR:g} of the RMS, where no order can be read)"
        + (f" ({len(zero)} changes exactly zero, not drawn)" if zero else "")
        + _corner_text(ok, sorted(ok[KEY].unique()))
        + f". At the default h = {h0:g} s every RMS_xy is within {100 * at_default:.2g} % of its value at {hmin:g} s."
    )
    caption = (
        f"Convergence of RMS_xy with the integration step: |RMS_xy(h) - RMS_xy(h = {hmin:g} s)| against h on "
        f"log-log axes, one panel per path; thin grey lines: slopes {' and '.join(str(p) for p in ORDERS)}; hatched: "
        f"a change below {AT_FLOOR:g} of the panel's largest RMS_xy, where no order is read; the strip "
        f"above each panel for runs that diverged ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)


def _corner_text(ok: pd.DataFrame, steps: list) -> str:
    """Where the square's corners fall on each step's grid: the heading steps at t = k side / speed, and a
    step that contains the jump integrates it with an O(h) error (RK4's O(h^5) needs a smooth right-hand
    side) whose size depends on where in the step the jump falls.  When the offset differs between steps
    the change need not fall with h (with corners on the grid, at 0.5 m/s, it falls at order 1:
    tests/test_numerics.py)."""
    sq = ok[ok.trajectory_name == "square"]
    if not len(sq):
        return ""
    every = float(sq["trajectory.side"].iloc[0] / sq.speed.iloc[0])
    offsets = ", ".join(f"{(every / h) % 1:.2f} at {h:g} s" for h in steps)
    return (
        f". The square's corners come every {every:.4g} s (side / speed), off the step grid by a fraction of a "
        f"step that changes with h ({offsets}); a step that contains a corner's jump has a first-order error "
        f"whose size depends on where in the step the jump falls, and the square's changes need not fall with h"
    )


def _order_text(order: float | None) -> str:
    return "at the floor" if order is None else f"{order:.1f}"
