"""Figures 4-18 of the paper, drawn from result files only (no simulation here).

    python -m replication.figures 4 [5 ...] [--results results/runs] [--out figures]
    python -m replication.figures all

Per trajectory (circle 4-8, eight 9-13, square 14-18), in the paper's order:
    paths without NESO (three speeds, zoom inset), paths with NESO, pose errors (a-c without NESO,
    d-f with), velocity errors (same layout), dynamic controller outputs of the proposed strategy
    (same layout).
One style for all: 7.0 in wide (double column), 8 pt sans-serif, no LaTeX; the strategies differ by
line style as well as colour, so the figures read in greyscale.  PDF and PNG, written atomically.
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

from .batch import SPEEDS, STRATEGIES  # noqa: E402
from .outputs import save_figure  # noqa: E402
from .result import SimResult  # noqa: E402
from .tables import run_dir  # noqa: E402

WIDTH = 7.0  # in
STYLE = {
    "font.family": "DejaVu Sans", "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8,
    "legend.fontsize": 7, "xtick.labelsize": 7, "ytick.labelsize": 7, "lines.linewidth": 1.0,
    "axes.grid": True, "grid.linewidth": 0.3, "grid.alpha": 0.5, "savefig.bbox": "tight",
    "savefig.pad_inches": 0.02, "pdf.fonttype": 42, "svg.hashsalt": "replication",
}
# (label, colour, line style): distinct in colour and in greyscale
LINES = {
    "reference": ("reference", "black", (0, (1, 1))),
    "group2": ("Group 2 (AITSMC)", "#9e9e9e", (0, (5, 2))),
    "group1": ("Group 1 (FTNFTSMC)", "#d95f02", (0, (6, 2, 1, 2))),
    "proposed": ("This paper (PTNFTSMC)", "#1f3c88", "-"),
}
KINDS = ("paths_noneso", "paths_neso", "pose_errors", "velocity_errors", "control")
FIGURES = {4 + 5 * i + j: (traj, kind) for i, traj in enumerate(("circle", "eight", "square"))
           for j, kind in enumerate(KINDS)}
PANEL = "abcdef"
# zoom inset: (fraction of the run whose reference point is zoomed, inset box in axes fractions)
INSET = {"circle": (0.5, [0.3, 0.3, 0.4, 0.4]), "eight": (0.45, [0.3, 0.7, 0.4, 0.28]),
         "square": (0.5, [0.3, 0.3, 0.4, 0.4])}


def stem(number: int) -> str:
    traj, kind = FIGURES[number]
    return f"fig{number:02d}_{traj}_{kind}"


class Runs:
    """Lazy loader of result files for one trajectory."""

    def __init__(self, root: Path, traj: str):
        self.root, self.traj, self._cache = Path(root), traj, {}

    def __call__(self, ctrl: str, speed: float, neso: bool) -> SimResult:
        key = (ctrl, speed, neso)
        if key not in self._cache:
            self._cache[key] = SimResult.load(run_dir(self.root, self.traj, ctrl, speed, neso) / "result.npz")
        return self._cache[key]


def _plot(ax, x, y, who, **kw):
    label, colour, ls = LINES[who]
    ax.plot(x, y, color=colour, linestyle=ls, label=label, **kw)


def paths(runs: Runs, neso: bool):
    speeds = SPEEDS[runs.traj]
    fig, axes = plt.subplots(1, 3, figsize=(WIDTH, 2.6), layout="constrained")
    def draw_paths(target, v):
        ref = runs("proposed", v, neso)
        _plot(target, ref["x_ref"], ref["y_ref"], "reference", lw=1.2)
        for c in STRATEGIES:
            r = runs(c, v, neso)
            _plot(target, r["x"], r["y"], c)
        return ref

    for ax, v, p in zip(axes, speeds, PANEL):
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
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, frameon=False, bbox_to_anchor=(0.5, 1.0))
    return fig


def _grid(runs: Runs, signals: list[tuple[str, str]], height_per_row=0.95):
    """Panels (a-c without NESO, d-f with) x speeds, each panel a stack of the given signals."""
    speeds = SPEEDS[runs.traj]
    n = len(signals)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.4), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        axes[row * n:(row + 1) * n] = sub.subplots(n, 3, sharex="col")
        for col, v in enumerate(speeds):
            for k, (name, ylabel) in enumerate(signals):
                ax = axes[row * n + k, col]
                for c in STRATEGIES:
                    r = runs(c, v, neso)
                    _plot(ax, r["t"], r[name], c)
                if k == 0:
                    ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {'with' if neso else 'without'} NESO")
                if col == 0:
                    ax.set_ylabel(ylabel)
        for ax in axes[(row + 1) * n - 1]:
            ax.set_xlabel("t [s]")
        sub.align_ylabels(axes[row * n:(row + 1) * n, 0])
    return fig, axes


def pose_errors(runs: Runs):
    fig, axes = _grid(runs, [("e_x", "$e_x$ [m]"), ("e_y", "$e_y$ [m]"), ("e_theta", r"$e_\theta$ [rad]")],
                      height_per_row=0.75)
    _legend(fig, axes)
    return fig


def velocity_errors(runs: Runs):
    fig, axes = _grid(runs, [("e_v", "$e_v$ [m/s]"), ("e_omega", r"$e_\omega$ [rad/s]")], height_per_row=0.85)
    for ax in axes.flat:
        ax.set_yscale("symlog", linthresh=1e-2)
        ax.yaxis.set_major_locator(SymmetricalLogLocator(base=100, linthresh=1e-2))
        lo, hi = ax.get_ylim()   # keep the decade ticks when the data stay inside the linear band
        ax.set_ylim(min(lo, -0.1), max(hi, 0.1))
    _legend(fig, axes)
    return fig


def control(runs: Runs):
    """Armature voltages u_r (solid) and u_l (dashed) of the proposed strategy."""
    speeds = SPEEDS[runs.traj]
    fig, axes = plt.subplots(2, 3, figsize=(WIDTH, 3.6), sharex="col", layout="constrained")
    for row, neso in enumerate((False, True)):
        for col, v in enumerate(speeds):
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


def _legend(fig, axes):
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False, bbox_to_anchor=(0.5, 1.0))


def draw(number: int, results: str | Path, out: str | Path) -> list[Path]:
    traj, kind = FIGURES[number]
    runs = Runs(Path(results), traj)
    with plt.rc_context(STYLE):
        if kind.startswith("paths"):
            fig = paths(runs, neso=kind == "paths_neso")
        else:
            fig = {"pose_errors": pose_errors, "velocity_errors": velocity_errors, "control": control}[kind](runs)
        paths_out = save_figure(fig, Path(out) / stem(number))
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
