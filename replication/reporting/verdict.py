"""The verdict at a glance (REPORT.md's opening and section 9), drawn from result files only:

    python -m replication verdict   # figures/verdict_cells.*, verdict_claims.*, verdict_sensitivity.*

verdict_cells        ours / paper for the 108 cells of Tables 3-8 on a ratio axis (0.5x ... 2x): one panel per
                     path and metric, strategies in their Figures 4-18 style, NESO off / on by marker (circle /
                     square); the default reading filled, sized to fill the panels, its median ratio drawn and
                     written on each panel with the cells below the paper and within 20 % (readings.WITHIN_20,
                     the bottom line's count); the best-fit reading of the search hollow, a point off the
                     scale clipped to the edge as a hollow triangle; a cross on the top edge above every
                     cell-metric whose lowest strategy (within the tie bands) is not the paper's;
verdict_claims       the scorecard (analysis/scorecard.py): a status column, the rows grouped by status and
                     sorted by the share of the readings in which the claim holds (drawn as a bar), the whole
                     claim texts, the verdicts on our default reading, on the paper's own Tables 3-8 (as
                     printed and without the cells D-TABLES suspects) and under the digital 1 kHz profile;
verdict_sensitivity  each claim's verdict under each one-at-a-time choice (results/sensitivity.csv), the claims
                     in Figure B's order under their status: a tick holds, a cross fails, "=" a tie; a verdict
                     that differs from the defaults' is framed.

The files and columns read (by name): results/features.csv and results/readings_best_fit.csv (trajectory,
strategy, speed, neso, RMS_xy, RMS_theta), data/paper_tables.csv (through features.paper_features),
results/readings.csv (changes, within_20pct; its length is the number of readings), results/readings_cv.csv
(the "all" row's chosen_flips), results/bands.csv (the default reading's band, for the crosses),
results/scorecard.csv (id, claim, status, default, readings_holds, readings_judged, paper, paper_clean,
digital), results/sensitivity.csv (deviation, choice, claim, verdict).  ``cells_caption`` and
``claims_caption`` write the captions REPORT.md prints under Figures A and B from the same files.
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
from matplotlib.ticker import FixedLocator, NullLocator  # noqa: E402

from .. import style  # noqa: E402
from ..analysis.band import load_band  # noqa: E402
from ..analysis.claim_functions import cells_of  # noqa: E402
from ..analysis.features import paper_features  # noqa: E402
from ..analysis.readings import CELL_METRICS, WITHIN_20, cell_scores, load_cv, within_20  # noqa: E402
from ..analysis.scorecard import STATUSES  # noqa: E402
from ..outputs import save_figure  # noqa: E402
from ..paper import METRICS, PATH_LABEL, PATHS, STRATEGIES, speeds  # noqa: E402

METRIC_TEX = {"RMS_xy": "RMS$_{xy}$", "RMS_theta": r"RMS$_\theta$"}
KEY = ["trajectory", "strategy", "speed", "neso"]
SPREAD = 0.26  # [speed slots] the three strategies and two NESO settings side by side within a speed
RATIO_TICKS = (0.25, 0.33, 0.5, 0.67, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0)  # labelled ratios, where in range
MARGIN = 1.12  # the ratio axis reaches this factor beyond the default reading's extreme cells
COLUMNS = {
    "default": "ours:\ndefault\nreading",
    "share": "ours: share of the\nreadings where\nit holds",
    "paper": "paper's\nown Tables\n3-8",
    "paper_clean": "... without\nthe suspect\ncells",
    "digital": "ours:\ndigital\n1 kHz",
}
SYMBOL = {"holds": "\u2713", "fails": "\u2717", "tie": "=", "n/a": "n/a"}  # the sensitivity map's cells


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


def cells_figure(F: pd.DataFrame, B: pd.DataFrame | None, P: pd.DataFrame, band):
    """F: our features (default reading), B: the best-fit reading's RMS (or None), P: the paper's."""
    agree = dict(zip(CELL_METRICS, cell_scores(cells_of(F), cells_of(P), band)[0]))
    summ = cell_summary(F, P)
    fig, axes = plt.subplots(len(METRICS), len(PATHS), figsize=(style.WIDTH, 4.9), layout="constrained", sharey=True)
    lo, hi = ratio_range(np.concatenate([ratios(F, P, m).to_numpy() for m in METRICS]))
    for row, m in enumerate(METRICS):
        ours, best = ratios(F, P, m), (ratios(B, P, m) if B is not None else None)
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
                    if agree[(p, v, n, m)] == 0:
                        x = np.mean([x_of(i, s, n) for s in STRATEGIES])
                        ax.plot(x, 1.0, **style.MISMATCH, transform=ax.get_xaxis_transform(), clip_on=False)
            k = summ[(p, m)]
            ax.axhline(
                k["median"], color=style.INK, lw=0.7, ls=(0, (4, 2)), zorder=1.5, label="median, default reading"
            )
            note = (
                f"median {ratio_text(k['median'])}; below the paper {k['below']}/{k['n']}; "
                f"within 20 % {k['within']}/{k['n']}"
            )
            if off:
                far = max(off, key=lambda r: abs(math.log(r)))
                note += f"\nbest fit off the scale: {len(off)}, up to {ratio_text(far)}"
            ax.text(
                0.02,
                0.03,
                note,
                transform=ax.transAxes,
                fontsize=5.6,
                va="bottom",
                ha="left",
                color=style.INK,
                bbox=dict(facecolor=style.ON_DARK, edgecolor="none", pad=1.0, alpha=0.85),
                zorder=7,
            )
            ax.set_xticks(range(len(levels)), [f"{v:g}" for v in levels])
            ax.set_xlim(-0.5, len(levels) - 0.5)
            ax.set_ylim(lo, hi)
            ax.yaxis.set_major_locator(FixedLocator([t for t in RATIO_TICKS if lo <= t <= hi]))
            ax.yaxis.set_major_formatter(plt.FuncFormatter(lambda y, _: f"{y:g}\u00d7"))
            ax.yaxis.set_minor_locator(NullLocator())
            ax.set_title(f"{PATH_LABEL[p]}: {METRIC_TEX[m]}", pad=9)
            if row == len(METRICS) - 1:
                ax.set_xlabel("speed [m/s]")
            if col == 0:
                ax.set_ylabel("ours / paper")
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
    style.top_legend(fig, list(axes.flat), ncol=4, handlelength=3.2)  # long enough to show each line style
    return fig


def _status_order(S: pd.DataFrame) -> pd.DataFrame:
    """The scorecard's rows grouped by status (scorecard.STATUSES order, any other status last) and, within
    a group, by the share of the readings in which the claim holds, highest first (no share: last)."""
    rank = {s: i for i, s in enumerate(STATUSES)}
    share = np.where(S.readings_judged > 1, S.readings_holds / S.readings_judged.where(S.readings_judged > 0, 1), -1)
    return (
        S.assign(_g=S.status.map(lambda s: rank.get(s, len(rank))), _s=share, _i=np.arange(len(S)))
        .sort_values(["_g", "_s", "_i"], ascending=[True, False, True], kind="stable")
        .drop(columns=["_g", "_s", "_i"])
    )


WRAP = 64  # characters per line of a claim's text in Figure B
LINE = 0.125  # [in] one line of a row
ROW_PAD = 0.05  # [in] above and below a row's text
WIDTHS = {
    "status": 0.95,
    "claim": 3.1,
    "default": 0.55,
    "share": 0.95,
    "paper": 0.5,
    "paper_clean": 0.55,
    "digital": 0.45,
}
HEAD = 0.42  # [in] the column heads
GROUP = 0.2  # [in] a status group's heading row


def claims_figure(S: pd.DataFrame):
    """The scorecard (results/scorecard.csv): status, claim, the verdicts and the share of the readings."""
    S = _status_order(S)
    texts = [textwrap.wrap(f"{r.id}  {r.claim}", WRAP) for r in S.itertuples()]
    groups = list(dict.fromkeys(S.status))
    height = HEAD + GROUP * len(groups) + sum(len(t) * LINE + 2 * ROW_PAD for t in texts) + 0.05
    width = sum(WIDTHS.values())
    fig = plt.figure(figsize=(width, height))
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.axis("off")
    x0 = dict(zip(WIDTHS, np.cumsum([0, *WIDTHS.values()])[:-1]))
    heads = {"status": "status", "claim": "claim (ledger id and text)", **COLUMNS}
    for k, text in heads.items():
        ha = "left" if k in ("status", "claim") else "center"
        x = x0[k] + (0.04 if ha == "left" else WIDTHS[k] / 2)
        ax.text(x, HEAD - 0.04, text, ha=ha, va="bottom", fontsize=6.3, color=style.INK, linespacing=1.1)
    y, last = HEAD, None
    for r, lines in zip(S.itertuples(), texts):
        if r.status != last:
            n = int((S.status == r.status).sum())
            ax.add_patch(Rectangle((0, y), width, GROUP, facecolor=style.UNJUDGED, edgecolor="none"))
            ax.text(
                0.04,
                y + GROUP / 2,
                f"{r.status}: {n} of {len(S)}",
                ha="left",
                va="center",
                fontsize=6.5,
                weight="bold",
                color=style.INK,
            )
            y, last = y + GROUP, r.status
        h = len(lines) * LINE + 2 * ROW_PAD
        ax.plot([0, width], [y + h, y + h], color=style.TIE_GREY, lw=0.4)
        ax.text(
            x0["status"] + 0.04, y + h / 2, r.status, ha="left", va="center", fontsize=5.8, color=style.MUTED, wrap=True
        )
        ax.text(
            x0["claim"] + 0.04,
            y + h / 2,
            "\n".join(lines),
            ha="left",
            va="center",
            fontsize=6.3,
            color=style.INK,
            linespacing=1.15,
        )
        for k in ("default", "paper", "paper_clean", "digital"):
            _chip(ax, x0[k], y, WIDTHS[k], h, getattr(r, k))
        _share(ax, x0["share"], y, WIDTHS["share"], h, r.readings_holds, r.readings_judged)
        y += h
    return fig


def _chip(ax, x: float, y: float, w: float, h: float, verdict: str) -> None:
    """A verdict's cell: its colour (style.verdict_colour) and word."""
    text = {"not in the tables": "not in\ntables", "": "-"}.get(verdict, verdict)
    fill = style.verdict_colour(verdict if verdict else "n/a")
    ax.add_patch(Rectangle((x + 0.02, y + 0.02), w - 0.04, h - 0.04, facecolor=fill, edgecolor="none"))
    ax.text(x + w / 2, y + h / 2, text, ha="center", va="center", fontsize=6.0, color=style.INK, linespacing=1.0)


