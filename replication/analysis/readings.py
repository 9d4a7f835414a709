"""The readings of the paper's open choices: the factors of the factorial search (search.py simulates it),
the figures of merit of one reading against the paper's Tables 3-8, the ranking of the readings and the
generated best-fit profile, and the analysis of the search's table (which choices decide a claim).
Reads tables only: imports neither numba nor Hydra.

Per reading (every comparison within the measured tie band, band.default_band; the paper's values within
band.PAPER_BAND):
    best, best_tied      cell-metrics (of 36) where the proposed strategy is lowest / tied for lowest
    agree, agree_tied    cell-metrics where our lowest strategy is the paper's / the two tie sets overlap
    med_log, med_log_<s> median |log(ours / paper)| over the 108 cells and per strategy (36 each)
    C1 ... C15           the claims ledger's verdicts
Best = most agreements, then most proposed wins, then the smallest median |log ratio|, then the fewest
changes from the defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..paper import N_CELL_METRICS as N
from ..paper import STRATEGIES
from .band import PAPER_BAND, Band
from .claims import CLAIMS, judge

METRICS = ("RMS_xy", "RMS_theta")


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
)
NAMES = [f.name for f in FACTORS]


def _lowest_set(values: dict[str, float], band: Band) -> set[str]:
    """The strategies tied with the lowest value."""
    low = min(values, key=values.get)
    return {s for s, v in values.items() if band.cmp(v, values[low]) == 0}


def score(F: pd.DataFrame, P: pd.DataFrame, band: Band) -> dict:
    """The search's figures of merit of one reading's feature table F against the paper's P."""
    key = ["trajectory", "speed", "neso"]
    ours, paper = F.set_index([*key, "strategy"]), P.set_index([*key, "strategy"])
    best = best_tied = agree = agree_tied = 0
    for idx, _ in F.groupby(key):
        for m in METRICS:
            o = {s: ours.loc[(*idx, s), m] for s in STRATEGIES}
            p = {s: paper.loc[(*idx, s), m] for s in STRATEGIES}
            if any(math.isnan(v) for v in o.values()):
                continue
            lo, lp = _lowest_set(o, band), _lowest_set(p, PAPER_BAND)
            best, best_tied = best + (lo == {"proposed"}), best_tied + ("proposed" in lo and len(lo) > 1)
            agree, agree_tied = agree + (lo == lp and len(lo) == 1), agree_tied + (bool(lo & lp) and lo != lp)
    logs = pd.concat([np.abs(np.log(ours[m] / paper[m])) for m in METRICS])
    row = {"best": best, "best_tied": best_tied, "agree": agree, "agree_tied": agree_tied}
    row["med_log"] = float(logs.median())
    for s in STRATEGIES:
        row[f"med_log_{s}"] = float(logs[logs.index.get_level_values("strategy") == s].median())
    for c in CLAIMS:
        row[c.id] = judge(c, F, band)[0]
    return row


def ranked(R: pd.DataFrame) -> pd.DataFrame:
    """The readings best first: most agreements, most proposed wins, smallest median |log ratio|, fewest
    changes from the defaults (the order of REPORT.md's top ten; the first is best_fit.yaml)."""
    return R.sort_values(["agree", "best", "med_log", "changes"], ascending=[False, False, True, True], kind="stable")


def best_reading(R: pd.DataFrame) -> pd.Series:
    return ranked(R).iloc[0]


def best_fit_yaml(row: pd.Series) -> str:
    """conf/reading/best_fit.yaml: the defaults plus the flipped factors (reading keys, or reading fragments
    such as +exponents=remark4 as defaults-list entries)."""
    on = [f for f in FACTORS if row[f.name]]
    groups = [o.removeprefix("+").split("=") for f in on for o in f.overrides if o.startswith("+")]
    lines = [
        "# Generated by `make readings` (replication.readings): the reading of the factorial search that agrees best",
        f"# with the paper's Tables 3-8 (lowest strategy in {int(row.agree)}/{N} cell-metrics, median",
        f"# |log(ours/paper)| {row.med_log:.3f}).  Do not edit: rerun the search.",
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
