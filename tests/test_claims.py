"""The claims ledger of REPORT.md, verified: every claim is recomputed from fresh simulations of the 54
table runs (default configuration) within a tie band measured here the way errors.py measures it for
REPORT.md (the step error against a reference step, here h/4 instead of h/8; the seed spread over SEEDS
seeds instead of the Monte Carlo study's 30), and must give the verdict the ledger states (claims.EXPECTED,
with its reason).  A claim of the paper that fails is asserted to fail, with our numbers in the message."""

from __future__ import annotations

import pandas as pd
import pytest

from replication.analysis.band import band_from
from replication.analysis.claims import CLAIMS, EXPECTED, judge
from replication.analysis.errors import KEY, seed_spread, step_error
from replication.analysis.features import feature_frame, features
from replication.engine.params import SimParams
from replication.running.batch import run_many
from replication.running.compose import cell_key, compose_all, table_overrides

pytestmark = pytest.mark.slow  # 54 runs x (1 + 1/2 + 1/4 step ladder, 2 more seeds): make test-all (CI)

SEEDS = (1, 2)


def _rows(extra, **tags):
    cfgs = compose_all(table_overrides(extra))
    return [dict(zip(KEY, cell_key(c)), **tags, **features(r)) for c, r in zip(cfgs, run_many(cfgs))]


@pytest.fixture(scope="module")
def ledger_inputs():
    sim = SimParams()
    base = _rows([], step=sim.step, seed=0)
    ladder = base + [r for k in (1, 2) for r in _rows([f"sim.step={sim.step / 2**k!r}"], step=sim.step / 2**k)]
    seeds = base + [r for s in SEEDS for r in _rows([f"seed={s}"], seed=s)]
    band = band_from(
        step_error(pd.DataFrame(ladder), sim.step), seed_spread(pd.DataFrame(seeds)), sim.record_dt, "test"
    )
    F = feature_frame([(tuple(r[k] for k in KEY), {k: v for k, v in r.items() if k not in KEY}) for r in base])
    return F, band


def test_every_claim_has_a_stated_verdict_and_reason():
    ids = [c.id for c in CLAIMS]
    assert len(set(ids)) == len(ids) and set(EXPECTED) == set(ids)
    assert all(v in ("holds", "fails", "tie", "n/a") and len(why) > 20 for v, why in EXPECTED.values())


def test_the_band_is_measured_not_zero(ledger_inputs):
    _, band = ledger_inputs
    assert 1e-4 < band.rel < 0.02 and band.dt > 0, band


@pytest.mark.parametrize("claim", CLAIMS, ids=[c.id for c in CLAIMS])
def test_claim(ledger_inputs, claim):
    features, band = ledger_inputs
    verdict, evidence = judge(claim, features, band)
    want, why = EXPECTED[claim.id]
    assert verdict == want, f"{claim.id} ({claim.text}): now {verdict}, stated {want} because {why}; {evidence}"
