"""The verdict at a glance (REPORT.md's opening and section 9), drawn from result files only:

    python -m replication verdict   # figures/verdict_cells.*, verdict_claims.*, verdict_sensitivity.*

verdict_cells        Figure A: ours / paper for the 108 cells of Tables 3-8 (verdict_cells.py);
verdict_claims       Figure B, the scorecard (analysis/scorecard.py): a status column, the rows grouped by status
                     and sorted by the share of the readings in which the claim holds (drawn as a bar), the whole
                     claim texts, the verdicts on our default reading, on the paper's own Tables 3-8 (as
                     printed and without the cells D-TABLES suspects) and under the digital 1 kHz profile;
verdict_sensitivity  Figure C: each claim's verdict under each one-at-a-time choice (results/sensitivity.csv),
                     the claims in Figure B's order under their status: a tick holds, a cross fails, "=" a
                     tie; a verdict that differs from the defaults' is framed.

Reads (by column name): results/scorecard.csv (id, claim, status, default, readings_holds, readings_judged,
paper, paper_clean, digital), results/sensitivity.csv (deviation, choice, claim, verdict), results/readings.csv
(its length: the readings searched), and what verdict_cells.py reads.  ``claims_caption`` writes Figure B's
caption from the same files.
"""

from __future__ import annotations

import argparse
import re
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from .. import style  # noqa: E402
from ..analysis.band import BAND_CSV, load_errors  # noqa: E402
from ..analysis.claims import BY_ID  # noqa: E402
from ..analysis.features import paper_features  # noqa: E402
from ..analysis.scorecard import STATUSES  # noqa: E402
from ..outputs import save_figure  # noqa: E402
from .verdict_cells import cells_figure  # noqa: E402

COLUMNS = {
    "default": "ours:\ndefault\nreading",
    "share": "ours: share of the\nreadings where\nit holds",
    "paper": "paper's\nown Tables\n3-8",
    "paper_clean": "... without\nthe suspect\ncells",
    "digital": "ours:\ndigital\n1 kHz",
}
SYMBOL = {"holds": "\u2713", "fails": "\u2717", "tie": "=", "n/a": "n/a"}  # the sensitivity map's cells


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
STATUS_WRAP = 20  # characters per line of a status in its column (tests/test_glance.py: inside the column)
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
    status = [textwrap.wrap(r.status, STATUS_WRAP) for r in S.itertuples()]
    rows = [max(len(t), len(st)) for t, st in zip(texts, status)]  # lines of each row
    groups = list(dict.fromkeys(S.status))
    height = HEAD + GROUP * len(groups) + sum(n * LINE + 2 * ROW_PAD for n in rows) + 0.05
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
    for r, lines, st, n_lines in zip(S.itertuples(), texts, status, rows):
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
        h = n_lines * LINE + 2 * ROW_PAD
        ax.plot([0, width], [y + h, y + h], color=style.TIE_GREY, lw=0.4)
        ax.text(
            x0["status"] + 0.04,
            y + h / 2,
            "\n".join(st),
            ha="left",
            va="center",
            fontsize=5.8,
            color=style.MUTED,
            linespacing=1.1,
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


GROUPED = re.compile(r"[(\[][^()\[\]]*[)\]]")  # a bracketed stretch of a choice's text: one piece when wrapped
NBSP = "\u00a0"  # a space textwrap does not break at
JUDGES = {  # what a judged_by other than a study's name means, for the claims Figure C leaves out
    "theory": "judged by the theory checks, on runs of their own: results/theory.json",
    "runs": "judged on the table runs, but missing from results/sensitivity.csv",
}
NOTE_WRAP = 150  # characters per line of the note under Figure C (6 pt across its width)


def _row_label(text: str, width: int = 58) -> str:
    """A choice's text wrapped to ``width`` characters, never inside brackets ("RMS(y_ref - y)", "[0.4, 0.6)")."""
    whole = GROUPED.sub(lambda m: m.group(0).replace(" ", NBSP), text)
    return "\n".join(textwrap.wrap(whole, width, break_on_hyphens=False)).replace(NBSP, " ")


def left_out(claims: list[str], S: pd.DataFrame) -> str:
    """The scorecard's claims the sensitivity study does not re-evaluate (it judges the ledger's claims of the
    table runs), in Figure B's order, grouped by what judges them instead (claims.BY_ID's judged_by); "" if
    none."""
    by: dict[str, list[str]] = {}
    for c in _status_order(S).id:
        if c not in claims:
            by.setdefault(BY_ID[c].judged_by, []).append(c)
    parts = [
        f"{', '.join(ids)} ({JUDGES.get(j, f'judged by the {j} study, on runs of its own')})" for j, ids in by.items()
    ]
    return "Not re-evaluated under the choices: " + "; ".join(parts) + "." if parts else ""


def sensitivity_figure(V: pd.DataFrame, S: pd.DataFrame):
    """Verdicts of results/sensitivity.csv, one row per choice (its whole text), one column per claim it
    re-evaluates in Figure B's order, under their status, and the claims it does not (left_out) named under
    them; framed where the verdict differs from the defaults'."""
    order = [c for c in _status_order(S).id if c in set(V.claim)]
    claims = order + [c for c in dict.fromkeys(V.claim) if c not in order]
    choices = list(dict.fromkeys(zip(V.deviation, V.choice)))
    W = V.set_index(["deviation", "choice", "claim"]).verdict
    base = {c: W[("-", "defaults", c)] for c in claims}
    cells = [[(SYMBOL.get(W[(d, ch, c)], W[(d, ch, c)]), W[(d, ch, c)]) for c in claims] for d, ch in choices]
    framed = [[W[(d, ch, c)] != base[c] and ch != "defaults" for c in claims] for d, ch in choices]
    rows = [_row_label(f"{d}: {ch}" if d != "-" else ch) for d, ch in choices]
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
    note = left_out(claims, S)
    if note:  # under everything, across the figure (constrained layout keeps it off the grid)
        fig.supxlabel("\n".join(textwrap.wrap(note, NOTE_WRAP)), fontsize=6.0, color=style.INK, x=0.0, ha="left")
    return fig


def claims_caption() -> str:
    """Figure B's caption, from the files the figure reads."""
    S = pd.read_csv("results/scorecard.csv", keep_default_na=False)
    R = pd.read_csv("results/readings.csv", keep_default_na=False)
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
    save_figure(cells_figure(F, B, paper_features(), load_errors(BAND_CSV)), f"{a.out}/verdict_cells")
    S = pd.read_csv("results/scorecard.csv", keep_default_na=False)
    save_figure(claims_figure(S), f"{a.out}/verdict_claims")
    V = pd.read_csv("results/sensitivity.csv", keep_default_na=False)
    save_figure(sensitivity_figure(V, S), f"{a.out}/verdict_sensitivity")
    plt.close("all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
