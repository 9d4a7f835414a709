"""The readings of the paper's open choices: the factors of the factorial search (search.py simulates it),
the figures of merit of one reading against the paper's Tables 3-8, the ranking of the readings and the
generated best-fit profile, and the analysis of the search's table (which choices decide a claim).
Reads tables only: imports neither numba nor Hydra.

Per reading (every comparison within the cells' measured errors, band.py; the paper's values within
band.PAPER_BAND):
    best, best_tied      cell-metrics (of 36) where the proposed strategy is lowest / tied for lowest
    agree, agree_tied    cell-metrics where our lowest strategy is the paper's / the two tie sets overlap
    med_log, mean_log    median and mean |log(ours / paper)| over the 108 cells (natural log)
    med_log_<s>          median |log(ours / paper)| of each strategy's 36 cells; worst_med_log, worst_strategy
                         the largest of them and whose: a pooled statistic can hide one strategy's misfit
    ratio_<s>, med_ratio exp(median log(ours / paper)): the typical ratio, signed (below 1: ours lower)
    below                share of the 108 cells where ours is below the paper's
    within_20pct         share of the 108 cells where ours is within 20 % of the paper's (WITHIN_20)
    diverged             cells whose run diverged (counted as neither agreement nor win)
    C1 ... C18           the claims ledger's verdicts
The best-fit reading: the rule of choose() below (winners as far as the band tells readings apart, then
magnitudes, never proposed wins), cross-validated by held_out().
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..paper import METRICS, PATHS, STRATEGIES, cells
from ..paper import N_CELL_METRICS as N
from .band import Measured, cmp
from .cells import Cells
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
    # a choice of how a run is measured, not of how it runs: (feature, the feature that replaces it) of every
    # run when the factor is on, so it costs no run (features.py computes both from the same record)
    post_hoc: tuple[tuple[str, str], ...] = ()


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
    # the magnitude choices the offset table finds active (REPORT section 9.4): the run's length and eq. 44's
    # position error
    Factor("D-TSIM", "half_lap", "half a lap of the reference (sim.laps = 0.5)", ("reading.laps=0.5",)),
    Factor(
        "D-RMS",
        "rms_sum_world",
        "RMS position error as RMS(x_ref - x) + RMS(y_ref - y)",
        ("reading.rms_position=sum_world",),
        post_hoc=(("RMS_xy", "RMS_xy_sum_world"),),
    ),
)
NAMES = [f.name for f in FACTORS]

# The design of the search: a regular half fraction of the 2^14 readings.  half_lap is set by its generator
# half_lap = dist_force x window_seconds x noise_step x filter_rest (bits: their sum mod 2), so the defining
# relation is I = half_lap dist_force window_seconds noise_step filter_rest: a word of five letters, resolution
# V (every main effect and two-factor interaction estimable, each two-factor interaction aliased with a
# three-factor one).  The four generators steer every table cell, so half_lap adds no distinct run to any
# cell (each cell's runs are those of the other factors, half of them half as long).
GENERATORS = {"half_lap": ("dist_force", "window_seconds", "noise_step", "filter_rest")}


WITHIN_20 = (0.8, 1.2)  # "within 20 % of the paper": ours / paper in this closed range (Figure A draws it too)


def within_20(ratio) -> np.ndarray:
    """Whether each ours / paper ratio is within 20 % of the paper's value (WITHIN_20)."""
    r = np.asarray(ratio, dtype=float)
    return (r >= WITHIN_20[0]) & (r <= WITHIN_20[1])


def design() -> list[tuple[int, ...]]:
    """The readings' factor bits (FACTORS order), the defaults first: every combination of the factors no
    generator sets, each generated factor the sum mod 2 of its generators' bits."""
    free = [i for i, n in enumerate(NAMES) if n not in GENERATORS]
    rows = []
    for bits in itertools.product((0, 1), repeat=len(free)):
        row = dict(zip(free, bits))
        for g, of in GENERATORS.items():
            row[NAMES.index(g)] = sum(row[NAMES.index(n)] for n in of) % 2
        rows.append(tuple(row[i] for i in range(len(NAMES))))
    return rows


