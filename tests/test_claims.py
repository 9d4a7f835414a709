"""The claims ledger of REPORT.md, verified: every claim is recomputed from fresh simulations of the 54
table runs (default configuration) and must give the verdict the ledger states (claims.EXPECTED).
A claim of the paper that fails is asserted to fail, with our numbers in the message."""
from __future__ import annotations

import pytest

from replication.batch import compose_all, run_many, table_overrides
from replication.claims import CLAIMS, EXPECTED, feature_table
from replication.sensitivity import key


@pytest.fixture(scope="module")
def features():
    sets = table_overrides()
    results = run_many(compose_all(sets))
    return feature_table({key(o): r for o, r in zip(sets, results)})


def test_every_claim_has_a_stated_verdict():
    assert set(EXPECTED) == {c.id for c in CLAIMS}


@pytest.mark.parametrize("claim", CLAIMS, ids=[c.id for c in CLAIMS])
def test_claim(features, claim):
    ok, evidence = claim.evaluate(features)
    verdict = "n/a" if ok is None else ("holds" if ok else "fails")
    assert verdict == EXPECTED[claim.id], f"{claim.id} ({claim.text}): now {verdict}; {evidence}"
