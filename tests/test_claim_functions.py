"""The claim functions of claims.py on inputs whose answer is known: small synthetic feature tables built so
that a claim holds, or fails in one place, and the paper's own Tables 3-8 (data/paper_tables.csv), whose
verdicts are derived by hand below.  A claim function that cannot come out either way fails here."""

from __future__ import annotations

import pandas as pd
import pytest

from replication.analysis.band import PAPER_BAND, Band
from replication.analysis.cells import Cells
from replication.analysis.claims import CLAIMS, NOT_IN_TABLES, judge, strictly, suspect_cells
from replication.analysis.features import paper_features
from replication.paper import cells

BY_ID = {c.id: c for c in CLAIMS}
BASE = {"group2": 3.0, "group1": 2.0, "proposed": 1.0}  # proposed lowest everywhere


def table(rms=lambda path, strategy, speed, neso: BASE[strategy] * (1 + speed) * (0.9 if neso else 1.0)):
    """54 cells with RMS_xy = RMS_theta = rms(cell); the default: proposed lowest, RMS grows with speed,
    NESO lowers every RMS by 10 %."""
    rows = [
        {"trajectory": p, "strategy": s, "speed": v, "neso": n, "RMS_xy": rms(p, s, v, n), "RMS_theta": rms(p, s, v, n)}
        for p, s, v, n in cells()
    ]
    return pd.DataFrame(rows)


def verdict(cid, F):
    return judge(BY_ID[cid], F)[0]


def test_the_reference_table_makes_the_rms_claims_hold():
    F = table()
    for cid in ("C1", "C2", "C3", "C5"):
        assert verdict(cid, F) == "holds", (cid, judge(BY_ID[cid], F))


@pytest.mark.parametrize("neso,cid,other", [(False, "C1", "C2"), (True, "C2", "C1")])
def test_lowest_rms_fails_on_one_cell(neso, cid, other):
    """Group 1 below the proposed strategy in a single cell (eight, 1.0 m/s) with or without NESO."""

    def rms(p, s, v, n):
        if (p, v, n, s) == ("eight", 1.0, neso, "group1"):
            return 0.5
        return BASE[s] * (1 + v) * (0.9 if n else 1.0)

    F = table(rms)
    assert judge(BY_ID[cid], F) == ("fails", "proposed lowest in 16/18 cell-metrics")
    assert verdict(other, F) == "holds"


def test_neso_claim_fails_when_one_strategy_gains_nothing():
    F = table(lambda p, s, v, n: BASE[s] * (1 + v) * (1.0 if s == "group1" else (0.9 if n else 1.0)))
    ok, ev = BY_ID["C3"].evaluate(F)
    assert not ok and "group1 0/18" in ev, ev


def test_speed_claim_fails_when_one_series_falls():
    F = table(lambda p, s, v, n: BASE[s] * ((2 - v) if (p, s, n) == ("square", "group2", True) else (1 + v)))
    ok, ev = BY_ID["C5"].evaluate(F)
    assert not ok and "17/18" in ev, ev


def test_group2_on_the_square_and_low_speed_advantage():
    assert verdict("C9", table()) == "holds"  # Group 2 (3x) is the worst everywhere
    worst_g1 = table(lambda p, s, v, n: 5.0 if (p, s) == ("square", "group1") else BASE[s] * (1 + v))
    assert verdict("C9", worst_g1) == "fails"
    # proposed / best baseline smallest at the lowest speed on every path: holds; reversed on one path: fails
    adv = table(lambda p, s, v, n: v * (1 + v) if s == "proposed" else 2.0 * (1 + v))
    assert verdict("C10", adv) == "holds"
    rev = table(lambda p, s, v, n: (1 / v if p == "circle" else v) * (1 + v) if s == "proposed" else 9.0 * (1 + v))
    assert verdict("C10", rev) == "fails"


def test_claims_needing_time_series_are_not_judged_on_tables():
    F = table()
    for cid in ("C4", "C6", "C7", "C8", "C11", "C12", "C13", "C15"):
        assert verdict(cid, F) == NOT_IN_TABLES, cid


