"""Figures 4-18 of the paper, drawn from result files only (no simulation here).

    python -m replication figures 4 [5 ...] [--results results/runs] [--out figures]
    python -m replication figures all

Per trajectory (circle 4-8, eight 9-13, square 14-18), in the paper's order:
    paths without NESO (three speeds, zoom inset, start pose and direction), paths with NESO, pose
    errors |e| on log axes (a-c without NESO, d-f with), velocity errors |e_v|, |e_omega| on log axes
    and the speed v against v_ref (same layout), armature voltages u_r, u_l of all three strategies
    (linear, clipped to the operating range with the peaks annotated, +-12 V lines, a zoom of the
    proposed law's limit cycle).  The disturbance window is shaded in every time series.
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
from matplotlib.patches import Rectangle  # noqa: E402

from ..engine.result import (
    SimResult,  # noqa: E402
    load_cell,
)
from ..outputs import save_figure  # noqa: E402
from ..paper import FIGURES, STRATEGIES, figure_stem, speeds  # noqa: E402
from ..style import STYLE, WIDTH, plot, top_legend  # noqa: E402

PANEL = "abcdef"
# zoom inset: (fraction of the run whose reference point is zoomed, inset box in axes fractions)
INSET = {
    "circle": (0.5, [0.32, 0.3, 0.36, 0.36]),
    "eight": (0.45, [0.36, 0.62, 0.28, 0.36]),
    "square": (0.5, [0.32, 0.3, 0.36, 0.36]),
}
ZOOM = 0.15  # [m] half-width of the path zoom
U_SUPPLY = 12.0  # [V] Qbot 2 supply: drawn for reference, not enforced in the paper's runs (sim.u_max = inf)
FLOOR = 1e-12  # plotted floor of |e| on the log axes (each row shows DECADES below its maximum)
DECADES = {"pose": 4, "velocity": 9}  # the proposed law's |e_v| sits near 3e-8 (its command rides the limit cycle)
WINDOW = dict(color="0.85", lw=0, zorder=0)  # the disturbance window


class Runs:
    """Lazy loader of result files for one trajectory."""

    def __init__(self, root: Path, traj: str):
        self.root, self.traj, self._cache = Path(root), traj, {}

    def __call__(self, ctrl: str, speed: float, neso: bool) -> SimResult:
        key = (ctrl, speed, neso)
        if key not in self._cache:
            self._cache[key] = load_cell(self.root, self.traj, ctrl, speed, neso)
        return self._cache[key]


def window(r: SimResult) -> tuple[float, float] | None:
    """The disturbance window [t1 T, t2 T) of a run [s] (None if the disturbance is off)."""
    d, T = r.config["disturbance"], r["t"][-1]
    return (d["t1"] * T, d["t2"] * T) if d["enabled"] and d["t2"] > d["t1"] else None


def shade(ax, r: SimResult, label: bool = False) -> None:
    w = window(r)
    if w:
        ax.axvspan(*w, **WINDOW, label="disturbance window" if label else None)


# ------------------------------------------------------------------------------------------ paths
def paths(runs: Runs, neso: bool):
    vs = speeds(runs.traj)
    fig, axes = plt.subplots(1, 3, figsize=(WIDTH, 2.8), layout="constrained")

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
        x0, y0, th0 = ref["x"][0], ref["y"][0], ref["theta"][0]
        L = 0.1 * float(np.ptp(ref["x_ref"]))  # heading arrow, a tenth of the path's width
        ax.plot(x0, y0, "o", color="black", ms=3.5, zorder=5, label="start pose (arrow: heading)")
        ax.annotate(
            "",
            xy=(x0 + L * np.cos(th0), y0 + L * np.sin(th0)),
            xytext=(x0, y0),
            arrowprops=dict(arrowstyle="-|>", color="black", lw=0.8, mutation_scale=7),
            zorder=5,
        )
        j, k = int(0.1 * ref["t"].size), int(0.1 * ref["t"].size) + 5  # direction of travel on the reference
        ax.annotate(
            "",
            xy=(ref["x_ref"][k], ref["y_ref"][k]),
            xytext=(ref["x_ref"][j], ref["y_ref"][j]),
            arrowprops=dict(arrowstyle="-|>", color="black", lw=0, mutation_scale=10),
            zorder=5,
        )
        # zoom on the reference point in the middle of the disturbance window, marked by a square (no
        # connector lines: they would run across the paths), equal aspect, with ticks
        frac, box = INSET[runs.traj]
        i = int(frac * (ref["t"].size - 1))
        cx, cy = ref["x_ref"][i], ref["y_ref"][i]
        ax.add_patch(Rectangle((cx - ZOOM, cy - ZOOM), 2 * ZOOM, 2 * ZOOM, fill=False, ec="0.2", lw=0.6, zorder=6))
        ins = ax.inset_axes(box)
        ins.set_in_layout(False)
        draw_paths(ins, v)
        ins.set_xlim(cx - ZOOM, cx + ZOOM)
        ins.set_ylim(cy - ZOOM, cy + ZOOM)
        ins.set_aspect("equal", adjustable="box")
        ins.set_xticks(np.round([cx - ZOOM / 1.5, cx + ZOOM / 1.5], 2))
        ins.set_yticks(np.round([cy - ZOOM / 1.5, cy + ZOOM / 1.5], 2))
        ins.tick_params(labelsize=5, length=2, pad=1)
        ins.set_title(f"zoom {2 * ZOOM:g} m x {2 * ZOOM:g} m", fontsize=5, pad=1)
        ins.grid(False)
    axes[0].set_ylabel("y [m]")
    top_legend(fig, axes[0], ncol=5)
    return fig


# ------------------------------------------------------------------------------------------ time series
def _grid(runs: Runs, rows: list[tuple], height_per_row=0.95):
    """Panels (a-c without NESO, d-f with) x speeds, each panel a stack of ``rows``: (label, draw(ax, run,
    strategy), decades shown on a log axis or None).  Each signal row shares its y-limits over the speeds
    and both NESO settings; the disturbance window is shaded (legend entry on the first block's last row)."""
    vs = speeds(runs.traj)
    n = len(rows)
    fig = plt.figure(figsize=(WIDTH, height_per_row * 2 * n + 0.5), layout="constrained")
    blocks = fig.subfigures(2, 1, hspace=0.03)
    axes = np.empty((2 * n, 3), dtype=object)
    for row, (neso, sub) in enumerate(zip((False, True), blocks)):
        axes[row * n : (row + 1) * n] = sub.subplots(n, 3, sharex="col")
        for col, v in enumerate(vs):
            for k, (ylabel, draw_fn, _) in enumerate(rows):
                ax = axes[row * n + k, col]
                for c in STRATEGIES:
                    draw_fn(ax, runs(c, v, neso), c)
                shade(ax, runs("proposed", v, neso), label=(row, col, k) == (0, 0, n - 1))
                if k == 0:
                    ax.set_title(f"({PANEL[3 * row + col]}) {v} m/s, {'with' if neso else 'without'} NESO")
                if col == 0:
                    ax.set_ylabel(ylabel)
        for ax in axes[(row + 1) * n - 1]:
            ax.set_xlabel("t [s]")
        sub.align_ylabels(axes[row * n : (row + 1) * n, 0])
    for k in range(n):  # one y-range per signal row
        same = [axes[r * n + k, c] for r in range(2) for c in range(3)]
        lo = min(a.get_ylim()[0] for a in same)
        hi = max(a.get_ylim()[1] for a in same)
        if rows[k][2]:
            lo = max(lo, hi / 10 ** rows[k][2])
        for a in same:
            a.set_ylim(lo, hi)
    return fig, axes


def _abs_log(name: str):
    def draw_fn(ax, r, c):
        plot(ax, r["t"], np.maximum(np.abs(r[name]), FLOOR), c)
        ax.set_yscale("log")

    return draw_fn


def pose_errors(runs: Runs):
    d = DECADES["pose"]
    rows = [
        ("$|e_x|$ [m]", _abs_log("e_x"), d),
        ("$|e_y|$ [m]", _abs_log("e_y"), d),
        (r"$|e_\theta|$ [rad]", _abs_log("e_theta"), d),
    ]
    fig, axes = _grid(runs, rows, height_per_row=0.75)
    top_legend(fig, axes[2, 0], ncol=4)
    return fig


def _speed(ax, r, c):
    plot(ax, r["t"], r["v"], c)
    if c == STRATEGIES[-1]:
        plot(ax, r["t"], r["v_ref"], "reference")


def velocity_errors(runs: Runs):
    d = DECADES["velocity"]
    rows = [
        ("$|e_v|$ [m/s]", _abs_log("e_v"), d),
        (r"$|e_\omega|$ [rad/s]", _abs_log("e_omega"), d),
        ("$v$ [m/s]", _speed, None),
    ]
    fig, axes = _grid(runs, rows, height_per_row=0.8)
    top_legend(fig, axes[2, 0], ncol=5)
    return fig


# ------------------------------------------------------------------------------------------ voltages
def limit_cycle(t, u) -> tuple[float, float]:
    """(frequency [Hz], peak-to-peak [V]) of the oscillation of u about its mean over the record t."""
    d = u - u.mean()
    crossings = np.count_nonzero(np.diff(np.signbit(d)))
    return crossings / 2 / (t[-1] - t[0]), float(u.max() - u.min())


def control(runs: Runs):
    """Armature voltages of the three strategies, one row per channel; linear axes clipped to the
    operating range with the clipped peaks annotated; +-12 V lines; a zoom of the proposed law's band."""
    vs = speeds(runs.traj)
    fig, axes = plt.subplots(4, 3, figsize=(WIDTH, 6.2), sharex="col", layout="constrained")
    for block, neso in enumerate((False, True)):
        for col, v in enumerate(vs):
            rs = {c: runs(c, v, neso) for c in STRATEGIES}
            for ch, name in enumerate(("u_r", "u_l")):
                ax = axes[2 * block + ch, col]
                shade(ax, rs["proposed"], label=(block, col, ch) == (0, 0, 0))
                for c, r in rs.items():
                    plot(ax, r["t"], r[name], c, lw=0.6)
                lim = max(1.5 * U_SUPPLY, *(1.5 * np.percentile(np.abs(r[name]), 99) for r in rs.values()))
                ax.set_ylim(-lim, lim)
                for sgn in (1, -1):
                    ax.axhline(
                        sgn * U_SUPPLY,
                        color="black",
                        lw=0.6,
                        ls=(0, (2, 2)),
                        label="$\\pm$12 V supply (not enforced)" if (block, col, ch, sgn) == (0, 0, 0, 1) else None,
                    )
                peaks = {c: float(np.abs(r[name]).max()) for c, r in rs.items()}
                short = {"group2": "G2", "group1": "G1", "proposed": "proposed"}
                clipped = [f"{short[c]} {p:.0f}" for c, p in peaks.items() if p > lim]
                if clipped:
                    ax.text(
                        0.99,
                        0.02,
                        "clipped, peaks [V]: " + ", ".join(clipped),
                        transform=ax.transAxes,
                        ha="right",
                        va="bottom",
                        fontsize=5.5,
                        bbox=dict(fc="white", ec="none", pad=0.5),
                    ).set_in_layout(False)
                title = f"({PANEL[3 * block + col]}) {v} m/s, {'with' if neso else 'without'} NESO" if ch == 0 else None
                if title:
                    ax.set_title(title)
                if col == 0:
                    ax.set_ylabel(f"${name[0]}_{name[2]}$ [V]")
                if ch == 0:  # zoom on the proposed law's band late in the run
                    r = rs["proposed"]
                    t0 = 0.85 * r["t"][-1]
                    m = (r["t"] >= t0) & (r["t"] < t0 + 1.0)
                    f, pp = limit_cycle(r["t"][m], r[name][m])
                    zm = (r["t"] >= t0) & (r["t"] < t0 + 0.2)
                    ins = ax.inset_axes([0.6, 0.6, 0.38, 0.3])
                    ins.set_in_layout(False)
                    plot(ins, r["t"][zm], r[name][zm], "proposed", lw=0.6)
                    ins.tick_params(labelsize=5, length=2, pad=1)
                    ins.set_title(f"proposed, record: {f:.0f} Hz, {pp:.2g} V p-p", fontsize=5, pad=1)
                    ins.grid(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    top_legend(fig, axes[0, 0], ncol=5)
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