def _share(ax, x: float, y: float, w: float, h: float, holds: int, judged: int) -> None:
    """The share of the judged readings in which the claim holds, as a bar over the cell's width, with the
    count; "-" where a single reading is judged."""
    if judged <= 1:
        ax.text(x + w / 2, y + h / 2, "-", ha="center", va="center", fontsize=6.0, color=style.INK)
        return
    bar_h = min(h - 0.06, 0.1)
    ax.add_patch(
        Rectangle((x + 0.04, y + h / 2 - bar_h / 2), w - 0.08, bar_h, facecolor="none", edgecolor=style.MUTED, lw=0.4)
    )
    ax.add_patch(
        Rectangle(
            (x + 0.04, y + h / 2 - bar_h / 2),
            (w - 0.08) * holds / judged,
            bar_h,
            facecolor=style.MUTED,
            edgecolor="none",
        )
    )
    label = f"{holds}/{judged}"
    inside = holds / judged > 0.5
    ax.text(
        x + 0.06 if inside else x + w - 0.06,
        y + h / 2,
        label,
        ha="left" if inside else "right",
        va="center",
        fontsize=5.6,
        color=style.ON_DARK if inside else style.INK,
    )


def _grid(ax, cells: list[list[tuple[str, object]]], rows: list[str], columns: list[str], framed=None):
    """A grid of coloured cells: ``cells[i][j]`` = (text, verdict for the colour)."""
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
    ax.set_yticks(np.arange(len(rows)) + 0.5, rows, fontsize=6.3)
    ax.tick_params(length=0)
    ax.grid(False)
    for side in ax.spines.values():
        side.set_visible(False)