def test_verdicts_on_the_papers_own_tables():
    """Derived by reading Tables 3-8:
    C1, C2  fail, 17/18: on the eight at 1.0 m/s Group 1's RMS_theta is below the proposed strategy's, without
            NESO (0.13027 < 0.14563, Table 4) and with it (0.12838 < 0.14586, Table 7); every other cell-metric
            is the proposed strategy's.
    C3      fails: Group 1's RMS is lower with NESO in only 7 of its 18 comparisons; 10 are ties within the
            paper's rounding (Table 6 repeats Table 3 at 0.5 and 1.0 m/s, and a few cells differ by < 1e-4).
    C5      fails: RMS_xy grows with speed in 14 of 18 series.
    C9      holds: Group 2 has the highest RMS_xy on the square at 0.6 m/s, with and without NESO.
    C10     holds: proposed / best baseline is smallest at the lowest speed on all three paths.
    C14     holds as the sentence says it (most comparisons: 8 of the 15 go its way, 6 against, 1 tie) and fails by
            the stricter reading (all 15): on the square NESO lowers the proposed RMS_xy by 5.1 % at 0.15 m/s
            (0.030856 -> 0.029278, Tables 5, 8) but raises it at 0.6 m/s (0.11077 -> 0.11087).
    C3 without the cells D-TABLES suspects (Group 1's cells printed identically with and without NESO:
            circle 0.5 and 1.0 m/s, the square's three): holds, Group 1 lower with NESO in 7 of its 8 remaining
            comparisons."""
    P = paper_features()
    assert len(P) == 54
    got = {cid: judge(BY_ID[cid], P, PAPER_BAND) for cid in ("C1", "C2", "C3", "C5", "C9", "C10", "C14")}
    assert got["C1"] == ("fails", "proposed lowest in 17/18 cell-metrics")
    assert got["C2"] == ("fails", "proposed lowest in 17/18 cell-metrics")
    assert got["C3"][0] == "fails" and "group1 7/18 (10 tied)" in got["C3"][1], got["C3"]
    assert got["C5"] == ("fails", "RMS_xy increases with speed in 14/18 series")
    assert got["C9"][0] == "holds" and got["C10"][0] == "holds", got
    assert got["C14"][0] == "holds" and "8/15 (1 tied)" in got["C14"][1], got["C14"]
    strict = judge(strictly(BY_ID["C14"]), P, PAPER_BAND)
    assert strict[0] == "fails" and "proposed 5.1/0.18/-0.09" in strict[1], strict
    S = suspect_cells(P)
    assert set(S.strategy) == {"group1"} and len(S) == 10, S
    assert set(zip(S.trajectory, S.speed)) == {
        ("circle", 0.5),
        ("circle", 1.0),
        ("square", 0.15),
        ("square", 0.3),
        ("square", 0.6),
    }
    clean = judge(BY_ID["C3"], P.drop(S.index), PAPER_BAND)
    assert clean[0] == "holds" and "group1 7/8" in clean[1], clean


BAND = Band(rel=0.005, dt=0.01, source="test")


def test_differences_inside_the_band_are_ties_not_wins():
    """Proposed 0.3 % below Group 1 everywhere: a win exactly, a tie within a 0.5 % band; 2 % below: a win."""
    near = table(lambda p, s, v, n: (0.997 if s == "proposed" else 1.0) * (1 + v) * (1.0 if s != "group2" else 2.0))
    assert verdict("C1", near) == "holds"
    assert judge(BY_ID["C1"], near, BAND) == ("tie", "proposed lowest in 0/18 (18 tied) cell-metrics")
    far = table(lambda p, s, v, n: (0.98 if s == "proposed" else 1.0) * (1 + v) * (1.0 if s != "group2" else 2.0))
    assert judge(BY_ID["C1"], far, BAND)[0] == "holds"


def test_neso_effect_inside_the_band_does_not_count_as_a_decrease():
    """NESO lowering every RMS by 0.1 % (below a 0.5 % band) is no decrease: C3 fails; by 10 %, it holds."""
    tiny = table(lambda p, s, v, n: BASE[s] * (1 + v) * (0.999 if n else 1.0))
    assert verdict("C3", tiny) == "holds"  # an exact comparison is fooled
    ok, ev = BY_ID["C3"].evaluate(tiny, BAND)
    assert ok is False and "group2 0/18 (18 tied)" in ev, ev
    assert BY_ID["C3"].evaluate(table(), BAND)[0] is True


def test_speed_series_with_a_flat_step_is_a_tie():
    flat = table(lambda p, s, v, n: BASE[s] * (1 + max(v, 0.5)) if p == "circle" else BASE[s] * (1 + v))
    assert judge(BY_ID["C5"], flat, BAND) == ("tie", "RMS_xy increases with speed in 12/18 (6 tied) series")


def test_group2_worst_within_the_band_is_a_tie():
    close = table(lambda p, s, v, n: {"group2": 3.0, "group1": 2.995, "proposed": 1.0}[s] * (1 + v))
    assert judge(BY_ID["C9"], close, BAND)[0] == "tie" and verdict("C9", close) == "holds"


def with_features(F, **cols):
    """F with extra feature columns, each a function of (path, strategy, speed, neso)."""
    F = F.copy()
    for name, fn in cols.items():
        F[name] = [fn(r.trajectory, r.strategy, r.speed, r.neso) for r in F.itertuples()]
    return F