def defining_words() -> list[frozenset[str]]:
    """The defining relation's words (every product of the generators' words)."""
    words = [frozenset((g, *of)) for g, of in GENERATORS.items()]
    out = []
    for n in range(1, len(words) + 1):
        for combo in itertools.combinations(words, n):
            w = frozenset()
            for x in combo:
                w = w ^ x
            out.append(w)
    return out


def resolution() -> int:
    """The design's resolution: the shortest word of its defining relation (a full factorial: infinite)."""
    words = defining_words()
    return min(len(w) for w in words) if words else math.inf


def aliases(effect: frozenset[str]) -> list[frozenset[str]]:
    """The effects aliased with ``effect`` (a set of factor names): effect x each word."""
    return [effect ^ w for w in defining_words()]


def _lowest_set(values: dict[str, Measured]) -> set[str]:
    """The strategies tied with the lowest value (each compared within its own errors)."""
    low = min(values, key=lambda s: values[s].x)
    return {s for s, v in values.items() if cmp(v, values[low]) == 0}


def cell_scores(T: Cells, P: Cells) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per cell-metric of the paper's tables (CELL_METRICS order): agreement with the paper's winner (1: the
    same single lowest strategy, 0.5: the two tie sets overlap, 0: not, NaN: a run diverged) and the proposed
    strategy alone lowest (1, 0.5 tied for lowest, 0); per cell (CELLS order): log(ours / paper), signed.
    T and P carry their errors (ours measured, the paper's PAPER_BAND: cells_of(paper_features(), PAPER_BAND))."""
    agree, best = np.full(len(CELL_METRICS), np.nan), np.full(len(CELL_METRICS), np.nan)
    for i, (p, v, n, m) in enumerate(CELL_METRICS):
        o = {s: T(m, p, s, v, n) for s in STRATEGIES}
        if any(math.isnan(x.x) for x in o.values()):
            continue
        lo, lp = _lowest_set(o), _lowest_set({s: P(m, p, s, v, n) for s in STRATEGIES})
        agree[i] = 1.0 if lo == lp and len(lo) == 1 else (0.5 if lo & lp else 0.0)
        best[i] = 1.0 if lo == {"proposed"} else (0.5 if "proposed" in lo else 0.0)
    logs = np.array([math.log(T(m, p, s, v, n).x / P(m, p, s, v, n).x) for p, s, v, n, m in CELLS])
    return agree, best, logs


STRATEGY_OF_CELL = np.array([c[1] for c in CELLS])


def summary(agree: np.ndarray, best: np.ndarray, logs: np.ndarray) -> dict:
    """The figures of merit of one reading from its cell scores (see the module docstring; logs signed)."""
    a = np.abs(logs)
    row = {
        "best": int(np.sum(best == 1)),
        "best_tied": int(np.sum(best == 0.5)),
        "agree": int(np.sum(agree == 1)),
        "agree_tied": int(np.sum(agree == 0.5)),
        "med_log": float(np.nanmedian(a)),
        "mean_log": float(np.nanmean(a)),
    }
    for s in STRATEGIES:
        mine = STRATEGY_OF_CELL == s
        row[f"med_log_{s}"] = float(np.nanmedian(a[mine]))
        row[f"ratio_{s}"] = float(np.exp(np.nanmedian(logs[mine])))
    worst = max(STRATEGIES, key=lambda s: row[f"med_log_{s}"])
    row["worst_med_log"], row["worst_strategy"] = row[f"med_log_{worst}"], worst
    row["med_ratio"] = float(np.exp(np.nanmedian(logs)))
    row["below"] = float(np.nanmean(np.where(np.isnan(logs), np.nan, logs < 0)))
    row["within_20pct"] = float(np.mean(within_20(np.exp(logs))))  # a diverged cell (NaN) is not within
    row["diverged"] = int(np.isnan(logs).sum())
    return row


def score(T: Cells, P: Cells) -> dict:
    """The search's figures of merit of one reading's feature table T against the paper's P (both carrying
    their errors), and every claim's verdict."""
    row = summary(*cell_scores(T, P))
    for c in CLAIMS:
        row[c.id] = judge(c, T)[0]
    return row


# -------------------------------------------------------------------------- choosing the best-fit reading
# The rule (REPORT.md section 9.2 states it): winners first, but only as far as the numerical error lets them
# tell readings apart, then magnitudes.
#  1. agreement a = cell-metrics whose single lowest strategy is the paper's; a reading's tied cell-metrics
#     (t: the two tie sets overlap) could go either way, so every reading with a + t >= max(a) is a candidate;
#  2. among the candidates, the smallest fit: the worst strategy's median |log(ours / paper)| (each strategy's
#     median over its own cells, the largest of the three); readings within LOG_TIE of it tie;
#  3. among those, the fewest changes from the defaults, then the first in the search's order.
# It never looks at which strategy wins (the proposed law wins 34 of the paper's 36 cell-metrics, so a score
# of proposed wins would mostly count agreement with the paper's headline).
# Step 2 took the median over all 108 cells until an audit of the search showed that a reading can lower it
# while one strategy's cells move away from the paper (the printed AITSMC surface: the pooled median fell
# 0.254 -> 0.210 while Group 2's rose 0.361 -> 0.619); the worst strategy's median cannot hide one strategy.
# This rule was committed before the search that uses it was run.


def fit(logs: np.ndarray, cl=None) -> np.ndarray:
    """The rule's magnitude score of each reading (rows of logs: signed log ratios per cell, CELLS order) on the
    cells ``cl`` (a boolean mask; all if None): the largest over the strategies of the median |log ratio| of
    its cells."""
    cl = np.ones(logs.shape[1], bool) if cl is None else np.asarray(cl)
    a = np.abs(logs)
    return np.max([np.nanmedian(a[:, cl & (STRATEGY_OF_CELL == s)], axis=1) for s in STRATEGIES], axis=0)


def choose(agree: np.ndarray, logs: np.ndarray, changes: np.ndarray, log_tie: float, cm=None, cl=None) -> dict:
    """The rule on readings' cell scores (agree: readings x cell-metrics, logs: readings x cells), restricted
    to the cell-metrics ``cm`` and cells ``cl`` (boolean masks; all if None): the chosen reading's index, how
    many readings were candidates and how many tied on magnitude, and which (the plausible readings: every
    one that fits the paper as well as the chosen one, within the band)."""
    cm = slice(None) if cm is None else cm
    a, t = np.sum(agree[:, cm] == 1, axis=1), np.sum(agree[:, cm] == 0.5, axis=1)
    med = fit(logs, cl)
    cand = np.flatnonzero(a + t >= a.max())
    best = med[cand].min()
    tied = cand[med[cand] <= best + log_tie]
    chosen = int(tied[np.lexsort((tied, changes[tied]))][0])
    return {"chosen": chosen, "candidates": len(cand), "tied": len(tied), "tied_readings": tied}


def held_out(agree, logs, changes, log_tie: float) -> pd.DataFrame:
    """Cross-validation of the rule: chosen on two paths and scored on the third (three folds), chosen on one
    metric and scored on the other (two folds); for each fold the held-out agreement (a tie counted as half)
    and fit (the worst strategy's median |log ratio|) of the chosen reading, of the defaults (reading 0) and
    of the median reading."""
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
        pick.pop("tied_readings")
        test_agree = np.nansum(agree[:, ~cm], axis=1)
        test_log = fit(logs, ~cl)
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
    """The chosen reading generalises when in every fold its held-out fit (the worst strategy's median |log
    ratio|) is below both the defaults' and the median reading's, and its held-out agreement is at least the
    defaults'."""
    return bool(
        (
            (cv.chosen_log < cv.default_log) & (cv.chosen_log < cv.median_log) & (cv.chosen_agree >= cv.default_agree)
        ).all()
    )


def ranked(R: pd.DataFrame) -> pd.DataFrame:
    """The readings in the rule's order: the candidates (agree + agree_tied >= the best agree) by fit (the worst
    strategy's median |log ratio|) and changes, then the others by agreement and fit (REPORT.md's top ten)."""
    cand = (R.agree + R.agree_tied >= R.agree.max()).astype(int)
    return (
        R.assign(_c=cand)
        .sort_values(["_c", "worst_med_log", "changes", "agree"], ascending=[False, True, True, False], kind="stable")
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