def sensitivity_figure(V: pd.DataFrame, S: pd.DataFrame):
    """Verdicts of results/sensitivity.csv, one row per choice (its whole text), one column per claim in
    Figure B's order, under their status; framed where the verdict differs from the defaults'."""
    order = [c for c in _status_order(S).id if c in set(V.claim)]
    claims = order + [c for c in dict.fromkeys(V.claim) if c not in order]
    choices = list(dict.fromkeys(zip(V.deviation, V.choice)))
    W = V.set_index(["deviation", "choice", "claim"]).verdict
    base = {c: W[("-", "defaults", c)] for c in claims}
    cells = [[(SYMBOL.get(W[(d, ch, c)], W[(d, ch, c)]), W[(d, ch, c)]) for c in claims] for d, ch in choices]
    framed = [[W[(d, ch, c)] != base[c] and ch != "defaults" for c in claims] for d, ch in choices]
    rows = ["\n".join(textwrap.wrap(f"{d}: {ch}" if d != "-" else ch, 58)) for d, ch in choices]
    lines = sum(r.count("\n") + 1 for r in rows)
    fig, ax = plt.subplots(figsize=(style.WIDTH, 1.2 + 0.13 * lines + 0.06 * len(rows)), layout="constrained")
    _grid(ax, cells, rows, claims, framed)
    status = dict(zip(S.id, S.status))
    below = len(rows) + 0.35  # the status of each group of columns, under the grid
    for status_name in dict.fromkeys(status.get(c, "") for c in claims):
        cols = [j for j, c in enumerate(claims) if status.get(c, "") == status_name]
        if not status_name or not cols:
            continue
        ax.plot([cols[0] + 0.08, cols[-1] + 0.92], [below, below], color=style.MUTED, lw=0.6, clip_on=False)
        ax.text(
            (cols[0] + cols[-1] + 1) / 2,
            below + 0.15,
            "\n".join(textwrap.wrap(status_name, 14)),
            ha="center",
            va="top",
            fontsize=5.6,
            color=style.MUTED,
            clip_on=False,
        )
    return fig


