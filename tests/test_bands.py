"""The tie bands are measured, not assumed: the step part is the largest difference between the default step
and h/8 over the cells (errors.step_error), the convergence order is measured from the ladder, the seed part
is twice the largest relative sd over seeds; on a synthetic ladder with a known order and on the 54 table
cells, the band covers every cell's measured step error."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from replication.analysis.band import FAMILIES, Band, band_from
from replication.analysis.errors import KEY, REFINEMENT, seed_spread, step_error

COLS = [c for fam in FAMILIES.values() for c in fam]


def _ladder(order: float, h: float = 1e-3, cells: int = 4) -> pd.DataFrame:
    """F(h) = 1 + c_k (h / h0)^order per cell k and value, at h0, h0/2, ..., h0/8 (c_k = 0.01 k: relative
    errors of about 1 %, far above round-off for every order)."""
    rows = []
    for k in range(cells):
        for j in range(4):
            s = h / 2**j
            rows.append(
                {
                    "trajectory": "circle",
                    "strategy": "proposed",
                    "speed": 0.1 * (k + 1),
                    "neso": True,
                    "step": s,
                    **{c: 1.0 + 0.01 * (k + 1) * (s / h) ** order for c in COLS},
                }
            )
    return pd.DataFrame(rows)


@pytest.mark.parametrize("order", [1.0, 1.4, 2.0, 4.0])
def test_step_error_is_the_measured_difference_from_h_over_8(order):
    h = 1e-3
    out = step_error(_ladder(order, h), h)
    k = 4  # the largest relative difference is the cell with the largest coefficient
    fine = 0.01 * k * REFINEMENT**-order
    want = (0.01 * k - fine) / (1 + fine)
    for fam in FAMILIES:
        assert out[fam]["step_err"] == pytest.approx(want, rel=1e-9), (order, fam)
        assert out[fam]["order"] == pytest.approx(order, abs=1e-6), (order, fam)
        assert out[fam]["step_cells"] == 4
        assert out[fam]["step_cell"] == "circle proposed 0.4 m/s NESO on", (order, fam)


def test_seed_spread_is_twice_the_largest_relative_sd():
    rng = np.random.default_rng(1)
    rows = []
    for cell, sd in enumerate((0.001, 0.02, 0.005)):
        for seed, z in enumerate(rng.standard_normal(50)):
            rows.append(
                {
                    "trajectory": "eight",
                    "strategy": "group1",
                    "speed": cell,
                    "neso": False,
                    "seed": seed,
                    **{c: 2.0 * (1 + sd * z) for c in COLS},
                }
            )
    out = seed_spread(pd.DataFrame(rows))
    for fam in FAMILIES:
        spread, seeds, where = out[fam]
        assert seeds == 50 and 2 * 0.02 * 0.75 < spread < 2 * 0.02 * 1.25, (fam, spread)
        assert where == "eight group1 1 m/s NESO off", (fam, where)  # the cell whose sd is 0.02


def test_band_carries_each_familys_error():
    step = {"RMS": {"step_err": 0.004}, "steady": {"step_err": 0.01}, "window": {"step_err": 0.02}}
    seed = {"RMS": (0.001, 30), "steady": (0.002, 30), "window": (0.003, 30)}
    b = band_from(step, seed, 0.01, "test")
    assert isinstance(b, Band) and b.rel == pytest.approx(0.005) and b.dt == 0.01
    assert b.of("steady_xy").rel == pytest.approx(0.012) and b.of("win_theta").rel == pytest.approx(0.023)
    assert b.of("RMS_xy").rel == b.rel and b.of("t_pos").rel == b.rel
    assert b.cmp(1.0, 1.009) == 0 and b.cmp(1.0, 1.011) == -1  # 0.5 % each: a tie within 1 %


@pytest.mark.slow
def test_the_measured_band_covers_every_table_cells_step_error():
    """The 54 table cells at h, h/2, h/4, h/8 (from the run store): the band's step part is at least
    |F(h) - F(h/8)| / F(h/8) for every cell and value of every family."""
    from replication.analysis.store import features_of
    from replication.engine.params import RunParams, SimParams
    from replication.running.compose import cell_key, compose_all, table_overrides

    h = SimParams().step
    rows = []
    for j in range(4):
        cfgs = compose_all(table_overrides([f"sim.step={h / 2**j!r}"]))
        feats = features_of([RunParams.from_cfg(c) for c in cfgs], label="test bands")
        rows += [{**dict(zip(KEY, cell_key(c))), "step": h / 2**j, **f} for c, f in zip(cfgs, feats)]
    ladder = pd.DataFrame(rows)
    out = step_error(ladder, h)
    at = {s: g.set_index(KEY) for s, g in ladder.groupby("step")}
    fine, base = at[min(at)], at[max(at)]
    for fam, cols in FAMILIES.items():
        rel = ((base[list(cols)] - fine[list(cols)]).abs() / fine[list(cols)].abs()).to_numpy()
        uncovered = int((rel > out[fam]["step_err"] * (1 + 1e-12)).sum())
        assert out[fam]["step_cells"] == 54 and uncovered == 0, (fam, out[fam], np.nanmax(rel))


def test_a_seed_is_one_field_of_the_runs_parameters():
    """errors.steered_seed_runs replaces RunParams.seed instead of composing ``seed=<s>``: the same
    parameters, for every table cell and a reading fragment on top."""
    import dataclasses

    from replication.engine.params import RunParams
    from replication.running.compose import compose_all, table_overrides

    for extra in ([], ["+window=seconds"]):
        plain = [RunParams.from_cfg(c) for c in compose_all(table_overrides(extra))]
        seeded = [RunParams.from_cfg(c) for c in compose_all(table_overrides([*extra, "seed=3"]))]
        for p, q in zip(plain, seeded):
            assert dataclasses.replace(p, seed=3) == q, f"{extra}: seed=3 changes more than RunParams.seed"
