"""REPORT.md's answer: the bottom line (at most BOTTOM_WORDS words, every number generated), the captions of
the glance figures, the accuracy split and the best-fit rule's outcome, from result files only."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import pandas as pd

from ..analysis.claims import SPLIT
from ..analysis.readings import generalises, load_cv
from ..analysis.scorecard import STATUSES
from ..paper import METRICS, STRATEGIES
from ..paper import N_CELL_METRICS as N
from .blocks import SHORT, cell
from .verdict import claims_caption  # the glance figures' captions, from the figures' own modules
from .verdict_cells import cells_caption

BOTTOM_WORDS = 200
CV_COLUMNS = {
    "train": "chosen on",
    "test": "scored on",
    "candidates": "candidates",
    "tied": "tied on magnitude",
    "chosen_flips": "chosen reading",
    "chosen_agree": "held-out agreement: chosen",
    "default_agree": "defaults",
    "median_agree": "median reading",
    "chosen_log": "held-out fit (worst strategy's median abs log ratio): chosen",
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


def _t1_worst(theory: dict) -> dict:
    """The paper's own start where e_x, e_theta are farthest from 0 at t_zeta + T1 (theory.paper_starts)."""
    return max(theory["T1_starts"], key=lambda r: r["at_T1"])


def bottom_line_block() -> str:
    """The answer in one paragraph: what holds in every reading judged, the signed offset from the paper's
    tables (per strategy), then the claims by status and, for those that depend on the reading, what the
    plausible readings (results/readings.csv plausible: as close to the paper as the best fit) say."""
    S, R, cv, A = _load()
    theory = json.loads(Path("results/theory.json").read_text())
    count = Counter(S.status)
    default = R[R.changes == 0].iloc[0]
    judged = R[R.C1 != "n/a"]
    t1 = _t1_worst(theory)
    t2 = next(r for r in theory["T2_readings"] if r["vc_printed"])
    larger = "all" if (judged.steady_xy_ratio > 1).all() else str(int((judged.steady_xy_ratio > 1).sum()))
    whole = A[(A.strategy == "proposed") & (A.part == list(SPLIT)[0])].iloc[0]
    dep = S[S.status == STATUSES[2]]
    pl = int(R.plausible.sum())
    pl_all = int((dep.plausible_holds == dep.plausible_judged).sum())
    pl_none = int((dep.plausible_holds == 0).sum())
    below = 100 * (1 - default.med_ratio)
    per = ", ".join(f"{SHORT[s]} {default[f'ratio_{s}']:.2f}" for s in STRATEGIES)
    every = "in every reading" if larger == "all" else f"in {larger} of the {len(judged)} readings"
    text = (
        f"**Bottom line.** Theorem 1's T1 fails at the paper's own starting poses (from "
        f"{t1['start']}, max(|e_x|, |e_theta|) is {t1['at_T1']:.3g} at t_zeta + T1 and stays below {t1['tol']:g} "
        f"only {t1['after_zeta']:.1f} s after zeta = 0) and T2 holds only with the corrected v_c (as printed, "
        f"zeta misses T2 from {t2['late']} of {t2['cases']} starts). The proposed law settles into a limit cycle "
        f"(Figures 8, 13, 18); after convergence its position error is larger than the better baseline's {every} "
        f"(a median {judged.steady_xy_ratio.min():.1f}-{judged.steady_xy_ratio.max():.1f} times it; defaults "
        f"{default.steady_xy_ratio:.1f}), although over the whole run at the defaults it is lowest in "
        f"{whole.lowest} of {N} cell-metrics. Our RMS values are typically {below:.0f} % below the paper's "
        f"(median ours/paper {default.med_ratio:.2f}: {per}; {100 * default.below:.0f} % of the 108 cells below, "
        f"{100 * default.within_20pct:.0f} % within 0.8-1.2). Of the paper's {len(S)} claims in our ledger, "
        f"{count[STATUSES[0]]} replicate, {count[STATUSES[1]]} do not, {count[STATUSES[3]]} are not supported by "
        f"its own Tables 3-8 and {count[STATUSES[2]]} depend on the reading: of these, {pl_all} hold in all and "
        f"{pl_none} in none of the {pl} readings that fit the paper as well as the best fit."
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
        f"**{allrow.chosen_flips}** (agree {best.agree}/{N}, {best.agree_tied} tied; fit {best.worst_med_log:.3f}, "
        f"the worst strategy's ({SHORT[best.worst_strategy]}) median |log ratio|; over all 108 cells "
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
        f"Generalises (in every fold its held-out fit below both the defaults' and the median reading's, and its "
        f"held-out agreement at least the defaults'): **{'yes' if gen else 'no'}**. Tables 3-8 show the default "
        "reading only (the core reads nothing of the search); the best-fit reading is a profile "
        "(`reading=best_fit`) and a set of points of Figure A.",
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
        "n_cells": str(len(cells()) * len(METRICS)),
        "pole": f"{electrical_pole():,.0f}",
    }
