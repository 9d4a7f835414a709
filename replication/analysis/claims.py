"""The claims ledger: every comparative claim of the abstract and Section 4, evaluated on our runs.

    python -m replication claims [--results results/runs] [--out results/claims.csv] [--band results/band.csv]
                                 # + features.csv, accuracy.csv beside --out

The accuracy split (``accuracy``, accuracy.csv): for each strategy, in how many of the cell-metrics (path x
speed x NESO x {position, heading}) it alone is lowest (and tied for lowest) on the whole-run RMS, the RMS
after its own convergence outside the disturbance window, and the RMS inside the window (features.py), each
within the two values' measured errors, with the median of its values.

Each claim is a function of per-run features (features.py: RMS, settling times, heading overshoot,
in-window error) returning True (holds), False (fails) or None (cannot be judged, "n/a") and the evidence
(counts).  Every comparison is made within the two cells' own measured errors (band.py; results/band.csv,
errors.py: each cell's step error against h/8 and its spread over seeds, paired across strategies):
differences smaller than that are ties, counted as ties, and a claim decided only by ties is a "tie".
``EXPECTED`` is the verdict the ledger in REPORT.md states for the default configuration, with its reason;
tests/test_claims.py recomputes every claim from fresh simulations and asserts it, so CI verifies the ledger;
tests/test_claim_functions.py checks each claim function on tables with known answers.  sensitivity.py and
search.py evaluate the same claims under the other readings of the paper.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from ..outputs import write_text
from ..paper import STRATEGIES
from . import claim_functions as cf
from .band import BAND_CSV, EXACT, KEY, PAPER_BAND, TIE, Band, cmp, errors_of, load_errors
from .cells import Cells
from .features import feature_table, load_results, paper_features


@dataclass(frozen=True)
class Claim:
    """A ledger row: one claim of the paper, where it is made, and what judges it: a function of a feature
    table (``evaluate``, judged on our runs and on the paper's tables), the theory checks
    (``judged_by="theory"``: results/theory.json) or a study (``judged_by=<study>``: its summary writes
    results/ablations/<study>_claim.json); ``test`` is the test that verifies the verdict."""

    id: str
    source: str
    text: str
    evaluate: Callable[[pd.DataFrame, Band], tuple[bool | str | None, str]] | None = None
    judged_by: str = "runs"
    test: str = ""
    # a stricter reading than the sentence (shown beside the sentence's verdict, never instead of it)
    strict: Callable[[pd.DataFrame, Band], tuple[bool | str | None, str]] | None = None
    # judged on the paper's tables also without the cells D-TABLES suspects were never rerun with NESO
    paper_clean: bool = False

    def __post_init__(self):
        if not self.test:  # the claims judged on our runs are verified by tests/test_claims.py
            object.__setattr__(self, "test", f"tests/test_claims.py::test_claim[{self.id}]")


CLAIMS = [
    Claim(
        "C1",
        "Abstract; 4.4",
        "Without NESO the proposed strategy has the lowest RMS at all speeds and on all paths",
        cf.c_lowest_without,
    ),
    Claim(
        "C1p",
        "Abstract; 4.4 (RMS = position)",
        "C1 with RMS read as the position error RMS_xy alone",
        cf.c_lowest_position_without,
    ),
    Claim("C2", "4.4", "With NESO the proposed strategy still has the lowest RMS in all cases", cf.c_lowest_with),
    Claim(
        "C2p",
        "4.4 (RMS = position)",
        "C2 with RMS read as the position error RMS_xy alone",
        cf.c_lowest_position_with,
    ),
    Claim(
        "C3", "4.4", "Adding NESO generally decreases the errors of all strategies", cf.c_neso_reduces, paper_clean=True
    ),
    Claim(
        "C4",
        "4.1 (Fig. 6d-f)",
        "NESO significantly reduces the impact of the disturbance (judged per strategy, where the disturbance "
        "visibly raises its error)",
        cf.c_neso_window,
    ),
    Claim("C5", "4.1-4.4", "Tracking accuracy of all strategies decreases as the speed increases", cf.c_speed),
    Claim(
        "C6",
        "Abstract; 4.1-4.3",
        "The proposed strategy converges to the trajectory fastest (on the circle followed by Group 1)",
        cf.c_fastest,
        strict=cf.c_fastest_every_path,
    ),
    Claim(
        "C7", "4.1 (Fig. 7)", "The proposed dynamic controller tracks the target speed fastest", cf.c_velocity_fastest
    ),
    Claim(
        "C8",
        "4.3",
        "On the right-angle path both baselines oscillate, more so at higher speed; the proposed is more stable",
        cf.c_square_oscillation,
        strict=cf.c_square_oscillation_every_step,
    ),
    Claim("C9", "4.3-4.4", "Group 2 deteriorates most on the right-angle path at high speed", cf.c_group2_square),
    Claim("C10", "4.4", "The proposed strategy's advantage is largest at low speed", cf.c_low_speed_advantage),
    Claim(
        "C11",
        "4.1",
        "On the circle Group 2 oscillates most in the early stage, more at higher speed, and converges last",
        cf.c_group2_early_oscillation,
    ),
    Claim("C12", "4.3", "Passing the second right-angle turn, Group 2 deteriorates further", cf.c_second_turn),
    Claim(
        "C13",
        "4.3 (Fig. 18)",
        "At the right angles the proposed law gives a larger control output and a shorter response",
        cf.c_corner_response,
    ),
    Claim(
        "C14",
        "4.4",
        "NESO's error reduction is largest at high speed and on the complex (eight, right-angle) paths",
        cf.c_neso_where,
        strict=cf.c_neso_where_all,
    ),
    Claim("C15", "3.2.1", "In closed loop the NESO estimates the lumped disturbance F_m", cf.c_neso_estimates),
    Claim(
        "C17",
        "4.1 (zoomed plots, 'better accuracy')",
        "On the circle, after convergence and outside the disturbance window, the proposed strategy tracks most "
        "accurately",
        cf.c_accuracy_steady_circle,
    ),
    Claim(
        "C19",
        "4.3 (zoomed plot, 'higher tracking accuracy')",
        "On the right-angle path, after convergence and outside the disturbance window, the proposed strategy "
        "tracks most accurately",
        cf.c_accuracy_steady_square,
    ),
    Claim(
        "C18",
        "4.1 (zoomed plots)",
        "Inside the disturbance window the proposed strategy still tracks most accurately",
        cf.c_accuracy_window,
    ),
]

# The claims of the proofs, judged by the theory checks (analysis/theory.py), and those judged on a study.
THEORY_CLAIMS = [
    Claim(
        "T2",
        "Theorem 1, step 1",
        "zeta converges to 0 before T2 from any initial error",
        judged_by="theory",
        test="tests/test_kinematic_theory.py::test_zeta_settles_before_T2",
    ),
    Claim(
        "T1",
        "Theorem 1, step 2",
        "on zeta = 0, e_x and e_theta converge to 0 before T1",
        judged_by="theory",
        test="tests/test_kinematic_theory.py::test_paper_claim_ex_etheta_zero_within_T1_after_zeta (strict xfail)",
    ),
    Claim(
        "T3",
        "Theorem 2",
        "S reaches the sliding surface (boundary layer) before T3",
        judged_by="theory",
        test="tests/test_sliding_mode_theory.py::test_S_reaches_layer_before_T3_proof_placement",
    ),
    Claim(
        "NESO",
        "Section 3.2.1",
        "the NESO error system is Hurwitz and has a Lyapunov function",
        judged_by="theory",
        test="tests/test_observer.py",
    ),
    Claim(
        "K2",
        "Abstract; Section 1",
        "the y-axis error term k2 atan(e_y) in omega_c removes the persisting e_y of laws without it",
        judged_by="theory",
        test="tests/test_kinematic_theory.py::test_k2_term_removes_persisting_ey",
    ),
]
STUDY_CLAIMS = [
    Claim(
        "C16",
        "Abstract; 3.2.2",
        "The proposed dynamic law overcomes the singularity problem (bounded control at de = 0)",
        judged_by="edot_floor",
        test="tests/test_singularity.py",
    ),
]
# every row of REPORT.md's ledger, in its order
LEDGER = THEORY_CLAIMS + CLAIMS + STUDY_CLAIMS
BY_ID = {c.id: c for c in LEDGER}

# The verdicts REPORT.md's ledger states for the default configuration, each with its reason (checked by
# tests/test_claims.py on fresh simulations with a freshly measured tie band).
EXPECTED = {
    "C1": (
        "fails",
        "the proposed law is lowest in 14 of the 18 NESO-off cell-metrics: Group 2 on the circle at 0.5 and 1.0 m/s "
        "and on the eight at 1.0 m/s in RMS_xy, Group 1 on the eight at 1.0 m/s in RMS_theta",
    ),
    "C1p": (
        "fails",
        "read as position RMS only, the paper's tables hold it (9/9) but our runs do not: Group 2's RMS_xy is lower "
        "on the circle at 0.5 and 1.0 m/s and on the eight at 1.0 m/s",
    ),
    "C2": ("fails", "the same cells as C1: under the lumped disturbance NESO moves the proposed law's RMS by < 0.01 %"),
    "C2p": ("fails", "the same position cells as C1p"),
    "C3": (
        "fails",
        "NESO lowers the baselines' whole-run RMS in most comparisons, but the proposed law's by less than its "
        "own numerical error in every one (lumped reading): the claim needs all three strategies",
    ),
    "C4": (
        "holds",
        "NESO cuts the in-window error of Group 1 and Group 2 by more than 20 % wherever the disturbance shows; "
        "the proposed law shows no disturbance and is not judged",
    ),
    "C5": ("fails", "two of the 18 series do not grow with speed (within the band)"),
    "C6": ("fails", "the proposed law reaches 0.05 m first in fewer than half of the runs"),
    "C7": ("holds", "the predefined-time sliding surface settles e_V first in every run"),
    "C8": (
        "holds",
        "the sentence (top against lowest speed): both baselines overshoot more at 0.6 than at 0.15 m/s and the "
        "proposed least; the stricter every-step test fails (Group 1 is not monotone)",
    ),
    "C9": ("fails", "Group 1, not Group 2, has the highest RMS_xy on the square at 0.6 m/s"),
    "C10": ("holds", "proposed / best-baseline RMS ratio is smallest at the lowest speed on every path"),
    "C11": ("fails", "Group 2 swings most early on, but less at higher speed, and it does not converge last"),
    "C12": ("fails", "after the second turn Group 1's error is the highest, Group 2's is never the highest"),
    "C13": ("holds", "the proposed law's corner peaks are the largest and it recovers first"),
    "C14": (
        "holds",
        "of the 15 comparisons the decided ones go the claim's way by a narrow majority; the proposed law's NESO "
        "effects are inside its own band (lumped reading)",
    ),
    "C15": ("holds", "x3^ follows F_m to within the NESO tolerance inside the window in every run"),
    "C17": (
        "fails",
        "on the circle, after convergence, the proposed law is lowest in only part of the cell-metrics: its "
        "whole-run lead there comes partly from the initial transient",
    ),
    "C19": ("holds", "on the right-angle path the proposed law is lowest after convergence in every cell-metric"),
    "C18": ("fails", "inside the window the proposed law is lowest in fewer than half of the cell-metrics"),
}


NOT_IN_TABLES = "not in the tables"


def judge(claim: Claim, F, band: Band = EXACT) -> tuple[str, str]:
    """(verdict, evidence) of one claim on a feature table (a Cells carrying its measured errors, or a
    DataFrame judged within the uniform ``band``): holds, fails, tie (every deciding comparison inside the
    errors), n/a (cannot be judged, e.g. runs diverged), or NOT_IN_TABLES when the table lacks a feature the
    claim needs (the paper's tables hold RMS only)."""
    T = cf.cells_of(F, band)
    diverged = sum(math.isnan(r["RMS_xy"]) or math.isnan(r["RMS_theta"]) for r in T.rows.values())
    if diverged:
        return "n/a", f"{diverged} runs diverged"
    try:
        ok, evidence = claim.evaluate(T)
    except KeyError as exc:
        return NOT_IN_TABLES, f"needs {exc.args[0]}"
    return ({None: "n/a", TIE: TIE, True: "holds", False: "fails"}[ok]), evidence


def counts(evidence) -> dict:
    """The counts a verdict rests on (band.Evidence: wins, ties, compared), empty where it has none."""
    return {k: getattr(evidence, a, None) for k, a in (("wins", "wins"), ("ties", "ties"), ("compared", "n"))}


def strictly(claim: Claim) -> Claim:
    """The claim judged by its stricter reading."""
    return replace(claim, evaluate=claim.strict)


def suspect_cells(P: pd.DataFrame) -> pd.DataFrame:
    """The rows of the paper's feature table that D-TABLES suspects were never rerun with NESO: a strategy's
    cells whose RMS_xy and RMS_theta the paper prints identically with and without NESO."""
    key = ["trajectory", "strategy", "speed"]
    w = P.pivot_table(index=key, columns="neso", values=["RMS_xy", "RMS_theta"])
    same = (w[("RMS_xy", False)] == w[("RMS_xy", True)]) & (w[("RMS_theta", False)] == w[("RMS_theta", True)])
    cells = set(same[same].index)
    return P[[tuple(r) in cells for r in P[key].itertuples(index=False)]]


def ledger(T: Cells, paper: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per claim: our verdict and evidence on the table T (its values carry their errors: claims.main
    gives ours their measured ones) and by the stricter reading where a claim has one; with ``paper``
    (paper_features()) also the verdict the same claim function gives on the paper's own Tables 3-8 (within
    PAPER_BAND), with and without the cells D-TABLES suspects."""
    rows = []
    clean = None if paper is None else paper.drop(suspect_cells(paper).index)
    for c in CLAIMS:
        verdict, evidence = judge(c, T)
        row = {"id": c.id, "source": c.source, "claim": c.text, "verdict": verdict, "evidence": evidence}
        row |= counts(evidence)
        row["strict_verdict"], row["strict_evidence"] = judge(strictly(c), T) if c.strict else ("", "")
        if paper is not None:
            row["paper_verdict"], row["paper_evidence"] = judge(c, paper, PAPER_BAND)
            if c.paper_clean:
                row["paper_verdict_clean"], row["paper_evidence_clean"] = judge(c, clean, PAPER_BAND)
                row["suspect_rows"] = len(paper) - len(clean)
        row["test"] = c.test
        rows.append(row)
    return pd.DataFrame(rows)


SPLIT = {
    "whole run": ("RMS_xy", "RMS_theta"),
    "after convergence": ("steady_xy", "steady_theta"),
    "inside the window": ("win_err", "win_theta"),
}


def accuracy(T: Cells) -> pd.DataFrame:
    """One row per strategy and part of the run (SPLIT): cell-metrics where it alone is lowest, tied for
    lowest, judged, and the median of its position [m] and heading [rad] values (T carries each value's
    measured errors)."""
    rows = []
    for part, values in SPLIT.items():
        for s in STRATEGIES:
            wins = ties = n = 0
            mine = {m: [] for m in values}
            for p, v, ne in T.cells():
                for m in values:
                    x = {c: T(m, p, c, v, ne) for c in STRATEGIES}
                    if any(np.isnan(y.x) for y in x.values()):
                        continue
                    others = min((y for c, y in x.items() if c != s), key=float)
                    c = cmp(x[s], others)
                    n, wins, ties = n + 1, wins + (c < 0), ties + (c == 0)
                    mine[m].append(x[s].x)
            rows.append(
                {"part": part, "strategy": s, "lowest": wins, "tied": ties, "judged": n}
                | {
                    f"median_{what}": float(np.median(mine[m])) if mine[m] else np.nan
                    for what, m in zip(("position", "heading"), values)
                }
            )
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--out", default="results/claims.csv")
    ap.add_argument("--band", default=BAND_CSV, help="the runs' measured errors (errors.py)")
    a = ap.parse_args(argv)
    F = feature_table(load_results(a.results))
    T = measured_table(F, load_errors(a.band), a.band)
    L = ledger(T, paper_features())
    write_text(a.out, L.to_csv(index=False))
    write_text(Path(a.out).with_name("features.csv"), F.to_csv(index=False, float_format="%.9g"))
    write_text(Path(a.out).with_name("accuracy.csv"), accuracy(T).to_csv(index=False, float_format="%.6g"))
    for r in L.itertuples():
        print(f"{r.id:4s} {r.verdict:6s} (paper's tables: {r.paper_verdict}) {r.claim} -- {r.evidence}")
    return 0


def measured_table(F: pd.DataFrame, E: pd.DataFrame, source: str = "the band") -> Cells:
    """The feature table F with each value's measured errors (error rows E of errors.py), after checking that
    E was measured on F's runs: every value of F is the band's value of that cell."""
    key = KEY
    long = F.melt(id_vars=key, var_name="feature", value_name="x").dropna(subset=["x"])
    m = long.merge(E[[*key, "feature", "value"]], on=[*key, "feature"], how="left")
    same = np.isclose(m.x, m.value, rtol=1e-7, atol=0) | (m.x == m.value) | (m.x.isna() & m.value.isna())
    bad = m[~same]
    if len(bad):
        r = bad.iloc[0]
        raise SystemExit(
            f"error: {source} was not measured on these runs ({len(bad)} values differ, e.g. {r.feature} of "
            f"{r.trajectory} {r.strategy} {r.speed:g} m/s NESO {r.neso}: {r.x} here, {r.value} there): rebuild it "
            f"(make {source})"
        )
    return Cells(F, errors=errors_of(E))


if __name__ == "__main__":
    sys.exit(main())
