"""Figure A of REPORT.md (figures/verdict_cells.*), drawn from result files only (verdict.py writes it): ours /
paper for the 108 cells of Tables 3-8 on a ratio axis (0.5x ... 2x), one panel per path and metric, the
strategies in their Figures 4-18 style, NESO off / on by marker (circle / square); the default reading
filled, the axis sized to fill the panels with it, its median ratio drawn and written on each panel with the
cells below the paper and within 20 % (readings.WITHIN_20, the bottom line's count); the best-fit reading of
the search hollow, a point off the scale clipped to the edge as a hollow triangle; a cross on the top edge
above every cell-metric whose lowest strategy (within the tie bands) is not the paper's.  ``cells_caption``
writes its caption from the same files.

Reads (by column name): results/features.csv and results/readings_best_fit.csv (trajectory, strategy, speed,
neso, RMS_xy, RMS_theta), data/paper_tables.csv (features.paper_features), results/readings.csv (changes,
within_20pct), results/readings_cv.csv (the "all" row's chosen_flips), results/band.csv (each default cell's measured
errors, for the crosses).
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import FixedLocator, NullLocator  # noqa: E402

from .. import style  # noqa: E402
from ..analysis.band import BAND_CSV, PAPER_BAND, load_errors  # noqa: E402
from ..analysis.cells import cells_of  # noqa: E402
from ..analysis.claims import measured_table  # noqa: E402
from ..analysis.features import paper_features  # noqa: E402
from ..analysis.readings import CELL_METRICS, WITHIN_20, cell_scores, load_cv, within_20  # noqa: E402
from ..paper import METRICS, PATH_LABEL, PATHS, STRATEGIES, speeds  # noqa: E402

METRIC_TEX = {"RMS_xy": "RMS$_{xy}$", "RMS_theta": r"RMS$_\theta$"}
KEY = ["trajectory", "strategy", "speed", "neso"]
SPREAD = 0.26  # [speed slots] the three strategies and two NESO settings side by side within a speed
RATIO_TICKS = (0.25, 0.33, 0.4, 0.5, 0.67, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0)  # labelled ratios, where in range
MARGIN = 1.12  # the ratio axis reaches this factor beyond the default reading's extreme cells


def x_of(i: int, s: str, n: bool) -> float:
    k = STRATEGIES.index(s) * 2 + int(n)
    return i + SPREAD * (k / (2 * len(STRATEGIES) - 1) - 0.5) * 2


def ratios(X: pd.DataFrame, P: pd.DataFrame, metric: str) -> pd.Series:
    """ours / paper per cell (index KEY)."""
    return X.set_index(KEY)[metric] / P.set_index(KEY)[metric]


def ratio_range(values) -> tuple[float, float]:
    """The ratio axis: the default reading's cells with MARGIN to spare, the 20 % band and 1 always inside."""
    r = np.asarray(values, dtype=float)
    r = r[np.isfinite(r) & (r > 0)]
    return min(WITHIN_20[0] / MARGIN, r.min() / MARGIN), max(WITHIN_20[1] * MARGIN, r.max() * MARGIN)


def ratio_text(r: float) -> str:
    return f"{r:.2f}\u00d7"


def _flips(cv: pd.DataFrame) -> str:
    return str(cv[cv.train == "all"].chosen_flips.iloc[0]) or "the defaults"


def cell_summary(F: pd.DataFrame, P: pd.DataFrame) -> dict:
    """The default reading's cells against the paper's: per panel (path, metric) and over all 108 cells, the
    median ratio, the cells below the paper and the cells within 20 % (readings.within_20)."""
    out = {}
    every = []
    for m in METRICS:
        r = ratios(F, P, m)
        every.append(r)
        for p in PATHS:
            rp = r[r.index.get_level_values("trajectory") == p]
            out[(p, m)] = _summary(rp.to_numpy())
    out["all"] = _summary(pd.concat(every).to_numpy())
    return out


def _summary(r: np.ndarray) -> dict:
    return {
        "n": int(r.size),
        "median": float(np.exp(np.median(np.log(r)))),
        "below": int(np.sum(r < 1)),
        "within": int(np.sum(within_20(r))),
    }


