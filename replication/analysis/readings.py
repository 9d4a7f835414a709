"""The readings of the paper's open choices: the factors of the factorial search (search.py simulates it),
the figures of merit of one reading against the paper's Tables 3-8, the ranking of the readings and the
generated best-fit profile, and the analysis of the search's table (which choices decide a claim).
Reads tables only: imports neither numba nor Hydra.

Per reading (every comparison within the measured tie band, band.load_band; the paper's values within
band.PAPER_BAND):
    best, best_tied      cell-metrics (of 36) where the proposed strategy is lowest / tied for lowest
    agree, agree_tied    cell-metrics where our lowest strategy is the paper's / the two tie sets overlap
    med_log, med_log_<s> median |log(ours / paper)| over the 108 cells and per strategy (36 each)
    C1 ... C15           the claims ledger's verdicts
    within_20pct         share of the 108 cells where ours is within 20 % of the paper's (WITHIN_20)
    diverged             cells whose run diverged (counted as neither agreement nor win)
The best-fit reading: the rule of choose() below (winners as far as the band tells readings apart, then
magnitudes, never proposed wins), cross-validated by held_out().
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..paper import METRICS, PATHS, STRATEGIES, cells
from ..paper import N_CELL_METRICS as N
from .band import PAPER_BAND, Band
from .claim_functions import Cells, cells_of
from .claims import CLAIMS, judge

# the 36 cell-metrics (path, speed, neso, metric) where the three strategies are compared, and the 108 cells
# (path, strategy, speed, neso, metric) where ours is compared with the paper's value
CELL_METRICS = [(p, v, n, m) for p, s, v, n in cells() if s == STRATEGIES[0] for m in METRICS]
CELLS = [(p, s, v, n, m) for p, s, v, n in cells() for m in METRICS]


@dataclass(frozen=True)
class Factor:
    id: str  # its deviation in REPORT.md section 3
    name: str  # column name in readings.csv
    alternative: str  # the alternative reading, in words (the default: conf/reading/default.yaml)
    overrides: tuple[str, ...]  # reading.<key>=<value>, or a reading fragment (+exponents=remark4)


FACTORS = (
    Factor("D-AITSMC", "aitsmc_printed", "Group 2 surface as printed (undamped)", ("reading.aitsmc_surface=printed",)),
    Factor("D-ADAPT", "adapt_integral", "Group 2 integral adaptive law", ("reading.adaptive_law=integral",)),
    Factor("D-PQ", "remark4_pq", "Remark 4 exponents p1 = 1.5, q1 = 0.5", ("+exponents=remark4",)),
    Factor(
        "D-REACH", "nonsingular", "reaching terms outside |de|^(1-q1) (nonsingular)", ("reading.reaching=nonsingular",)
    ),
    Factor("D-REACH", "floor_1e-4", "edot_floor = 1e-4 instead of 1e-3", ("reading.edot_floor=1e-4",)),
    Factor("D-VC", "vc_printed", "v_c as printed in (16)", ("reading.vc_form=printed",)),
    Factor("D-EIGHT0", "eight_x0_neg", "figure-eight start x0 = -0.5", ("reading.eight_x0=-0.5",)),
    Factor("D-SPEED", "eight_peak", "figure-eight speed = its peak speed", ("reading.eight_speed=peak",)),
    Factor("D-INIT", "filter_rest", "command filter starts at rest", ("reading.filter_start=rest",)),
    Factor("D-DIST", "dist_force", "disturbance enters as a force", ("reading.disturbance_entry=force",)),
    Factor(
        "D-DIST",
        "window_seconds",
        "disturbance window [10, 15) s instead of [0.4, 0.6) of the run",
        ("+window=seconds",),
    ),
    # alone it moves no verdict of the sensitivity study, with the force entry it does (sensitivity.VARIANTS)
    Factor("D-DIST", "noise_step", "noise drawn at every integration step instead of every 0.1 s", ("+noise=step",)),
)
NAMES = [f.name for f in FACTORS]


WITHIN_20 = (0.8, 1.2)  # "within 20 % of the paper": ours / paper in this closed range (Figure A draws it too)


def within_20(ratio) -> np.ndarray:
    """Whether each ours / paper ratio is within 20 % of the paper's value (WITHIN_20)."""
    r = np.asarray(ratio, dtype=float)
    return (r >= WITHIN_20[0]) & (r <= WITHIN_20[1])


def _lowest_set(values: dict[str, float], band: Band) -> set[str]:
    """The strategies tied with the lowest value."""
    low = min(values, key=values.get)
    return {s for s, v in values.items() if band.cmp(v, values[low]) == 0}


