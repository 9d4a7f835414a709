"""Figures 6/7, 11/12, 16/17: pose errors and velocity errors on log axes, the speed against v_ref.

One log floor per group of signals across the three paths (floors.plot_floor, from results/numerical_floor.json):
the velocity errors have levels set by the integration step, so their floor is the decade above the highest
of them and the decade below it is a hatched band, "numerical floor"; the pose errors have none, so their
axes reach the decade of the lowest settled level.  Labelled ticks every second decade.  The first
measure.TRANSIENT seconds take EXPANDED of each panel's width (a piecewise-linear time axis, marked by a
thin line), so the initial convergence is readable.  The disturbance window is shaded.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, LogFormatterSciNotation, LogLocator, NullFormatter

from ..paper import STRATEGIES
from ..style import FLOOR_BAND, INK, WIDTH, plot, top_legend
from . import floors as floors_mod
from .figbase import PANEL, Runs, neso_text, shade
from .measure import TRANSIENT

EXPANDED = 0.4  # share of a panel's width given to the first TRANSIENT seconds


def expanded_time(ax, T: float) -> None:
    """A time axis on [0, T] whose first TRANSIENT s take EXPANDED of the width, with ticks every second
    there and a few round ones after; the joint marked by a thin line."""
    tb, w = TRANSIENT, EXPANDED

    def forward(t):
        t = np.asarray(t, dtype=float)
        return np.where(t <= tb, t / tb * w, w + (t - tb) / (T - tb) * (1 - w))

    def inverse(s):
        s = np.asarray(s, dtype=float)
        return np.where(s <= w, s / w * tb, tb + (s - w) / (1 - w) * (T - tb))

    ax.set_xscale("function", functions=(forward, inverse))
    ax.set_xlim(0, T)
    step = next(s for s in (1, 2, 5, 10, 20, 50, 100) if (T - tb) / s <= 4)
    late = [x for x in np.arange(0, T + 1e-9, step) if x >= tb + 0.25 * (T - tb) or math.isclose(x, T)]
    ax.xaxis.set_major_locator(FixedLocator(list(range(int(tb) + 1)) + late))
    ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x:g}"))
    ax.axvline(tb, color=INK, lw=0.4, ls=(0, (1, 2)), zorder=1)


def log_axis(ax, lo: float, hi: float) -> None:
    ax.set_yscale("log")
    ax.set_ylim(lo, hi)
    ax.yaxis.set_major_locator(LogLocator(base=100.0, numticks=12))
    ax.yaxis.set_major_formatter(LogFormatterSciNotation(base=10.0))
    ax.yaxis.set_minor_locator(LogLocator(base=10.0, subs=(1.0,), numticks=24))
    ax.yaxis.set_minor_formatter(NullFormatter())


def _grid(runs: Runs, rows: list[tuple], height_per_row: float):
    """Panels (a-c without NESO, d-f with) x speeds, each a stack of ``rows``: (label, draw(ax, run,
    strategy), floor group or None).  Each row shares its y-range over the speeds and both NESO settings."""
    vs = runs.speeds()
    n = len(rows)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.6), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        axes[row * n : (row + 1) * n] = sub.subplots(n, 3, sharex="col")
        for col, v in enumerate(vs):
            T = runs(STRATEGIES[0], v, neso)["t"][-1]
            for k, (ylabel, draw_fn, _) in enumerate(rows):
                ax = axes[row * n + k, col]
                for c in STRATEGIES:
                    draw_fn(ax, runs(c, v, neso), c)
                shade(ax, runs(STRATEGIES[0], v, neso), label=(row, col, k) == (0, 0, n - 1))
                expanded_time(ax, T)
                if k == 0:
                    ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {neso_text(neso)}")
                if col == 0:
                    ax.set_ylabel(ylabel)
        for ax in axes[(row + 1) * n - 1]:
            ax.set_xlabel("t [s]")
        sub.align_ylabels(axes[row * n : (row + 1) * n, 0])
    return fig, axes


def _abs(name: str, lo: float):
    def draw_fn(ax, r, c):
        plot(ax, r["t"], np.maximum(np.abs(r[name]), lo), c, lw=0.8)

    draw_fn.signal = name
    return draw_fn


def _log_rows(runs: Runs, axes, rows, floors: dict):
    """One y-range per log row: from the group's floor (a decade lower, hatched, if the floor is numerical)
    to the decade above the row's largest value over its six panels."""
    n = len(rows)
    for k, (_, draw_fn, group) in enumerate(rows):
        if group is None:
            continue
        floor, numerical = floors_mod.plot_floor(floors, group)
        lo = floor / 10 if numerical else floor
        top = max(
            float(np.abs(runs(c, v, neso)[draw_fn.signal]).max())
            for c in STRATEGIES
            for v in runs.speeds()
            for neso in (False, True)
        )
        for a in (axes[r * n + k, c] for r in range(2) for c in range(3)):
            log_axis(a, lo, 2 * top)
            if numerical:
                a.axhspan(lo, floor, **FLOOR_BAND, label="numerical floor (levels set by the step)")


def _bottom(floors: dict, group: str) -> float:
    floor, numerical = floors_mod.plot_floor(floors, group)
    return floor / 10 if numerical else floor


def pose_errors(runs: Runs, floors: dict):
    lo = _bottom(floors, "pose")
    rows = [
        ("$|e_x|$ [m]", _abs("e_x", lo), "pose"),
        ("$|e_y|$ [m]", _abs("e_y", lo), "pose"),
        (r"$|e_\theta|$ [rad]", _abs("e_theta", lo), "pose"),
    ]
    fig, axes = _grid(runs, rows, height_per_row=0.85)
    _log_rows(runs, axes, rows, floors)
    top_legend(fig, axes[2, 0], ncol=4)
    return fig


def _speed(ax, r, c):
    plot(ax, r["t"], r["v"], c, lw=0.8)
    if c == STRATEGIES[-1]:  # the reference last, on top of the lines that follow it
        plot(ax, r["t"], r["v_ref"], "reference", lw=1.0, zorder=5)


def velocity_errors(runs: Runs, floors: dict):
    lo = _bottom(floors, "velocity")
    rows = [
        ("$|e_v|$ [m/s]", _abs("e_v", lo), "velocity"),
        (r"$|e_\omega|$ [rad/s]", _abs("e_omega", lo), "velocity"),
        ("$v$ [m/s]", _speed, None),
    ]
    fig, axes = _grid(runs, rows, height_per_row=0.9)
    _log_rows(runs, axes, rows, floors)
    n = len(rows)
    for k in range(n):  # the linear speed row: one range for all six panels
        if rows[k][2] is None:
            same = [axes[r * n + k, c] for r in range(2) for c in range(3)]
            lo_v = min(a.get_ylim()[0] for a in same)
            hi_v = max(a.get_ylim()[1] for a in same)
            for a in same:
                a.set_ylim(lo_v, hi_v)
    top_legend(fig, [axes[0, 0], axes[2, 0]], ncol=3)
    return fig