def test_group2_early_oscillation_C11():
    """Holds: Group 2 swings most, more with speed, settles last; fails when its swing shrinks with speed."""
    osc = lambda p, s, v, n: 3.0 + v if s == "group2" else 1.0  # noqa: E731
    tpos = lambda p, s, v, n: 10.0 if s == "group2" else 2.0  # noqa: E731
    F = with_features(table(), osc_early=osc, t_pos=tpos)
    assert judge(BY_ID["C11"], F, BAND)[0] == "holds", judge(BY_ID["C11"], F, BAND)
    shrink = with_features(F, osc_early=lambda p, s, v, n: 3.0 - v if s == "group2" else 1.0)
    assert judge(BY_ID["C11"], shrink, BAND)[0] == "fails"
    level = with_features(F, osc_early=lambda p, s, v, n: 3.0 if s == "group2" else 1.0)  # flat: ties only
    assert judge(BY_ID["C11"], level, BAND)[0] == "tie"


def test_second_turn_C12():
    F = with_features(table(), turn2_err=lambda p, s, v, n: 0.1 if s == "group2" else 0.05)
    assert verdict("C12", F) == "holds"
    g1 = with_features(table(), turn2_err=lambda p, s, v, n: {"group1": 0.2, "group2": 0.1}.get(s, 0.05))
    assert verdict("C12", g1) == "fails"


def test_corner_response_C13():
    u = lambda p, s, v, n: 300.0 if s == "proposed" else 200.0  # noqa: E731
    F = with_features(table(), u_corner=u, t_recover=lambda p, s, v, n: 1.0 if s == "proposed" else 2.0)
    assert verdict("C13", F) == "holds"
    slow = with_features(F, t_recover=lambda p, s, v, n: 3.0 if s == "proposed" else 2.0)
    assert verdict("C13", slow) == "fails"
    small = with_features(F, u_corner=lambda p, s, v, n: 100.0 if s == "proposed" else 200.0)
    assert verdict("C13", small) == "fails"


def test_neso_benefit_where_C14():
    """NESO's reduction grows with speed and is tripled on the eight and the square: holds; shrinking with
    speed: fails; a 0.1 % reduction everywhere inside a 0.5 % band: ties, so the claim is a tie."""

    def rms(gain):
        return lambda p, s, v, n: BASE[s] * (1 + v) * ((1 - gain(p, v)) if n else 1.0)

    grow = table(rms(lambda p, v: 0.1 * v * (1 if p == "circle" else 3)))
    assert judge(BY_ID["C14"], grow, BAND)[0] == "holds", judge(BY_ID["C14"], grow, BAND)
    shrink = table(rms(lambda p, v: 0.01 / v * (1 if p == "circle" else 3)))
    assert judge(BY_ID["C14"], shrink, BAND)[0] == "fails"
    tiny = table(rms(lambda p, v: 0.001))
    assert judge(BY_ID["C14"], tiny, BAND)[0] == "tie"


def test_neso_estimates_C15():
    F = with_features(table(), neso_err=lambda p, s, v, n: 0.1)
    assert verdict("C15", F) == "holds"
    bad = with_features(table(), neso_err=lambda p, s, v, n: 0.5 if (p, s) == ("eight", "group1") else 0.1)
    assert judge(BY_ID["C15"], bad)[0] == "fails" and "48/54" in judge(BY_ID["C15"], bad)[1]
    none = with_features(table(), neso_err=lambda p, s, v, n: float("nan"))
    assert verdict("C15", none) == "n/a"


def features_table(value=lambda p, s, v, n, f: BASE[s] * (1 + v)):
    """54 cells with every RMS-like feature = value(cell, feature) and the window features of a disturbance
    that every strategy feels (in-window error twice the error before it)."""
    feats = ("RMS_xy", "RMS_theta", "steady_xy", "steady_theta", "win_err", "win_theta", "pre_err")
    return pd.DataFrame(
        [
            {"trajectory": p, "strategy": s, "speed": v, "neso": n, **{f: value(p, s, v, n, f) for f in feats}}
            for p, s, v, n in cells()
        ]
    )


@pytest.mark.parametrize(
    "cid,feature,path,n",
    [("C17", "steady_xy", "circle", 12), ("C19", "steady_theta", "square", 12), ("C18", "win_theta", "circle", 36)],
)
def test_accuracy_claims_fail_on_one_cell_after_convergence_or_in_the_window(cid, feature, path, n):
    assert judge(BY_ID[cid], features_table())[0] == "holds"
    low = {"circle": 0.5, "square": 0.15}[path]
    one = lambda p, s, v, ne, f: 0.1 if (p, s, v, ne, f) == (path, "group2", low, True, feature) else BASE[s]  # noqa: E731
    verdict_, evidence = judge(BY_ID[cid], features_table(one))
    assert verdict_ == "fails" and f"{n - 1}/{n}" in evidence, evidence
    # the whole-run claim does not see it: RMS untouched
    assert judge(BY_ID["C1"], features_table(one))[0] == "holds"


