"""Figures 6/7, 11/12, 16/17: pose errors and velocity errors on log axes, the speed against v_ref.

Drawn from the table runs recorded at 1 kHz (figbase.HIRATE, checked to be the same runs), as min-max
envelopes over 10 ms: the tables' 100 Hz record has 3-4 samples a cycle of the proposed law's 22-30 Hz limit
cycle, which aliases into a band of its own.  One log floor per path and group of signals (floors.plot_floor,
from results/numerical_floor.json): the velocity errors have levels set by the integration step, so their
floor is the decade above the highest of them, the decade below it is a hatched band and what is drawn there
is pale; the pose errors have none, so their axes reach the decade of the path's lowest settled level.
Labelled ticks every second decade.  Each panel's time axis is broken after the initial transient
(``split_time``): the first measure.TRANSIENT s (or up to the disturbance window, if it starts earlier) take
LEFT of the width, the rest of the run the remainder, both linear, the break marked by two slashes.  The
disturbance window is shaded.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle
from matplotlib.ticker import FixedLocator, LogFormatterSciNotation, LogLocator, NullFormatter
from matplotlib.transforms import blended_transform_factory

from ..paper import STRATEGIES
from ..style import BELOW_FLOOR, FLOOR_BAND, WIDTH, break_marks, plot, top_legend
from . import floors as floors_mod
from .figbase import PANEL, Runs, envelope, neso_text, shade, window
from .measure import TRANSIENT

LEFT = 0.36  # share of a panel's width given to the transient, left of the break
ROUND_STEPS = (1, 2, 5, 10, 20, 50, 100)  # [s] tick spacings after the break


def break_time(r) -> float:
    """[s] where a run's time axis breaks: after the transient, or where the disturbance window starts if
    that is earlier (so that the window lies right of the break)."""
    w = window(r)
    return min(TRANSIENT, w[0]) if w else TRANSIENT


def split_panel(spec) -> tuple:
    """(left, right): the two axes of a panel with a broken time axis, in the gridspec cell ``spec``; the
    right one shares the left's y axis."""
    inner = spec.subgridspec(1, 2, width_ratios=[LEFT, 1 - LEFT], wspace=0.06)
    fig = spec.get_gridspec().figure
    left = fig.add_subplot(inner[0])
    right = fig.add_subplot(inner[1], sharey=left)
    return left, right


def split_time(pair, T: float, tb: float) -> None:
    """The broken time axis of ``pair`` on [0, T], broken at tb: ticks every second before it, round ones
    after it (at least 15 % of the right part clear of the break), the break marked."""
    left, right = pair
    left.set_xlim(0, tb)
    right.set_xlim(tb, T)
    left.xaxis.set_major_locator(FixedLocator([float(k) for k in range(int(tb) + 1) if k <= tb - 0.3 or k == 0]))
    step = next(s for s in ROUND_STEPS if (T - tb) / s <= 4)
    ticks = [x for x in np.arange(0, T + 1e-9, step) if x >= tb + 0.15 * (T - tb)]
    right.xaxis.set_major_locator(FixedLocator(ticks))
    for a in pair:
        a.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x:g}"))
    plt.setp(right.get_yticklabels(), visible=False)
    break_marks(left, right)


def on_both(pair, tb: float, t, y, draw) -> None:
    """draw(ax, t, y) on each axis of ``pair`` with the part of the record it shows (one sample beyond)."""
    i = int(np.searchsorted(t, tb))
    draw(pair[0], t[: i + 1], y[: i + 1])
    draw(pair[1], t[max(i - 1, 0) :], y[max(i - 1, 0) :])


def log_axis(ax, lo: float, hi: float) -> None:
    ax.set_yscale("log")
    ax.set_ylim(lo, hi)
    ax.yaxis.set_major_locator(LogLocator(base=100.0, numticks=12))
    ax.yaxis.set_major_formatter(LogFormatterSciNotation(base=10.0))
    ax.yaxis.set_minor_locator(LogLocator(base=10.0, subs=(1.0,), numticks=24))
    ax.yaxis.set_minor_formatter(NullFormatter())