NOTE_PT = 5.6  # [pt] the panel's counts, between its title and its top edge
LINE_PT = 1.35 * NOTE_PT  # [pt] one line of the counts (linespacing 1.1 of the font's line height)
NOTE_GAP = 6.0  # [pt] from the top edge (clear of the crosses and triangles drawn on it) to the counts


def _note(k: dict, off: list[float]) -> str:
    """A panel's counts (cell_summary's), a line each short enough for a third of the figure's width."""
    note = (
        f"median {ratio_text(k['median'])}; below the paper {k['below']}/{k['n']}\nwithin 20 % {k['within']}/{k['n']}"
    )
    if off:
        far = max(off, key=lambda r: abs(math.log(r)))
        note += f"\nbest fit off the scale: {len(off)}, up to {ratio_text(far)}"
    return note


def _head(row, titles: list[str], notes: list[str]) -> None:
    """Each panel of a row: its counts above its top edge, outside the data, and its title above them, every
    title of the row at one height."""
    lines = max(n.count("\n") + 1 for n in notes)
    for ax, title, note in zip(row, titles, notes):
        ax.annotate(
            note,
            (0.5, 1.0),
            xycoords="axes fraction",
            xytext=(0, NOTE_GAP),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=NOTE_PT,
            color=style.INK,
            linespacing=1.1,
        )
        ax.set_title(title, pad=NOTE_GAP + lines * LINE_PT + 2)


def cells_figure(F: pd.DataFrame, B: pd.DataFrame | None, P: pd.DataFrame, errors: pd.DataFrame):
    """F: our features (default reading), B: the best-fit reading's RMS (or None), P: the paper's, errors: F's
    measured errors (results/band.csv)."""
    agree = dict(zip(CELL_METRICS, cell_scores(measured_table(F, errors), cells_of(P, PAPER_BAND))[0]))
    summ = cell_summary(F, P)
    fig, axes = plt.subplots(len(METRICS), len(PATHS), figsize=(style.WIDTH, 4.9), layout="constrained", sharey=True)
    lo, hi = ratio_range(np.concatenate([ratios(F, P, m).to_numpy() for m in METRICS]))
    for row, m in enumerate(METRICS):
        ours, best = ratios(F, P, m), (ratios(B, P, m) if B is not None else None)
        notes = []
        for col, p in enumerate(PATHS):
            ax, levels = axes[row, col], speeds(p)
            ax.set_yscale("log")
            ax.axhspan(*WITHIN_20, **style.TOLERANCE, label=f"within 20 % ({WITHIN_20[0]:g}-{WITHIN_20[1]:g}\u00d7)")
            ax.axhline(1.0, **style.GUIDE)
            off = []
            for s in STRATEGIES:
                for n in (False, True):
                    x = [x_of(i, s, n) for i in range(len(levels))]
                    kw = dict(marker=style.NESO_MARKER[n], ms=3.4, lw=0.8)
                    style.plot(ax, x, [ours[(p, s, v, n)] for v in levels], s, label=style.name(s), **kw)
                    if best is None:
                        continue
                    y = np.array([best[(p, s, v, n)] for v in levels])
                    shown = np.clip(y, lo, hi)
                    style.plot(ax, x, shown, s, label="_", **(kw | dict(lw=0.4, ms=3.8)), **style.COMPARE)
                    for xi, yi in zip(x, y):
                        if not lo <= yi <= hi:  # off the scale: a hollow triangle on the edge it leaves by
                            off.append(yi)
                            ax.plot(
                                xi,
                                1.0 if yi > hi else 0.0,
                                ls="",
                                marker="^" if yi > hi else "v",
                                ms=5,
                                mew=0.7,
                                color=style.colour(s),
                                transform=ax.get_xaxis_transform(),
                                clip_on=False,
                                zorder=6,
                                **style.COMPARE,
                            )
            for i, v in enumerate(levels):
                for n in (False, True):
                    if agree[(p, v, n, m)] == 0:  # above the off-scale triangles, which can pile up there
                        x = np.mean([x_of(i, s, n) for s in STRATEGIES])
                        ax.plot(x, 1.0, **style.MISMATCH, transform=ax.get_xaxis_transform(), clip_on=False, zorder=8)
            k = summ[(p, m)]
            ax.axhline(
                k["median"], color=style.INK, lw=0.7, ls=(0, (4, 2)), zorder=1.5, label="median, default reading"
            )
            notes.append(_note(k, off))
            ax.set_xticks(range(len(levels)), [f"{v:g}" for v in levels])
            ax.set_xlim(-0.5, len(levels) - 0.5)
            ax.set_ylim(lo, hi)
            ax.yaxis.set_major_locator(FixedLocator([t for t in RATIO_TICKS if lo <= t <= hi]))
            ax.yaxis.set_major_formatter(plt.FuncFormatter(lambda y, _: f"{y:g}\u00d7"))
            ax.yaxis.set_minor_locator(NullLocator())
            if row == len(METRICS) - 1:
                ax.set_xlabel("speed [m/s]")
            if col == 0:
                ax.set_ylabel("ours / paper")
        _head(axes[row], [f"{PATH_LABEL[p]}: {METRIC_TEX[m]}" for p in PATHS], notes)
    a = axes[0, 0]
    for n in (False, True):
        a.plot(
            [], [], color=style.MUTED, ls="", marker=style.NESO_MARKER[n], ms=3.4, label=f"NESO {'on' if n else 'off'}"
        )
    a.plot([], [], color=style.INK, ls="-", lw=0.8, marker="o", ms=3.4, label="default reading (filled)")
    if B is not None:
        a.plot(
            [],
            [],
            color=style.INK,
            ls="-",
            lw=0.4,
            marker="o",
            ms=3.8,
            label="best-fit reading (hollow)",
            **style.COMPARE,
        )
        a.plot(
            [],
            [],
            color=style.INK,
            ls="",
            marker="^",
            ms=5,
            label="best fit off the scale (on the edge)",
            **style.COMPARE,
        )
    a.plot([], [], **style.MISMATCH, label="lowest strategy is not the paper's (default reading)")
    style.top_legend(
        fig, list(axes.flat), ncol=3, handlelength=3.2
    )  # handles long enough to show each line style; 3 columns fit WIDTH
    return fig