def test_each_accuracy_sentence_reads_its_own_path():
    """A cell of the square where Group 2 is lowest after convergence fails 4.3's sentence (C19), not 4.1's
    (C17, the circle)."""
    one = lambda p, s, v, ne, f: 0.1 if (p, s, f) == ("square", "group2", "steady_xy") else BASE[s]  # noqa: E731
    assert judge(BY_ID["C17"], features_table(one))[0] == "holds"
    assert judge(BY_ID["C19"], features_table(one))[0] == "fails"


def test_position_reading_of_the_lowest_rms_claims_ignores_heading():
    """Group 1 lowest in one heading cell: C1 (both metrics) fails, C1p (position only) holds."""
    F = table()
    F.loc[(F.strategy == "group1") & (F.trajectory == "eight") & (F.speed == 1.0) & ~F.neso, "RMS_theta"] = 0.01
    assert judge(BY_ID["C1"], F)[0] == "fails" and judge(BY_ID["C1p"], F) == (
        "holds",
        "proposed lowest in 9/9 position cell-metrics",
    )


def test_accuracy_claims_use_each_values_own_error():
    """0.8 % apart after convergence: a tie where those values carry a 0.5 % step error each, a win where
    they carry 0.1 % (the whole-run values' errors do not enter)."""
    near = lambda p, s, v, n, f: (1.0 if s == "proposed" else 1.008) if f.startswith("steady") else BASE[s]  # noqa: E731
    F = features_table(near)

    def errors(rel):
        return {
            (r.trajectory, r.strategy, float(r.speed), bool(r.neso)): {
                f: ((rel if f.startswith("steady") else 0.0) * getattr(r, f), 0.0, None, 0.0) for f in F.columns[4:]
            }
            for r in F.itertuples(index=False)
        }

    assert judge(BY_ID["C17"], Cells(F, errors=errors(0.005)))[0] == "tie"
    assert judge(BY_ID["C17"], Cells(F, errors=errors(0.001)))[0] == "holds"


def test_neso_window_claim_is_judged_only_where_the_disturbance_shows():
    """The baselines' in-window error doubles without NESO and halves with it: holds on them; the proposed
    law's does not rise at all: not judged, and said so (it is no evidence for the claim)."""

    def v(p, s, speed, n, f):
        if f == "win_err":
            return 1.0 if s == "proposed" else (2.0 if not n else 0.6)
        return 1.0

    ok, evidence = BY_ID["C4"].evaluate(features_table(v))
    assert ok is True and "not judged: proposed (disturbance visible in 0/9 runs" in evidence, evidence
    worse = lambda p, s, speed, n, f: 2.0 if f == "win_err" and not n else (1.9 if f == "win_err" else 1.0)  # noqa: E731
    ok, evidence = BY_ID["C4"].evaluate(features_table(worse))
    assert ok is False and "not judged" not in evidence, evidence


def test_sentence_and_strict_readings_can_differ():
    """C14: NESO's gain larger at the top speed on every path and strategy (9 comparisons as claimed) but not
    larger on the complex paths (6 against): the sentence (most comparisons) holds, the strict reading (all)
    fails."""

    def rms(p, s, v, n):
        gain = 0.1 * v * (2.0 if p == "circle" else 1.0)  # larger at high speed; the circle gains the most
        return 1.0 * (1 - gain) if n else 1.0

    F = table(rms)
    ok, evidence = BY_ID["C14"].evaluate(F)
    assert ok is True and evidence.startswith("9/15"), evidence
    assert judge(strictly(BY_ID["C14"]), F)[0] == "fails"


@pytest.mark.parametrize("cid", ["C1", "C1p", "C5", "C17", "C18", "C19"])
def test_a_claim_with_nothing_to_compare_is_not_judged_not_held(cid):
    """No disturbance: no window, so no in-window value anywhere (nan); a claim without evidence is n/a."""
    empty = lambda p, s, v, n, f: float("nan")  # noqa: E731
    verdict_, evidence = judge(BY_ID[cid], features_table(empty))
    assert verdict_ == "n/a", (cid, verdict_, evidence)


def test_the_ledger_records_the_counts_a_verdict_rests_on():
    """The counts behind a verdict are fields of the ledger (what reads it reads numbers, not the text)."""
    from replication.analysis.claims import ledger

    F = table(lambda p, s, v, n: BASE[s] * (1 + v) if (p, v) != ("circle", 0.5) else BASE["group2"] * 2)
    L = ledger(Cells(F)).set_index("id")
    assert (L.loc["C1", "wins"], L.loc["C1", "ties"], L.loc["C1", "compared"]) == (16, 2, 18), L.loc["C1"]
    assert L.loc["C3", "compared"] == 3 * 18 and L.loc["C1", "verdict"] == "tie"
