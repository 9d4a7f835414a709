"""The claims ledger: every comparative claim of the abstract and Section 4, evaluated on our runs.

    python -m replication claims [--results results/runs] [--out results/claims.csv]

Each claim is a function of per-run features (features.py: RMS, settling times, heading overshoot,
in-window error) returning True (holds), False (fails) or None (cannot be judged, "n/a") and the evidence
(counts).  Every comparison is made within a tie band (band.py) measured from the numerical error:
differences smaller than the two values' errors are ties, counted as ties, and a claim decided only by ties
is a "tie".  ``EXPECTED`` is the verdict the ledger in REPORT.md states for the default configuration, with
its reason; tests/test_claims.py recomputes every claim from fresh simulations and asserts it, so CI
verifies the ledger; tests/test_claim_functions.py checks each claim function on tables with known
answers.  sensitivity.py and search.py evaluate the same claims under the other readings of the paper.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..outputs import write_text
from .band import EXACT, PAPER_BAND, TIE, Band, default_band
from .claim_functions import (
    c_corner_response,
    c_fastest,
    c_group2_early_oscillation,
    c_group2_square,
    c_low_speed_advantage,
    c_lowest_with,
    c_lowest_without,
    c_neso_estimates,
    c_neso_reduces,
    c_neso_where,
    c_neso_window,
    c_second_turn,
    c_speed,
    c_square_oscillation,
    c_velocity_fastest,
)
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

    def __post_init__(self):
        if not self.test:  # the claims judged on our runs are verified by tests/test_claims.py
            object.__setattr__(self, "test", f"tests/test_claims.py::test_claim[{self.id}]")


CLAIMS = [
    Claim(
        "C1",
        "Abstract; 4.4",
        "Without NESO the proposed strategy has the lowest RMS at all speeds and on all paths",
        c_lowest_without,
    ),
    Claim("C2", "4.4", "With NESO the proposed strategy still has the lowest RMS in all cases", c_lowest_with),
    Claim("C3", "4.4", "Adding NESO generally decreases the errors of all strategies", c_neso_reduces),
    Claim("C4", "4.1 (Fig. 6d-f)", "NESO significantly reduces the impact of the disturbance", c_neso_window),
    Claim("C5", "4.1-4.4", "Tracking accuracy of all strategies decreases as the speed increases", c_speed),
    Claim(
        "C6",
        "Abstract; 4.1-4.3",
        "The proposed strategy converges to the trajectory fastest, followed by Group 1",
        c_fastest,
    ),
    Claim("C7", "4.1 (Fig. 7)", "The proposed dynamic controller tracks the target speed fastest", c_velocity_fastest),
    Claim(
        "C8",
        "4.3",
        "On the right-angle path both baselines oscillate, more so at higher speed; the proposed is more stable",
        c_square_oscillation,
    ),
    Claim("C9", "4.3-4.4", "Group 2 deteriorates most on the right-angle path at high speed", c_group2_square),
    Claim("C10", "4.4", "The proposed strategy's advantage is largest at low speed", c_low_speed_advantage),
    Claim(
        "C11",
        "4.1",
        "On the circle Group 2 oscillates most in the early stage, more at higher speed, and converges last",
        c_group2_early_oscillation,
    ),
    Claim("C12", "4.3", "Passing the second right-angle turn, Group 2 deteriorates further", c_second_turn),
    Claim(
        "C13",
        "4.3 (Fig. 18)",
        "At the right angles the proposed law gives a larger control output and a shorter response",
        c_corner_response,
    ),
    Claim(
        "C14",
        "4.4",
        "NESO's error reduction is largest at high speed and on the complex (eight, right-angle) paths",
        c_neso_where,
    ),
    Claim("C15", "3.2.1", "In closed loop the NESO estimates the lumped disturbance F_m", c_neso_estimates),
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
        "Group 2 has the lower RMS_xy on the circle and the eight at 1.0 m/s (circle 0.5 m/s: a tie), "
        "Group 1 the lower RMS_theta on the eight at 1.0 m/s",
    ),
    "C2": ("fails", "the same cells as C1: under the lumped disturbance NESO moves no RMS beyond the band"),
    "C3": ("fails", "NESO's effect on RMS is inside the tie band for nearly every comparison (lumped reading)"),
    "C4": ("holds", "inside the window NESO cuts the baselines' error where the disturbance shows"),
    "C5": ("fails", "Group 2 on the square: RMS_xy at 0.3 m/s is below that at 0.15 m/s, with and without NESO"),
    "C6": ("fails", "Group 2 reaches 0.05 m first in most runs; the proposed law only on about half of them"),
    "C7": ("holds", "the predefined-time sliding surface settles e_V first in every run"),
    "C8": ("fails", "Group 1's overshoot does not grow monotonically with speed"),
    "C9": ("fails", "Group 1, not Group 2, has the highest RMS_xy on the square at 0.6 m/s"),
    "C10": ("holds", "proposed / best-baseline RMS ratio is smallest at the lowest speed on every path"),
    "C11": ("fails", "Group 2 swings most early on, but less at higher speed, and it does not converge last"),
    "C12": (
        "fails",
        "after the second turn Group 1's error is the highest; Group 2 is between Group 1 and the proposed",
    ),
    "C13": (
        "holds",
        "the proposed law's corner peaks are the largest (about 280 V, unsaturated) and it recovers first",
    ),
    "C14": ("fails", "NESO's RMS reduction is inside the tie band nearly everywhere under the lumped reading"),
    "C15": ("holds", "x3^ follows F_m to within about 6-9 % RMS inside the window in every run"),
}


NOT_IN_TABLES = "not in the tables"


def judge(claim: Claim, F: pd.DataFrame, band: Band = EXACT) -> tuple[str, str]:
    """(verdict, evidence) of one claim on a feature table: holds, fails, tie (every deciding comparison
    inside ``band``), n/a (cannot be judged, e.g. runs diverged), or NOT_IN_TABLES when the table lacks a
    feature the claim needs (the paper's tables hold RMS only)."""
    if F[["RMS_xy", "RMS_theta"]].isna().any().any():
        return "n/a", f"{int(F.RMS_xy.isna().sum())} runs diverged"
    try:
        ok, evidence = claim.evaluate(F, band)
    except KeyError as exc:
        return NOT_IN_TABLES, f"needs {exc.args[0]}"
    return ({None: "n/a", TIE: TIE, True: "holds", False: "fails"}[ok]), evidence


def ledger(F: pd.DataFrame, band: Band = EXACT, paper: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per claim: our verdict and evidence within ``band``; with ``paper`` (paper_features()) also
    the verdict the same claim function gives on the paper's own Tables 3-8 (within PAPER_BAND)."""
    rows = []
    for c in CLAIMS:
        verdict, evidence = judge(c, F, band)
        row = {"id": c.id, "source": c.source, "claim": c.text, "verdict": verdict, "evidence": evidence}
        row["band"] = band.describe()
        if paper is not None:
            row["paper_verdict"], row["paper_evidence"] = judge(c, paper, PAPER_BAND)
        row["test"] = c.test
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--out", default="results/claims.csv")
    a = ap.parse_args(argv)
    runs = load_results(a.results)
    F = feature_table(runs)
    dt = {r.config["sim"]["record_dt"] for r in runs.values()}  # settling times carry one record interval
    band = default_band(float(max(dt)))  # the step error of the default step, whatever step the runs used
    L = ledger(F, band, paper_features())
    write_text(a.out, L.to_csv(index=False))
    write_text(Path(a.out).with_name("features.csv"), F.to_csv(index=False, float_format="%.6g"))
    for r in L.itertuples():
        print(f"{r.id:4s} {r.verdict:6s} (paper's tables: {r.paper_verdict}) {r.claim} -- {r.evidence}")
    print(f"tie band: {band.describe()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
