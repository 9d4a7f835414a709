"""REPORT.md's answer: the bottom line (at most BOTTOM_WORDS words, every number generated), the captions of
the glance figures, the accuracy split and the best-fit rule's outcome, from result files only."""

from __future__ import annotations

import math
from collections import Counter

import pandas as pd

from ..analysis.readings import FACTORS, deciding, generalises, load_cv
from ..analysis.scorecard import SPLIT, STATUSES
from ..paper import N_CELL_METRICS as N
from ..paper import STRATEGIES
from .blocks import SHORT, cell
from .verdict import claims_caption  # the glance figures' captions, from the figures' own modules
from .verdict_cells import cells_caption

BOTTOM_WORDS = 150
CV_COLUMNS = {
    "train": "chosen on",
    "test": "scored on",
    "candidates": "candidates",
    "tied": "tied on magnitude",
    "chosen_flips": "chosen reading",
    "chosen_agree": "held-out agreement: chosen",
    "default_agree": "defaults",
    "median_agree": "median reading",
    "chosen_log": "held-out median abs log ratio: chosen",
    "default_log": "defaults",
    "median_log": "median reading",
}


def _load():
    S = pd.read_csv("results/scorecard.csv", keep_default_na=False)
    R = pd.read_csv("results/readings.csv", keep_default_na=False)
    cv = load_cv()
    A = pd.read_csv("results/accuracy.csv")
    return S, R, cv, A


def _chosen(R: pd.DataFrame, cv: pd.DataFrame) -> pd.Series:
    return R.loc[int(cv[cv.train == "all"].chosen.iloc[0])]


def _off(med_log: float) -> str:
    """A median |log ratio| as the typical relative distance: exp(x) - 1."""
    return f"{100 * math.expm1(med_log):.0f} %"


def top_deciders(R: pd.DataFrame, k: int = 3) -> list[tuple[str, int]]:
    """The k factors that decide the most claims (readings.deciding), with how many."""
    from ..analysis.claims import CLAIMS

    n = Counter(name for c in CLAIMS for name, _ in deciding(R, FACTORS, c.id))
    return n.most_common(k)


def bottom_line_block() -> str:
    S, R, cv, A = _load()
    count = Counter(S.status)
    default = R[R.changes == 0].iloc[0]
    best = _chosen(R, cv)
    gen = generalises(cv[cv.train != "all"])
    flips = ", ".join(f.name for f in FACTORS if int(best[f.name])) or "the defaults"
    lowest = A[A.strategy == "proposed"].set_index("part").lowest
    parts = list(SPLIT)
    dec = ", ".join(f"{name} ({n} claims)" for name, n in top_deciders(R))
    text = (
        f"**Bottom line.** Of the paper's {len(S)} claims in our ledger, {count[STATUSES[0]]} replicate (hold in "
        f"every reading judged), {count[STATUSES[1]]} do not (hold in none), {count[STATUSES[2]]} depend on the "
        f"reading of the paper's open choices (of the {len(R)} readings searched) and {count[STATUSES[3]]} are not "
        f"supported by the paper's own Tables 3-8. Our RMS values are typically {_off(default.med_log)} from the "
        f"paper's (median |log(ours/paper)| {default.med_log:.3f}; {100 * default.within_20pct:.0f} % of the 108 cells "
        f"within 20 %); the best-fit reading ({flips}) gives {best.med_log:.3f} and "
        f"{100 * best.within_20pct:.0f} %, and {'generalises' if gen else 'does not generalise'} out of sample. "
        f"Choices deciding most verdicts: {dec}. The proposed law is lowest in {lowest[parts[0]]}/{N} cell-metrics "
        f"over the whole run but in {lowest[parts[1]]}/{N} after convergence and {lowest[parts[2]]}/{N} inside the "
        "disturbance window"
        + (": much of its lead is the initial transient." if lowest[parts[1]] < lowest[parts[0]] else ".")
    )
    words = len(text.split())
    assert words <= BOTTOM_WORDS, f"the bottom line has {words} words (at most {BOTTOM_WORDS})"
    return text + "\n"


def glance_block() -> str:
    return (
        "![ours against the paper, all 108 cells](figures/verdict_cells.png)\n\n"
        f"{cells_caption()} ([PDF](figures/verdict_cells.pdf))\n\n"
        "![claims scorecard](figures/verdict_claims.png)\n\n"
        f"{claims_caption()} ([PDF](figures/verdict_claims.pdf))\n"
    )


def accuracy_block() -> str:
    _, _, _, A = _load()
    lines = [
        "| part of the run | "
        + " | ".join(f"{SHORT[s]}: lowest (tied) of {N}" for s in STRATEGIES)
        + " | "
        + " | ".join(f"{SHORT[s]}: median position / heading" for s in STRATEGIES)
        + " |",
        "|---|" + "---|" * (2 * len(STRATEGIES)),
    ]
    for part, g in A.groupby("part", sort=False):
        g = g.set_index("strategy")
        counts = [f"{g.loc[s, 'lowest']} ({g.loc[s, 'tied']})" for s in STRATEGIES]
        med = [f"{g.loc[s, 'median_position']:.3g} m / {g.loc[s, 'median_heading']:.3g} rad" for s in STRATEGIES]
        lines.append(f"| {part} | " + " | ".join(counts + med) + " |")
    return "\n".join(lines) + "\n"


def best_fit_block() -> str:
    _, R, cv, _ = _load()
    allrow = cv[cv.train == "all"].iloc[0]
    folds = cv[cv.train != "all"]
    gen = generalises(folds)
    best = _chosen(R, cv)
    lines = [
        f"On all cells: {int(allrow.candidates)} of the {len(R)} readings are candidates (step 1), "
        f"{int(allrow.tied)} of them tie on magnitude (step 2), and step 3 chooses "
        f"**{allrow.chosen_flips}** (agree {best.agree}/{N}, {best.agree_tied} tied; median |log ratio| "
        f"{best.med_log:.3f}). Held out:",
        "",
        "| " + " | ".join(CV_COLUMNS.values()) + " |",
        "|" + "---|" * len(CV_COLUMNS),
    ]
    for r in folds.itertuples():
        cells = [f"{getattr(r, k):.3f}" if k.endswith("_log") else cell(getattr(r, k)) for k in CV_COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    lines += [
        "",
        f"Generalises (in every fold its held-out median |log ratio| below both the defaults' and the median "
        f"reading's, and its held-out agreement at least the defaults'): **{'yes' if gen else 'no'}**. "
        + (
            "Tables 3-8 show it beside the default reading."
            if gen
            else "Tables 3-8 therefore show the default reading only; the best-fit reading stays a profile "
            "(`reading=best_fit`) and a line of Figure A."
        ),
    ]
    return "\n".join(lines) + "\n"


def electrical_pole() -> float:
    """R_m / L_m [1/s] of the table runs' motors (from a result file's resolved config)."""
    from ..engine.result import load_cell
    from ..paper import cells

    p, s, v, n = cells()[0]
    plant = load_cell("results/runs", p, s, v, n).config["plant"]
    return plant["R_m"] / plant["L_m"]


def facts() -> dict[str, str]:
    """Numbers the hand-written text names, each computed here ({{name}} in report/REPORT.src.md)."""
    from ..paper import cells

    _, R, _, _ = _load()
    F = pd.read_csv("results/readings_factors.csv")
    return {
        "n_readings": str(len(R)),
        "n_factors": str(len(F)),
        "n_cell_metrics": str(N),
        "n_runs": str(len(cells())),
        "pole": f"{electrical_pole():,.0f}",
    }
