"""Figures 4/5, 9/10, 14/15: the paths of the three strategies against the reference, at the three speeds.

The start pose is a small black dot with the heading as a short arrow beside it (not on the path: the first
half metre, the proposed law's start-up reversal included, stays visible); an arrowhead on the reference
gives the direction of travel.  Each zoom (ZOOMS) is centred on the reference point at a fraction of the
run away from any corner, drawn from the same runs recorded at 1 kHz, sized from the data so that the lines
separate (the farthest robot at about 1/ZOOM_FILL of the half-width, its distance measured point to
segment), never narrower than ZOOM_STEPS steps of that record (what the data resolve), the same width with
and without NESO (the two figures compare), marked on the panel by a numbered square; a tight zoom at the
same point, sized on the robots but the farthest, separates the lines that merge in the first.  Lines are
drawn widest first (Group 2 under Group 1 under the proposed law, each WIDTH_STEP times as wide as the next),
so that a path that coincides with another still shows on both sides of it.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from ..paper import STRATEGIES
from ..style import INK, WIDTH, plot, top_legend
from .figbase import PANEL, Runs
from .measure import distances, reference_point, sample_step

# per path: (fraction of the run whose reference point is zoomed, inset box in axes fractions, tight); a tight
# zoom is sized on the robots but the farthest from the point (so that lines which merge in the zoom sized on
# all of them separate) and drawn only in the panels where it is tighter than that zoom.  The square's points
# lie on its sides, a fifth of a side and half a side from the corners (its corners are at 0.25, 0.5 and
# 0.75 T): at a corner the distance from the reference point measures corner cutting, not tracking.
ZOOMS = {
    "circle": ((0.5, (0.33, 0.3, 0.34, 0.34), False),),
    "eight": ((0.45, (0.38, 0.64, 0.24, 0.34), False), (0.45, (0.38, 0.03, 0.24, 0.34), True)),
    "square": ((0.45, (0.18, 0.5, 0.29, 0.29), False), (0.875, (0.52, 0.2, 0.29, 0.29), False)),
}
ZOOM_FILL = 1.6  # half-width of a zoom / the largest distance of a robot from the zoomed reference point
ZOOM_MIN = 0.005  # [m] smallest half-width (a robot on the reference)
TIGHT_MIN = 0.0005  # [m] smallest half-width of a tight zoom
ZOOM_STEPS = 2  # a zoom's half-width is at least this many sample steps of the record it draws
MARK = 0.03  # a zoom narrower than this share of the path's width is marked by a square of fixed size
WIDTH_STEP = 1.7  # each strategy's path line is this many times as wide as the next one drawn over it


def nice_up(x: float) -> float:
    """The smallest of 1, 2, 5 x 10^k at or above x."""
    k = math.floor(math.log10(x))
    return next(m * 10.0**k for m in (1, 2, 5, 10) if m * 10.0**k >= x * (1 - 1e-12))


def zoom_half_width(fine: Runs, v: float, neso: bool, frac: float, tight: bool = False) -> float:
    """[m] half-width of a zoom at ``frac`` in the panel of speed v: round, the farthest robot at 1/ZOOM_FILL
    of it, at least ZOOM_STEPS sample steps of the 1 kHz record ``fine`` there.  A zoom is as wide with NESO
    as without (sized on both: the two figures compare); a tight one is sized on its own figure's robots but
    the farthest, to separate the lines merged in the first."""
    settings = (neso,) if tight else (False, True)
    d = [sorted(distances(fine, v, n, frac).values()) for n in settings]
    resolved = ZOOM_STEPS * max(sample_step(fine, v, n, frac) for n in settings)
    if tight:
        return nice_up(max(TIGHT_MIN, resolved, ZOOM_FILL * max(x[-2] for x in d)))
    return nice_up(max(ZOOM_MIN, resolved, ZOOM_FILL * max(x[-1] for x in d)))


def tight_drawn(fine: Runs, v: float, neso: bool, frac: float) -> bool:
    """Whether a tight zoom at frac is drawn in the panel of (v, neso): only where it is the tighter one."""
    return zoom_half_width(fine, v, neso, frac, tight=True) < zoom_half_width(fine, v, neso, frac)


def width_text(h: float) -> str:
    """The width 2h of a zoom of half-width h [m], in mm, cm or m."""
    return f"{2000 * h:g} mm" if h < 0.005 else f"{200 * h:g} cm" if h < 0.5 else f"{2 * h:g} m"


def farthest(fine: Runs, v: float, neso: bool, frac: float) -> str:
    d = distances(fine, v, neso, frac)
    return max(d, key=d.get)


def width_of(c: str) -> float:
    """Line width of strategy c: widest first in drawing order, each WIDTH_STEP times the next one's, so that a
    path under another it coincides with shows on both sides of it."""
    return WIDTH_STEP ** (len(STRATEGIES) - 1 - STRATEGIES.index(c))


def _draw(target, runs: Runs, v: float, neso: bool, part=None):
    """The paths and the reference; ``part`` = (fraction from, to) of the run (None: all of it)."""
    ref = runs(STRATEGIES[0], v, neso)
    for c in [*STRATEGIES, "reference"]:
        r = runs(c, v, neso) if c != "reference" else ref
        f = r["t"] / r["t"][-1]
        m = slice(None) if part is None else (f >= part[0]) & (f <= part[1])
        x, y = (r["x"], r["y"]) if c != "reference" else (r["x_ref"], r["y_ref"])
        kw = dict(lw=width_of(c)) if c != "reference" else dict(lw=1.0, zorder=4)
        plot(target, x[m], y[m], c, **kw)
    return ref


def _start(ax, ref) -> None:
    x0, y0, th0 = ref["x"][0], ref["y"][0], ref["theta"][0]
    size = float(max(np.ptp(ref["x_ref"]), np.ptp(ref["y_ref"])))
    ax.plot(x0, y0, "o", ms=3, color=INK, mew=0, zorder=6, label="start pose (arrow beside it: heading)")
    # the heading arrow beside the start, on its right-hand side, so that it hides none of the paths
    off, L = 0.05 * size, 0.1 * size
    bx, by = x0 + off * np.sin(th0), y0 - off * np.cos(th0)
    ax.annotate(
        "",
        xy=(bx + L * np.cos(th0), by + L * np.sin(th0)),
        xytext=(bx, by),
        arrowprops=dict(arrowstyle="-|>", color=INK, lw=0.8, mutation_scale=7),
        zorder=6,
    )
    j, k = int(0.1 * ref["t"].size), int(0.1 * ref["t"].size) + 5  # direction of travel on the reference
    ax.annotate(
        "",
        xy=(ref["x_ref"][k], ref["y_ref"][k]),
        xytext=(ref["x_ref"][j], ref["y_ref"][j]),
        arrowprops=dict(arrowstyle="-|>", color=INK, lw=0, mutation_scale=10),
        zorder=6,
    )


def _mark(ax, fine: Runs, v: float, neso: bool, frac: float, numbers: list[int], start) -> None:
    """The square on the panel where the zooms at frac (numbered ``numbers``) are, sized as the widest, its
    number on the side away from the start pose (so that it never sits beside the start's heading arrow)."""
    ref = fine(STRATEGIES[0], v, neso)
    cx, cy = reference_point(fine, v, neso, frac)
    h = zoom_half_width(fine, v, neso, frac)
    size = float(np.ptp(ref["x_ref"]))
    m = max(h, MARK * size / 2)  # a zoom too small to see at the panel's scale: a frame of MARK marks where it is
    ax.add_patch(Rectangle((cx - m, cy - m), 2 * m, 2 * m, fill=False, ec=INK, lw=0.6, zorder=7))
    # outside the frame's corner away from the start pose and the arrow beside it (inside a large frame the
    # number would sit on the paths)
    sx, sy = (1.0 if cx >= start[0] else -1.0), (1.0 if cy >= start[1] else -1.0)
    ax.annotate(
        ", ".join(f"{n}" for n in numbers),
        (cx + sx * m, cy + sy * m),
        xytext=(sx, sy),
        textcoords="offset points",
        fontsize=6,
        zorder=7,
        ha="left" if sx > 0 else "right",
        va="bottom" if sy > 0 else "top",
    )


def _zoom(ax, fine: Runs, v: float, neso: bool, number: int, frac: float, box, tight: bool) -> None:
    cx, cy = reference_point(fine, v, neso, frac)
    h = zoom_half_width(fine, v, neso, frac, tight)
    ins = ax.inset_axes(box)
    ins.set_in_layout(False)
    _draw(ins, fine, v, neso, part=(frac - 0.05, frac + 0.05))
    ins.plot(cx, cy, "+", ms=5, color=INK, mew=0.6, zorder=5)
    ins.set_xlim(cx - h, cx + h)
    ins.set_ylim(cy - h, cy + h)
    ins.set_aspect("equal", adjustable="box")
    ins.set_xticks([])
    ins.set_yticks([])
    ins.grid(False)
    ins.set_title(f"{number}: {width_text(h)} wide", fontsize=5.5, pad=1.5)


def paths(runs: Runs, neso: bool, fine: Runs):
    """The paths (``runs``: the table runs) with their zooms (``fine``: the same runs recorded at 1 kHz)."""
    fig, axes = plt.subplots(1, 3, figsize=(WIDTH, 2.9), layout="constrained")
    for ax, v, p in zip(axes, runs.speeds(), PANEL):
        ref = _draw(ax, runs, v, neso)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"({p}) {v} m/s")
        ax.set_xlabel("x [m]")
        _start(ax, ref)
        at: dict[float, list[int]] = {}
        for number, (frac, box, tight) in enumerate(ZOOMS[runs.traj], start=1):
            if tight and not tight_drawn(fine, v, neso, frac):
                continue
            _zoom(ax, fine, v, neso, number, frac, box, tight)
            at.setdefault(frac, []).append(number)
        start = (ref["x"][0], ref["y"][0], ref["theta"][0])
        for frac, numbers in at.items():
            _mark(ax, fine, v, neso, frac, numbers, start)
    axes[0].set_ylabel("y [m]")
    top_legend(fig, axes[0], ncol=5)
    return fig
