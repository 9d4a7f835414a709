"""Figures 4-18 of the paper, drawn from result files only (no simulation here).

    python -m replication.figures 4 [5 ...] [--results results/runs] [--out figures]
    python -m replication.figures all

Per trajectory (circle 4-8, eight 9-13, square 14-18), in the paper's order:
    paths without NESO (three speeds, zoom inset), paths with NESO, pose errors (a-c without NESO,
    d-f with), velocity errors (same layout), dynamic controller outputs of the proposed strategy
    (same layout).
The style (style.py) is shared with the study figures.  PDF and PNG, written atomically.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import SymmetricalLogLocator  # noqa: E402

from .catalog import FIGURES, STRATEGIES, figure_stem, load_cell, speeds  # noqa: E402
from .outputs import save_figure  # noqa: E402
from .result import SimResult  # noqa: E402
from .style import LINES, STYLE, WIDTH, plot, top_legend  # noqa: E402

PANEL = "abcdef"
# zoom inset: (fraction of the run whose reference point is zoomed, inset box in axes fractions)
INSET = {
    "circle": (0.5, [0.3, 0.3, 0.4, 0.4]),
    "eight": (0.45, [0.3, 0.7, 0.4, 0.28]),
    "square": (0.5, [0.3, 0.3, 0.4, 0.4]),
}


class Runs:
    """Lazy loader of result files for one trajectory."""

    def __init__(self, root: Path, traj: str):
        self.root, self.traj, self._cache = Path(root), traj, {}

    def __call__(self, ctrl: str, speed: float, neso: bool) -> SimResult:
        key = (ctrl, speed, neso)
        if key not in self._cache:
            self._cache[key] = load_cell(self.root, self.traj, ctrl, speed, neso)
        return self._cache[key]


def paths(runs: Runs, neso: bool):
    vs = speeds(runs.traj)
    fig, axes = plt.subplots(1, 3, figsize=(WIDTH, 2.6), layout="constrained")

    def draw_paths(target, v):
        ref = runs("proposed", v, neso)
        plot(target, ref["x_ref"], ref["y_ref"], "reference", lw=1.2)
        for c in STRATEGIES:
            r = runs(c, v, neso)
            plot(target, r["x"], r["y"], c)
        return ref

    for ax, v, p in zip(axes, vs, PANEL):
        ref = draw_paths(ax, v)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"({p}) {v} m/s")
        ax.set_xlabel("x [m]")
        # zoom on the reference point in the disturbance window, inset where the path leaves room
        frac, box = INSET[runs.traj]
        i = int(frac * (ref["t"].size - 1))
        cx, cy, w = ref["x_ref"][i], ref["y_ref"][i], 0.15
        ins = ax.inset_axes(box)
        draw_paths(ins, v)
        ins.set_xlim(cx - w, cx + w)
        ins.set_ylim(cy - w, cy + w)
        ins.set_xticks([])
        ins.set_yticks([])
        ins.grid(False)
        ax.indicate_inset_zoom(ins, edgecolor="0.3", lw=0.6)
    axes[0].set_ylabel("y [m]")
    top_legend(fig, axes[0], ncol=4)
    return fig


def _grid(runs: Runs, signals: list[tuple[str, str]], height_per_row=0.95):
    """Panels (a-c without NESO, d-f with) x speeds, each panel a stack of the given signals."""
    vs = speeds(runs.traj)
    n = len(signals)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.4), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        axes[row * n : (row + 1) * n] = sub.subplots(n, 3, sharex="col")
        for col, v in enumerate(vs):
            for k, (name, ylabel) in enumerate(signals):
                ax = axes[row * n + k, col]
                for c in STRATEGIES:
                    r = runs(c, v, neso)
                    plot(ax, r["t"], r[name], c)
                if k == 0:
                    ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {'with' if neso else 'without'} NESO")
                if col == 0:
                    ax.set_ylabel(ylabel)
        for ax in axes[(row + 1) * n - 1]:
            ax.set_xlabel("t [s]")
        sub.align_ylabels(axes[row * n : (row + 1) * n, 0])
    return fig, axes


def pose_errors(runs: Runs):
    fig, axes = _grid(
        runs, [("e_x", "$e_x$ [m]"), ("e_y", "$e_y$ [m]"), ("e_theta", r"$e_\theta$ [rad]")], height_per_row=0.75
    )
    top_legend(fig, axes[0, 0])
    return fig


def velocity_errors(runs: Runs):
    fig, axes = _grid(runs, [("e_v", "$e_v$ [m/s]"), ("e_omega", r"$e_\omega$ [rad/s]")], height_per_row=0.85)
    for ax in axes.flat:
        ax.set_yscale("symlog", linthresh=1e-2)
        ax.yaxis.set_major_locator(SymmetricalLogLocator(base=100, linthresh=1e-2))
        lo, hi = ax.get_ylim()  # keep the decade ticks when the data stay inside the linear band
        ax.set_ylim(min(lo, -0.1), max(hi, 0.1))
    top_legend(fig, axes[0, 0])
    return fig


def control(runs: Runs):
    """Armature voltages u_r (solid) and u_l (dashed) of the proposed strategy."""
    vs = speeds(runs.traj)
    fig, axes = plt.subplots(2, 3, figsize=(WIDTH, 3.6), sharex="col", layout="constrained")
    for row, neso in enumerate((False, True)):
        for col, v in enumerate(vs):
            ax = axes[row, col]
            r = runs("proposed", v, neso)
            ax.plot(r["t"], r["u_r"], color=LINES["proposed"][1], lw=0.8, label="$u_r$")
            ax.plot(r["t"], r["u_l"], color="#e7298a", lw=0.8, ls=(0, (4, 1.5)), label="$u_l$")
            ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {'with' if neso else 'without'} NESO")
            ax.set_yscale("symlog", linthresh=1.0)
            ax.yaxis.set_major_locator(SymmetricalLogLocator(base=10, linthresh=1.0))
        axes[row, 0].set_ylabel("armature voltage [V]")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(loc="upper right", frameon=False)
    return fig


# how each kind of figure of catalog.FIGURE_KINDS is drawn
DRAW = {
    "paths_noneso": lambda runs: paths(runs, neso=False),
    "paths_neso": lambda runs: paths(runs, neso=True),
    "pose_errors": pose_errors,
    "velocity_errors": velocity_errors,
    "control": control,
}


def draw(number: int, results: str | Path, out: str | Path) -> list[Path]:
    traj, kind = FIGURES[number]
    runs = Runs(Path(results), traj)
    with plt.rc_context(STYLE):
        fig = DRAW[kind](runs)
        paths_out = save_figure(fig, Path(out) / figure_stem(number))
        plt.close(fig)
    return paths_out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("numbers", nargs="+", help="figure numbers 4-18, or 'all'")
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--out", default="figures")
    a = ap.parse_args(argv)
    numbers = sorted(FIGURES) if a.numbers == ["all"] else [int(n) for n in a.numbers]
    for n in numbers:
        if n not in FIGURES:
            ap.error(f"figure {n} is not one of {min(FIGURES)}-{max(FIGURES)}")
        draw(n, a.results, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
