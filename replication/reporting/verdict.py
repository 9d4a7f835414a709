"""The verdict at a glance (REPORT.md's opening and section 9), drawn from result files only:

    python -m replication verdict   # figures/verdict_cells.*, verdict_claims.*, verdict_sensitivity.*

verdict_cells        log10(ours / paper) for the 108 cells of Tables 3-8: one panel per path and metric, the
                     strategies in their Figures 4-18 style, NESO off / on by marker (circle / square), the
                     default reading filled and the best-fit reading of the search hollow on thin lines, the
                     +-20 % band shaded, a cross on the top edge above every cell-metric whose lowest strategy
                     (within the tie bands) is not the paper's under the default reading;
verdict_claims       the scorecard (analysis/scorecard.py): every ledger row against our default reading, the
                     share of the readings in which it holds, the paper's own Tables 3-8 (as printed and
                     without the cells D-TABLES suspects) and the digital 1 kHz profile;
verdict_sensitivity  each claim's verdict under each one-at-a-time choice (results/sensitivity.csv): a tick
                     holds, a cross fails, "=" a tie; a verdict that differs from the defaults' is framed.
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from .. import style  # noqa: E402
from ..analysis.band import BAND_CSV, PAPER_BAND, load_errors  # noqa: E402
from ..analysis.cells import cells_of  # noqa: E402
from ..analysis.claims import measured_table  # noqa: E402
from ..analysis.features import paper_features  # noqa: E402
from ..analysis.readings import CELL_METRICS, cell_scores  # noqa: E402
from ..outputs import save_figure  # noqa: E402
from ..paper import METRICS, PATH_LABEL, PATHS, STRATEGIES, speeds  # noqa: E402

BAND_20 = math.log10(1.2)
METRIC_TEX = {"RMS_xy": "RMS$_{xy}$", "RMS_theta": r"RMS$_\theta$"}
KEY = ["trajectory", "strategy", "speed", "neso"]
NESO_MARKER = {False: style.FACTOR_MARKERS[0], True: style.FACTOR_MARKERS[1]}
SPREAD = 0.26  # [speed slots] the three strategies and two NESO settings side by side within a speed
COLUMNS = {
    "default": "ours:\ndefault reading",
    "readings": "ours: readings\nwhere it holds",
    "paper": "paper's own\nTables 3-8",
    "paper_clean": "... without the\nsuspect cells",
    "digital": "ours: digital\n1 kHz profile",
}


SYMBOL = {"holds": "\u2713", "fails": "\u2717", "tie": "=", "n/a": "n/a"}  # the sensitivity map's cells


def _log_ratio(F: pd.DataFrame, P: pd.DataFrame, metric: str) -> pd.Series:
    return np.log10(F.set_index(KEY)[metric] / P.set_index(KEY)[metric])


def _x(i: int, s: str, n: bool) -> float:
    k = STRATEGIES.index(s) * 2 + int(n)
    return i + SPREAD * (k / (2 * len(STRATEGIES) - 1) - 0.5) * 2


def cells_figure(F: pd.DataFrame, B: pd.DataFrame | None, P: pd.DataFrame, errors: pd.DataFrame):
    """F: our features (default reading), B: the best-fit reading's RMS (or None), P: the paper's, errors: F's
    measured errors (results/band.csv)."""
    agree = dict(zip(CELL_METRICS, cell_scores(measured_table(F, errors), cells_of(P, PAPER_BAND))[0]))
    fig, axes = plt.subplots(len(METRICS), len(PATHS), figsize=(style.WIDTH, 4.4), layout="constrained", sharey=True)
    ratios = [10 ** _log_ratio(X, P, m) for X in (F, B) if X is not None for m in METRICS]
    lim = style.log_ratio_range(np.concatenate([r.to_numpy() for r in ratios]), 0.25)
    for r, m in enumerate(METRICS):
        ours, best = _log_ratio(F, P, m), (_log_ratio(B, P, m) if B is not None else None)
        for c, p in enumerate(PATHS):
            ax, levels = axes[r, c], speeds(p)
            ax.axhspan(-BAND_20, BAND_20, **style.TOLERANCE, label="within 20 % of the paper")
            ax.axhline(0, **style.GUIDE)
            for s in STRATEGIES:
                for n in (False, True):
                    x = [_x(i, s, n) for i in range(len(levels))]
                    kw = dict(marker=NESO_MARKER[n], ms=3.2, lw=0.8)
                    style.plot(
                        ax, x, [ours[(p, s, v, n)] for v in levels], s, label=style.name(s) if not n else "_", **kw
                    )
                    if best is not None:
                        y = [best[(p, s, v, n)] for v in levels]
                        style.plot(ax, x, y, s, label="_", mfc="none", **(kw | dict(lw=0.4, ms=3.6)))
            for i, v in enumerate(levels):
                for n in (False, True):
                    if agree[(p, v, n, m)] == 0:
                        x = np.mean([_x(i, s, n) for s in STRATEGIES])
                        ax.plot(x, 1.0, **style.MISMATCH, transform=ax.get_xaxis_transform(), clip_on=False)
            ax.set_xticks(range(len(levels)), [f"{v:g}" for v in levels])
            ax.set_xlim(-0.5, len(levels) - 0.5)
            ax.set_ylim(-lim, lim)
            ax.set_title(f"{PATH_LABEL[p]}: {METRIC_TEX[m]}", pad=8)
            if r == len(METRICS) - 1:
                ax.set_xlabel("speed [m/s]")
            if c == 0:
                ax.set_ylabel("log$_{10}$(ours / paper)")
    a = axes[0, 0]
    for n in (False, True):
        a.plot([], [], color=style.MUTED, ls="", marker=NESO_MARKER[n], ms=3.2, label=f"NESO {'on' if n else 'off'}")
    a.plot([], [], color=style.INK, ls="-", lw=0.8, marker="o", ms=3.2, label="default reading (filled)")
    if best is not None:
        a.plot(
            [], [], color=style.INK, ls="-", lw=0.4, marker="o", mfc="none", ms=3.6, label="best-fit reading (hollow)"
        )
    a.plot([], [], **style.MISMATCH, label="lowest strategy is not the paper's (default reading)")
    style.top_legend(fig, list(axes.flat), ncol=4, handlelength=3.2)  # long enough to show each line style
    return fig


def _grid(ax, cells: list[list[tuple[str, object]]], rows: list[str], columns: list[str], framed=None):
    """A grid of coloured cells: ``cells[i][j]`` = (text, verdict or share for the colour)."""
    for i, row in enumerate(cells):
        for j, (text, what) in enumerate(row):
            fill = style.verdict_colour(what)
            ax.add_patch(Rectangle((j, i), 1, 1, facecolor=fill, edgecolor=style.CELL_GAP, lw=1.0))
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=6.5, color=style.INK)
            if framed is not None and framed[i][j]:
                ax.add_patch(Rectangle((j + 0.04, i + 0.08), 0.92, 0.84, fill=False, edgecolor=style.INK, lw=1.0))
    ax.set_xlim(0, len(columns))
    ax.set_ylim(len(rows), 0)
    ax.set_xticks(np.arange(len(columns)) + 0.5, columns, fontsize=6.5)
    ax.xaxis.tick_top()
    ax.set_yticks(np.arange(len(rows)) + 0.5, rows, fontsize=6.5)
    ax.tick_params(length=0)
    ax.grid(False)
    for side in ax.spines.values():
        side.set_visible(False)


def _short(text: str, width: int = 70) -> str:
    return textwrap.shorten(text, width, placeholder=" ...")


def claims_figure(S: pd.DataFrame):
    """The scorecard (results/scorecard.csv)."""
    cells = []
    for r in S.itertuples():
        share = r.readings_holds / r.readings_judged if r.readings_judged else "n/a"
        across = f"{r.readings_holds}/{r.readings_judged}" if r.readings_judged > 1 else "-"
        cells.append(
            [
                (r.default, r.default),
                (across, share if r.readings_judged > 1 else "n/a"),
                *[(_cell(getattr(r, k)), getattr(r, k)) for k in ("paper", "paper_clean", "digital")],
            ]
        )
    rows = [f"{r.id}  {_short(r.claim)}" for r in S.itertuples()]
    fig, ax = plt.subplots(figsize=(style.WIDTH, 0.6 + 0.19 * len(rows)), layout="constrained")
    _grid(ax, cells, rows, list(COLUMNS.values()))
    return fig


def _cell(verdict: str) -> str:
    return {"not in the tables": "not in tables", "": "-"}.get(verdict, verdict)


def sensitivity_figure(V: pd.DataFrame):
    """Verdicts of results/sensitivity.csv, one row per choice, one column per claim; framed where the
    verdict differs from the defaults'."""
    claims = list(dict.fromkeys(V.claim))
    choices = list(dict.fromkeys(zip(V.deviation, V.choice)))
    W = V.set_index(["deviation", "choice", "claim"]).verdict
    base = {c: W[("-", "defaults", c)] for c in claims}
    cells = [[(SYMBOL.get(W[(d, ch, c)], W[(d, ch, c)]), W[(d, ch, c)]) for c in claims] for d, ch in choices]
    framed = [[W[(d, ch, c)] != base[c] and ch != "defaults" for c in claims] for d, ch in choices]
    rows = [f"{d}: {_short(ch, 48)}" if d != "-" else ch for d, ch in choices]
    fig, ax = plt.subplots(figsize=(style.WIDTH, 0.6 + 0.19 * len(rows)), layout="constrained")
    _grid(ax, cells, rows, claims, framed)
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="figures")
    a = ap.parse_args(argv)
    plt.rcParams.update(style.STYLE)
    F = pd.read_csv("results/features.csv")
    B = pd.read_csv("results/readings_best_fit.csv")
    save_figure(cells_figure(F, B, paper_features(), load_errors(BAND_CSV)), f"{a.out}/verdict_cells")
    save_figure(claims_figure(pd.read_csv("results/scorecard.csv", keep_default_na=False)), f"{a.out}/verdict_claims")
    S = pd.read_csv("results/sensitivity.csv", keep_default_na=False)
    save_figure(sensitivity_figure(S), f"{a.out}/verdict_sensitivity")
    plt.close("all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