# ------------------------------------------------------------------------------------------ captions
def _load_readings():
    R = pd.read_csv("results/readings.csv", keep_default_na=False)
    return R, load_cv()


def cells_caption() -> str:
    """Figure A's caption, from the files the figure reads."""
    F, B, P = pd.read_csv("results/features.csv"), pd.read_csv("results/readings_best_fit.csv"), paper_features()
    R, cv = _load_readings()
    default = R[R.changes == 0].iloc[0]
    summ, bsumm = cell_summary(F, P), cell_summary(B, P)
    k, n = summ["all"], summ["all"]["n"]
    assert abs(k["within"] / n - float(default.within_20pct)) < 1e-9, (
        "Figure A and readings.csv count within 20 % apart"
    )
    band = load_band("default", dt=0.0)
    agree = cell_scores(cells_of(F), cells_of(P), band)[0]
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


def claims_caption() -> str:
    """Figure B's caption, from the files the figure reads."""
    S = pd.read_csv("results/scorecard.csv", keep_default_na=False)
    R, _ = _load_readings()
    counts = "; ".join(f"{s} {int((S.status == s).sum())}" for s in dict.fromkeys(_status_order(S).status))
    return (
        f"**Figure B.** The scorecard, one row per claim of the ledger, grouped by status ({counts}) and, within "
        f"a status, sorted by the share of the {len(R)} searched readings in which the claim holds (the bar: "
        'judged readings only, a reading with a diverged run is n/a; "-": judged on the default reading alone). '
        "Beside it, the verdict on our default reading, the same claim function on the paper's own Tables 3-8 as "
        "printed and without the cells D-TABLES suspects were never rerun with NESO, and under the digital 1 kHz "
        "profile (section 11): green holds, pink fails, grey a tie within the band, pale not judged."
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="figures")
    a = ap.parse_args(argv)
    plt.rcParams.update(style.STYLE)
    F = pd.read_csv("results/features.csv")
    B = pd.read_csv("results/readings_best_fit.csv")
    band = load_band("default", dt=0.0)  # the cells compare RMS values only, never settling times
    save_figure(cells_figure(F, B, paper_features(), band), f"{a.out}/verdict_cells")
    S = pd.read_csv("results/scorecard.csv", keep_default_na=False)
    save_figure(claims_figure(S), f"{a.out}/verdict_claims")
    V = pd.read_csv("results/sensitivity.csv", keep_default_na=False)
    save_figure(sensitivity_figure(V, S), f"{a.out}/verdict_sensitivity")
    plt.close("all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