def cell_scores(T: Cells, P: Cells, band: Band) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per cell-metric of the paper's tables (CELL_METRICS order): agreement with the paper's winner (1: the
    same single lowest strategy, 0.5: the two tie sets overlap, 0: not, NaN: a run diverged) and the proposed
    strategy alone lowest (1, 0.5 tied for lowest, 0); per cell (CELLS order): log(ours / paper), signed."""
    agree, best = np.full(len(CELL_METRICS), np.nan), np.full(len(CELL_METRICS), np.nan)
    for i, (p, v, n, m) in enumerate(CELL_METRICS):
        o = {s: T(m, p, s, v, n) for s in STRATEGIES}
        if any(math.isnan(x) for x in o.values()):
            continue
        lo, lp = _lowest_set(o, band), _lowest_set({s: P(m, p, s, v, n) for s in STRATEGIES}, PAPER_BAND)
        agree[i] = 1.0 if lo == lp and len(lo) == 1 else (0.5 if lo & lp else 0.0)
        best[i] = 1.0 if lo == {"proposed"} else (0.5 if "proposed" in lo else 0.0)
    logs = np.array([math.log(T(m, p, s, v, n) / P(m, p, s, v, n)) for p, s, v, n, m in CELLS])
    return agree, best, logs


def summary(agree: np.ndarray, best: np.ndarray, signed: np.ndarray) -> dict:
    """The figures of merit of one reading from its cell scores (see the module docstring; ``signed``: the
    cells' log(ours / paper))."""
    logs = np.abs(signed)
    row = {
        "best": int(np.sum(best == 1)),
        "best_tied": int(np.sum(best == 0.5)),
        "agree": int(np.sum(agree == 1)),
        "agree_tied": int(np.sum(agree == 0.5)),
        "med_log": float(np.nanmedian(logs)),
    }
    for s in STRATEGIES:
        row[f"med_log_{s}"] = float(np.nanmedian(logs[[c[1] == s for c in CELLS]]))
    row["within_20pct"] = float(np.mean(within_20(np.exp(signed))))  # a diverged cell (NaN) is not within
    row["diverged"] = int(np.isnan(signed).sum())
    return row


def score(F, P, band: Band) -> dict:
    """The search's figures of merit of one reading's feature table F against the paper's P, and every claim's
    verdict."""
    T, Pc = cells_of(F), cells_of(P)
    row = summary(*cell_scores(T, Pc, band))
    for c in CLAIMS:
        row[c.id] = judge(c, T, band)[0]
    return row


# -------------------------------------------------------------------------- choosing the best-fit reading
# The rule, fixed before the search was looked at (REPORT.md section 9.2 states it): winners first, but only
# as far as the numerical error lets them tell readings apart, then magnitudes.
#  1. agreement a = cell-metrics whose single lowest strategy is the paper's; a reading's tied cell-metrics
#     (t: the two tie sets overlap) could go either way, so every reading with a + t >= max(a) is a candidate;
#  2. among the candidates, the smallest median |log(ours / paper)|; readings within LOG_TIE of it tie;
#  3. among those, the fewest changes from the defaults, then the first in the search's order.
# It never looks at which strategy wins (the proposed law wins 34 of the paper's 36 cell-metrics, so a score
# of proposed wins would mostly count agreement with the paper's headline).


def choose(agree: np.ndarray, logs: np.ndarray, changes: np.ndarray, log_tie: float, cm=None, cl=None) -> dict:
    """The rule on readings' cell scores (agree: readings x cell-metrics, logs: readings x cells), restricted
    to the cell-metrics ``cm`` and cells ``cl`` (boolean masks; all if None): the chosen reading's index, and
    how many readings were candidates and how many tied on magnitude."""
    cm = slice(None) if cm is None else cm
    cl = slice(None) if cl is None else cl
    a, t = np.sum(agree[:, cm] == 1, axis=1), np.sum(agree[:, cm] == 0.5, axis=1)
    med = np.nanmedian(logs[:, cl], axis=1)
    cand = np.flatnonzero(a + t >= a.max())
    best = med[cand].min()
    tied = cand[med[cand] <= best + log_tie]
    chosen = int(tied[np.lexsort((tied, changes[tied]))][0])
    return {"chosen": chosen, "candidates": len(cand), "tied": len(tied)}


def held_out(agree, logs, changes, log_tie: float) -> pd.DataFrame:
    """Cross-validation of the rule: chosen on two paths and scored on the third (three folds), chosen on one
    metric and scored on the other (two folds); for each fold the held-out agreement (a tie counted as half)
    and median |log ratio| of the chosen reading, of the defaults (reading 0) and of the median reading."""
    rows = []
    folds = [
        (f"paths without {p}", f"{p}", [c[0] != p for c in CELL_METRICS], [c[0] != p for c in CELLS]) for p in PATHS
    ]
    folds += [
        (f"{m} only", f"{o}", [c[3] == m for c in CELL_METRICS], [c[4] == m for c in CELLS])
        for m, o in (METRICS, METRICS[::-1])
    ]
    for train, test, cm, cl in folds:
        cm, cl = np.array(cm), np.array(cl)
        pick = choose(agree, logs, changes, log_tie, cm, cl)
        test_agree = np.nansum(agree[:, ~cm], axis=1)
        test_log = np.nanmedian(logs[:, ~cl], axis=1)
        rows.append(
            {
                "train": train,
                "test": test,
                **pick,
                "chosen_agree": test_agree[pick["chosen"]],
                "default_agree": test_agree[0],
                "median_agree": float(np.median(test_agree)),
                "chosen_log": test_log[pick["chosen"]],
                "default_log": test_log[0],
                "median_log": float(np.median(test_log)),
                "test_cell_metrics": int((~cm).sum()),
            }
        )
    return pd.DataFrame(rows)


def load_cv(path: str = "results/readings_cv.csv") -> pd.DataFrame:
    """The search's cross-validation folds and its choice on all cells (the "all" row, whose held-out columns
    are empty), numbers as numbers."""
    return pd.read_csv(path).fillna({"chosen_flips": ""})


def generalises(cv: pd.DataFrame) -> bool:
    """The chosen reading generalises when in every fold its held-out median |log ratio| is below both the
    defaults' and the median reading's, and its held-out agreement is at least the defaults'."""
    return bool(
        (
            (cv.chosen_log < cv.default_log) & (cv.chosen_log < cv.median_log) & (cv.chosen_agree >= cv.default_agree)
        ).all()
    )


def ranked(R: pd.DataFrame) -> pd.DataFrame:
    """The readings in the rule's order: the candidates (agree + agree_tied >= the best agree) by median |log
    ratio| and changes, then the others by agreement and median |log ratio| (REPORT.md's top ten)."""
    cand = (R.agree + R.agree_tied >= R.agree.max()).astype(int)
    return (
        R.assign(_c=cand)
        .sort_values(["_c", "med_log", "changes", "agree"], ascending=[False, True, True, False], kind="stable")
        .drop(columns="_c")
    )


def best_fit_yaml(row: pd.Series) -> str:
    """conf/reading/best_fit.yaml: the defaults plus the flipped factors (reading keys, or reading fragments
    such as +exponents=remark4 as defaults-list entries)."""
    on = [f for f in FACTORS if row[f.name]]
    groups = [o.removeprefix("+").split("=") for f in on for o in f.overrides if o.startswith("+")]
    lines = [
        "# Generated by `make readings` (analysis/search.py): the reading the best-fit rule of analysis/readings.py",
        f"# chooses (lowest strategy as the paper's in {int(row.agree)}/{N} cell-metrics, median |log(ours/paper)|",
        f"# {row.med_log:.3f}).  Do not edit: rerun the search.",
        "defaults:",
        "  - default",
        *[f"  - /{g}: {v}" for g, v in groups],
        "  - _self_",
        "",
    ]
    for f in on:
        lines.append(f"# {f.id}: {f.alternative}")
        lines += [o.removeprefix("reading.").replace("=", ": ", 1) for o in f.overrides if not o.startswith("+")]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------ analysis of the search
DECIDES = 0.25  # a factor decides a claim when flipping it moves the claim's share of "holds" by this much
MATCH_RATIO = 1.1  # "reproduces the magnitudes": median |ours / paper - 1| within 10 %


def flipped(row, factors) -> str:
    """The factors a reading flips from the defaults, by deviation and name."""
    on = [f"{f.id} {f.name}" for f in factors if int(row[f.name])]
    return ", ".join(on) or "(defaults)"


def deciding(R: pd.DataFrame, factors, claim: str) -> list[tuple[str, float]]:
    """(factor, change of the share of readings where the claim holds when the factor is flipped)."""
    judged = R[R[claim] != "n/a"]
    out = []
    for f in factors:
        on, off = judged[judged[f.name] == 1], judged[judged[f.name] == 0]
        if len(on) and len(off):
            d = (on[claim] == "holds").mean() - (off[claim] == "holds").mean()
            if abs(d) >= DECIDES:
                out.append((f"{f.id} {f.name}", float(d)))
    return sorted(out, key=lambda x: -abs(x[1]))


def common(R: pd.DataFrame, factors, claim: str) -> str:
    """The choices set the same way in every reading where the claim holds ("-": it never holds; "none":
    no choice is shared), e.g. a claim that holds only with the printed AITSMC surface."""
    held = R[R[claim] == "holds"]
    if not len(held) or len(held) == len(R[R[claim] != "n/a"]):
        return "-"
    fixed = [
        f"{f.id} {f.name} {'on' if held[f.name].iloc[0] else 'off'}" for f in factors if held[f.name].nunique() == 1
    ]
    return ", ".join(fixed) or "none"


def status(claim: str, R: pd.DataFrame, factors, ours: str, paper: str) -> str:
    """replicated / not replicated / depends on reading / not supported by the paper's own tables."""
    judged = R[R[claim] != "n/a"]
    verdicts = set(judged[claim])
    every = f"{len(judged)} readings whose runs all finish" if len(judged) < len(R) else "every reading"
    if paper in ("fails", "tie"):
        head = "not supported by the paper's own tables"
    elif verdicts == {"holds"}:
        head = f"replicated (in {every})"
    elif "holds" not in verdicts:
        head = f"not replicated (in none of the {every})"
    else:
        dec = deciding(R, factors, claim)
        by = ", ".join(f"{n} ({100 * d:+.0f} pt)" for n, d in dec[:3]) or "no single choice"
        head = f"depends on reading: decided by {by}"
    share = (R[claim] == "holds").sum()
    return f"{head}; default reading: {ours}; holds in {share}/{len(R)} readings"
