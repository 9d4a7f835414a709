"""The claims ledger of REPORT.md, verified: every claim is recomputed from fresh simulations of the 54
table runs (default configuration) within a tie band measured here the way claims.measured_band measures
it for REPORT.md (the step error from the same runs at h/2, the seed spread over SEEDS seeds instead of the
Monte Carlo study's 30), and must give the verdict the ledger states (claims.EXPECTED, with its reason).
A claim of the paper that fails is asserted to fail, with our numbers in the message."""

from __future__ import annotations

import pandas as pd
import pytest

from replication.analysis.band import measured_band
from replication.analysis.claims import CLAIMS, EXPECTED, judge
from replication.analysis.features import feature_table
from replication.engine.params import SimParams
from replication.running.batch import run_many
from replication.running.compose import cell_key, compose_all, table_overrides

SEEDS = (1, 2)


def _rms(extra):
    cfgs = compose_all(table_overrides(extra))
    return cfgs, run_many(cfgs)


@pytest.fixture(scope="module")
def ledger_inputs():
    sim = SimParams()
    cfgs, base = _rms([])
    _, half = _rms([f"sim.step={sim.step / 2!r}"])
    conv = pd.DataFrame(
        {
            "step": sim.step,
            **{
                f"rel_change_{m}": [abs(a.metrics[m] / b.metrics[m] - 1) for a, b in zip(base, half)]
                for m in ("RMS_xy", "RMS_theta")
            },
        }
    )
    mc = []
    for seed, results in [(0, base)] + [(s, _rms([f"seed={s}"])[1]) for s in SEEDS]:
        for c, r in zip(cfgs, results):
            traj, strategy, speed, neso = cell_key(c)
            mc.append(
                {
                    "status": "ok",
                    "seed": seed,
                    "trajectory": traj,
                    "strategy": strategy,
                    "speed": speed,
                    "neso_on": neso,
                    "RMS_xy": r.metrics["RMS_xy"],
                    "RMS_theta": r.metrics["RMS_theta"],
                }
            )
    band = measured_band(conv, pd.DataFrame(mc), sim.step, sim.record_dt)
    return feature_table({cell_key(c): r for c, r in zip(cfgs, base)}), band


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