def _grid(runs: Runs, rows: list[tuple], height_per_row: float):
    """Panels (a-c without NESO, d-f with) x speeds, each a stack of ``rows``: (label, draw(pair, tb, run,
    strategy), setup(pair) or None, called before drawing), each panel two axes either side of its time
    break.  Returns the figure and the axes [row, speed, left/right]."""
    vs = runs.speeds()
    n = len(rows)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.6), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3, 2), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        gs = sub.add_gridspec(n, 3, wspace=0.08)
        for col, v in enumerate(vs):
            r0 = runs(STRATEGIES[0], v, neso)
            T, tb = float(r0["t"][-1]), break_time(r0)
            for k, (ylabel, draw_fn, setup) in enumerate(rows):
                pair = split_panel(gs[k, col])
                axes[row * n + k, col] = pair
                if k:
                    for a, above in zip(pair, axes[row * n, col]):
                        a.sharex(above)
                if setup:
                    setup(pair)
                for c in STRATEGIES:
                    draw_fn(pair, tb, runs(c, v, neso), c)
                for a in pair:
                    shade(a, r0, label=(row, col, k, a is pair[1]) == (0, 0, n - 1, True))
                split_time(pair, T, tb)
                if k == 0:
                    pair[0].set_title(f"({PANEL[3 * row + col]}) {v} m/s, {neso_text(neso)}", loc="left")
                if col == 0:
                    pair[0].set_ylabel(ylabel)
                if k < n - 1:
                    for a in pair:
                        a.tick_params(labelbottom=False)
        for col in range(3):
            axes[(row + 1) * n - 1, col, 1].set_xlabel("t [s]")
        sub.align_ylabels(list(axes[row * n : (row + 1) * n, 0, 0]))
    return fig, axes


def _log_row(runs: Runs, floors: dict, group: str, name: str) -> tuple:
    """(draw, setup) of a log row of |name|: the range from the path's floor of the group (a decade lower,
    hatched, if the floor is numerical) to twice the row's largest value over its six panels; the line as
    min-max envelopes of the 1 kHz record, pale below a numerical floor."""
    floor, numerical = floors_mod.plot_floor(floors, group, runs.traj)
    lo = floor / 10 if numerical else floor
    top = max(
        float(np.abs(runs(c, v, neso)[name]).max()) for c in STRATEGIES for v in runs.speeds() for neso in (False, True)
    )

    def setup(pair):
        for a in pair:
            log_axis(a, lo, 2 * top)
            if numerical:
                a.axhspan(lo, floor, **FLOOR_BAND, label="numerical floor (levels set by the step; pale below it)")

    def draw_fn(pair, tb, r, c):
        def draw(ax, t, y):
            te, ye = envelope(t, np.maximum(np.abs(y), lo))
            parts = ((_above(ax, floor), {}), (_below(ax, floor), BELOW_FLOOR)) if numerical else ((None, {}),)
            for clip, kw in parts:
                (line,) = plot(ax, te, ye, c, lw=0.8, **kw, **({"label": "_pale"} if kw else {}))
                if clip is not None:
                    line.set_clip_path(clip)

        on_both(pair, tb, r["t"], r[name], draw)

    return draw_fn, setup


def _above(ax, y0: float):
    return Rectangle((0, y0), 1, 1e300, transform=blended_transform_factory(ax.transAxes, ax.transData))


def _below(ax, y0: float):
    return Rectangle((0, 0), 1, y0, transform=blended_transform_factory(ax.transAxes, ax.transData))


def pose_errors(runs: Runs, floors: dict):
    rows = [
        (label, *_log_row(runs, floors, "pose", name))
        for label, name in (("$|e_x|$ [m]", "e_x"), ("$|e_y|$ [m]", "e_y"), (r"$|e_\theta|$ [rad]", "e_theta"))
    ]
    fig, axes = _grid(runs, rows, height_per_row=0.85)
    top_legend(fig, [axes[2, 0, 1]], ncol=4)
    return fig


def _speed(pair, tb, r, c):
    on_both(pair, tb, r["t"], r["v"], lambda ax, t, y: plot(ax, *envelope(t, y), c, lw=0.8))
    if c == STRATEGIES[-1]:  # the reference last, on top of the lines that follow it
        on_both(pair, tb, r["t"], r["v_ref"], lambda ax, t, y: plot(ax, t, y, "reference", lw=1.0, zorder=5))


def velocity_errors(runs: Runs, floors: dict):
    rows = [
        (label, *_log_row(runs, floors, "velocity", name))
        for label, name in (
            ("$|e_v| = |v_c - v|$\n[m/s]", "e_v"),
            ("$|e_\\omega| = |\\omega_c - \\omega|$\n[rad/s]", "e_omega"),
        )
    ] + [("$v$ [m/s]", _speed, None)]
    fig, axes = _grid(runs, rows, height_per_row=0.9)
    n = len(rows)
    same = [a for r in range(2) for c in range(3) for a in axes[r * n + n - 1, c]]  # the speed row: one range
    lo_v, hi_v = min(a.get_ylim()[0] for a in same), max(a.get_ylim()[1] for a in same)
    for a in same:
        a.set_ylim(lo_v, hi_v)
    top_legend(fig, [axes[0, 0, 1], axes[2, 0, 1]], ncol=3)
    return fig
