"""The claims ledger of REPORT.md, verified: every claim is recomputed from fresh simulations of the 54
table runs (default configuration), each value carrying errors measured here the way errors.py measures
them for REPORT.md (the step error against a reference step, here h/4 instead of h/8; the spread over seeds
0-2 instead of band.SEEDS), and must give the verdict the ledger states (claims.EXPECTED, with its reason).
A claim of the paper that fails is asserted to fail, with our numbers in the message."""

from __future__ import annotations

import math

import pytest

from replication.analysis import errors
from replication.analysis.claims import CLAIMS, EXPECTED, judge, measured_table
from replication.analysis.features import feature_frame, features
from replication.engine.result import SimResult
from replication.running.batch import simulate_many

pytestmark = pytest.mark.slow  # 54 runs x (1 + the h/4 run + 2 more seeds): make test-all (CI)


def _simulate(params, label=""):
    """The features of each run, simulated here (no run store)."""
    res = simulate_many(params, [str(i) for i in range(len(params))], 2, keep_going=True)
    return [features(r) if isinstance(r, SimResult) else {"RMS_xy": math.nan, "RMS_theta": math.nan} for r in res]


@pytest.fixture(scope="module")
def table():
    cells = errors.reading_cells()
    E = errors.measure(cells, "test", seeds=(0, 1, 2), refinement=4, simulate=_simulate)
    F = feature_frame(list(zip([k for k, _ in cells], _simulate([p for _, p in cells]))))
    return measured_table(F, E), E


def test_every_claim_has_a_stated_verdict_and_reason():
    ids = [c.id for c in CLAIMS]
    assert len(set(ids)) == len(ids) and set(EXPECTED) == set(ids)
    assert all(v in ("holds", "fails", "tie", "n/a") and len(why) > 20 for v, why in EXPECTED.values())


def test_the_band_is_measured_not_zero(table):
    _, E = table
    rms = E[E.feature == "RMS_xy"]
    assert (rms.step_err > 0).any() and (rms[["s1", "s2"]].to_numpy() != rms[["s0"]].to_numpy()).any()


@pytest.mark.parametrize("claim", CLAIMS, ids=[c.id for c in CLAIMS])
def test_claim(table, claim):
    T, _ = table
    verdict, evidence = judge(claim, T)
    want, why = EXPECTED[claim.id]
    assert verdict == want, f"{claim.id} ({claim.text}): now {verdict}, stated {want} because {why}; {evidence}"