def cells_caption() -> str:
    """Figure A's caption, from the files the figure reads."""
    F, B, P = pd.read_csv("results/features.csv"), pd.read_csv("results/readings_best_fit.csv"), paper_features()
    R, cv = pd.read_csv("results/readings.csv", keep_default_na=False), load_cv()
    default = R[R.changes == 0].iloc[0]
    summ, bsumm = cell_summary(F, P), cell_summary(B, P)
    k, n = summ["all"], summ["all"]["n"]
    assert k["within"] == round(float(default.within_20pct) * n), "Figure A and readings.csv count within 20 % apart"
    agree = cell_scores(measured_table(F, load_errors(BAND_CSV)), cells_of(P, PAPER_BAND))[0]
    return (
        f"**Figure A.** Ours / paper for every cell of Tables 3-8 (one panel per path and metric; strategies by "
        f"colour and line style as in Figures 4-18; NESO off / on: circle / square). Filled: the default reading; "
        f"ours is below the paper in {k['below']} of the {n} cells (median ratio {ratio_text(k['median'])}, dashed "
        f"per panel, written with the panel's counts) and within 20 % of it, {WITHIN_20[0]:g}-{WITHIN_20[1]:g}x "
        f"(shaded), in {k['within']} of {n}: the bottom line's {100 * default.within_20pct:.0f} %. Hollow: the "
        f"best-fit reading of the search ({_flips(cv)}; below the paper in {bsumm['all']['below']}, within 20 % in "
        f"{bsumm['all']['within']}, median {ratio_text(bsumm['all']['median'])}), under the filled marker where it "
        "leaves a strategy's runs unchanged; the axis is sized on the default reading, so a best-fit cell off it is "
        f"a hollow triangle on the edge (the panel gives how many and the largest). A cross on the top edge: the "
        f"lowest strategy of that cell-metric is not the paper's under the default reading "
        f"({int(np.sum(agree == 0))} of {len(agree)}; the {int(np.sum(agree == 0.5))} tied within the band are not "
        "marked)."
    )
