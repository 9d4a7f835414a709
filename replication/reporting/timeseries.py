"""Figures 6/7, 11/12, 16/17: pose errors and velocity errors on log axes, the speed against v_ref.

Drawn from the table runs recorded at 1 kHz (figbase.HIRATE, checked to be the same runs): the tables' 100 Hz
record has 3-4 samples a cycle of the proposed law's 22-30 Hz limit cycle, which aliases into a band of its
own.  An error is drawn as its peak envelope (the largest |e| of every PEAK_BIN ms, longer than one period of
the cycle): its size, not the zero crossings the cycle makes; the speed as min-max envelopes over 10 ms.
One log floor per path and group of signals (floors.plot_floor, from results/numerical_floor.json): the
velocity errors have levels set by the integration step, so their floor is the decade above the highest of
them, the decade below it is a hatched band and what is drawn there is pale; the pose errors have none, so
their axes reach the decade of the path's lowest settled level.  Labelled ticks every second decade.  Each
panel's time axis is broken after the initial transient (``broken_time``): the first measure.TRANSIENT s (or
up to the disturbance window, if it starts earlier) take LEFT of the width, the rest of the run the
remainder, both linear, the break a gap marked by slashes.  The disturbance window is shaded.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle
from matplotlib.ticker import FixedLocator, LogFormatterSciNotation, LogLocator, NullFormatter, NullLocator
from matplotlib.transforms import blended_transform_factory

from ..paper import STRATEGIES
from ..style import BELOW_FLOOR, FLOOR_BAND, WIDTH, break_gap, plot, top_legend
from . import floors as floors_mod
from .figbase import PANEL, Runs, envelope, neso_text, shade, window
from .measure import TRANSIENT

LEFT = 0.36  # share of a panel's width given to the transient, left of the break
GAP = 0.035  # share of a panel's width the break takes
PEAK_BIN = 50  # samples of the 1 kHz record per point of an error's peak envelope: 50 ms, over a 22 Hz period
ROUND_STEPS = (1, 2, 5, 10, 20, 50, 100)  # [s] tick spacings after the break


def break_time(r) -> float:
    """[s] where a run's time axis breaks: after the transient, or where the disturbance window starts if
    that is earlier (so that the window lies right of the break)."""
    w = window(r)
    return min(TRANSIENT, w[0]) if w else TRANSIENT


def broken_time(ax, T: float, tb: float) -> None:
    """A time axis on [0, T] broken at tb: the first tb s take LEFT of the width and the rest of the run the
    remainder, both linear, with a gap of GAP between them where a white band hides the data, the grid and
    the spines (style.break_gap), marked by two slashes at each edge; ticks every second before the break,
    round ones after it (at least 15 % of the right part clear of the break)."""
    a, b = LEFT - GAP / 2, LEFT + GAP / 2

    def forward(t):
        t = np.asarray(t, dtype=float)
        return np.where(t <= tb, t / tb * a, b + (t - tb) / (T - tb) * (1 - b))

    def inverse(s):
        s = np.asarray(s, dtype=float)
        return np.where(s <= a, s / a * tb, np.where(s < b, tb, tb + (s - b) / (1 - b) * (T - tb)))

    ax.set_xscale("function", functions=(forward, inverse))
    ax.set_xlim(0, T)
    step = next(s for s in ROUND_STEPS if (T - tb) / s <= 5)
    late = [x for x in np.arange(0, T + 1e-9, step) if x >= tb + 0.15 * (T - tb)]
    early = [float(k) for k in range(int(tb) + 1) if k <= tb - 0.3 or k == 0]
    ax.xaxis.set_major_locator(FixedLocator(early + late))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x:g}"))
    break_gap(ax, a, b)


def log_axis(ax, lo: float, hi: float) -> None:
    ax.set_yscale("log")
    ax.set_ylim(lo, hi)
    ax.yaxis.set_major_locator(LogLocator(base=100.0, numticks=12))
    ax.yaxis.set_major_formatter(LogFormatterSciNotation(base=10.0))
    ax.yaxis.set_minor_locator(LogLocator(base=10.0, subs=(1.0,), numticks=24))
    ax.yaxis.set_minor_formatter(NullFormatter())


def _grid(runs: Runs, rows: list[tuple], height_per_row: float):
    """Panels (a-c without NESO, d-f with) x speeds, each a stack of ``rows``: (label, draw(ax, run,
    strategy), setup(ax) or None, called before drawing), each with its time axis broken after the
    transient."""
    vs = runs.speeds()
    n = len(rows)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.6), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        axes[row * n : (row + 1) * n] = sub.subplots(n, 3, sharex="col")
        for col, v in enumerate(vs):
            r0 = runs(STRATEGIES[0], v, neso)
            T, tb = float(r0["t"][-1]), break_time(r0)
            for k, (ylabel, draw_fn, setup) in enumerate(rows):
                ax = axes[row * n + k, col]
                if setup:
                    setup(ax)
                for c in STRATEGIES:
                    draw_fn(ax, runs(c, v, neso), c)
                shade(ax, r0, label=(row, col, k) == (0, 0, n - 1))
                broken_time(ax, T, tb)
                if k == 0:
                    ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {neso_text(neso)}")
                if col == 0:
                    ax.set_ylabel(ylabel)
        for ax in axes[(row + 1) * n - 1]:
            ax.set_xlabel("t [s]")
        sub.align_ylabels(axes[row * n : (row + 1) * n, 0])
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

    def setup(ax):
        log_axis(ax, lo, 2 * top)
        if numerical:
            ax.axhspan(lo, floor, **FLOOR_BAND, label="numerical floor (levels set by the step; pale below it)")

    def draw_fn(ax, r, c):
        te, ye = peak_envelope(r["t"], np.maximum(np.abs(r[name]), lo))
        parts = ((_above(ax, floor), {}), (_below(ax, floor), BELOW_FLOOR)) if numerical else ((None, {}),)
        for clip, kw in parts:
            (line,) = plot(ax, te, ye, c, lw=0.8, **kw, **({"label": "_pale"} if kw else {}))
            if clip is not None:
                line.set_clip_path(clip)

    return draw_fn, setup


def peak_envelope(t, y, k: int = PEAK_BIN):
    """(t, y) reduced to the largest y of every k samples, at its time: the size of an error that changes
    sign with the limit cycle, not its zero crossings (k samples span at least one period of the cycle)."""
    n = t.size // k * k
    tb, yb = t[:n].reshape(-1, k), y[:n].reshape(-1, k)
    i = yb.argmax(axis=1)
    rows = np.arange(tb.shape[0])
    tail = [float(y[n:].max())] if t.size > n else []
    return np.append(tb[rows, i], t[n:][:1] if tail else []), np.append(yb[rows, i], tail)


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
    top_legend(fig, axes[2, 0], ncol=4)
    return fig


def _speed(ax, r, c):
    plot(ax, *envelope(r["t"], r["v"]), c, lw=0.8)
    if c == STRATEGIES[-1]:  # the reference last, on top of the lines that follow it
        plot(ax, r["t"], r["v_ref"], "reference", lw=1.0, zorder=5)


def velocity_errors(runs: Runs, floors: dict):
    rows = [
        (label, *_log_row(runs, floors, "velocity", name))
        for label, name in (
            ("$|e_v|$ [m/s]", "e_v"),  # the caption defines them: e_v = v_c - v, e_omega = omega_c - omega
            ("$|e_\\omega|$ [rad/s]", "e_omega"),
        )
    ] + [("$v$ [m/s]", _speed, None)]
    fig, axes = _grid(runs, rows, height_per_row=0.9)
    n = len(rows)
    same = [axes[r * n + n - 1, c] for r in range(2) for c in range(3)]  # the speed row: one range
    lo_v, hi_v = min(a.get_ylim()[0] for a in same), max(a.get_ylim()[1] for a in same)
    for a in same:
        a.set_ylim(lo_v, hi_v)
    top_legend(fig, [axes[0, 0], axes[2, 0]], ncol=3)
    return fig


def time_axis_text(runs: Runs) -> str:
    """The caption's words for the broken time axes: where they break (the transient's end, or per speed
    the disturbance window's start where that is earlier) and how the two parts share the width."""
    at = {v: {break_time(runs(STRATEGIES[0], v, n)) for n in (False, True)} for v in runs.speeds()}
    early = {v: min(b) for v, b in at.items() if min(b) < TRANSIENT}
    where = f"{TRANSIENT:g} s" + (
        " (" + ", ".join(f"{b:.2f} s at {v:g} m/s" for v, b in early.items()) + ": the disturbance window's start)"
        if early
        else ""
    )
    return f"time axes broken (slashes) at {where}, the left part {100 * LEFT:.0f} % of the width, both linear"
