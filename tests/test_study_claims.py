"""Ledger rows judged on a study, on inputs whose answer is known: C16 (the floor of |de| in the reaching
terms) per reading of the placement and the exponents."""

from __future__ import annotations

import pandas as pd
import pytest

from replication.analysis.studies.edot_floor import GROWS, STEP_DEPENDS, singular

FLOORS = [1e-5, 1e-4, 1e-3, 1e-2]
STEPS = [1e-3, 2.5e-4]


def _peaks(coarse, fine):
    idx = pd.MultiIndex.from_tuples([("proof", "table2", h) for h in STEPS])
    return pd.DataFrame([coarse, fine], index=idx, columns=FLOORS)


@pytest.mark.parametrize(
    "coarse, fine, want",
    [
        ([10.0, 10.0, 10.0, 10.0], [10.0] * 4, False),  # flat in the floor and the step: bounded
        ([10.0 * GROWS * 1.01, 10.5, 10.2, 10.0], [10.0 * GROWS * 1.01] * 4, True),  # grows as the floor shrinks
        ([10.0 * GROWS * 0.99, 10.5, 10.2, 10.0], [10.0 * GROWS * 0.99] * 4, False),  # just below the threshold
        ([10.0, 10.0, 10.0, 10.0], [10.0 * (1 - 1.1 * STEP_DEPENDS)] + [10.0] * 3, True),  # moves with the step
        ([float("nan"), 13.0, 10.0, 10.0], [12.0, 13.0, 10.0, 10.0], True),  # smallest accepted floor: 1e-4
    ],
)
def test_c16_per_reading(coarse, fine, want):
    got = singular(_peaks(coarse, fine), "proof", "table2", STEPS)
    assert got == want, f"peak |u| {coarse} (h = {STEPS[0]}), {fine} (h = {STEPS[1]}): singular {got}, want {want}"
