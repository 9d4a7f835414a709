"""The claims ledger of REPORT.md, verified: every claim is recomputed from fresh simulations of the 54
table runs (default configuration) and must give the verdict the ledger states (claims.EXPECTED).
A claim of the paper that fails is asserted to fail, with our numbers in the message."""

from __future__ import annotations

import pytest

from replication.batch import run_many
from replication.claims import CLAIMS, EXPECTED, feature_table
from replication.compose import cell_key, compose_all, table_overrides


@pytest.fixture(scope="module")
def features():
    cfgs = compose_all(table_overrides())
    return feature_table({cell_key(c): r for c, r in zip(cfgs, run_many(cfgs))})


def test_every_claim_has_a_stated_verdict():
    ids = [c.id for c in CLAIMS]
    assert len(set(ids)) == len(ids) and set(EXPECTED) == set(ids)


@pytest.mark.parametrize("claim", CLAIMS, ids=[c.id for c in CLAIMS])
def test_claim(features, claim):
    ok, evidence = claim.evaluate(features)
    verdict = "n/a" if ok is None else ("holds" if ok else "fails")
    assert verdict == EXPECTED[claim.id], f"{claim.id} ({claim.text}): now {verdict}; {evidence}"
