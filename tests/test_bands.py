"""The per-cell tie band (analysis/band.py, analysis/errors.py) on inputs with known answers: a comparison is a
tie exactly when the difference is within the two cells' step errors, floors and K_SD standard deviations
of the paired seed differences; derived values carry their errors; the measured rows are the differences a
fake simulator plants; and a perturbation of one strategy's cells leaves every comparison between the other
two as it was."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from replication.analysis import band as B
from replication.analysis import claim_functions as cf
from replication.analysis import errors
from replication.analysis.band import K_SD, Band, Measured, cmp, errors_of, mean, seed_sd
from replication.analysis.claims import CLAIMS, measured_table
from replication.paper import cells

INF = math.inf


def test_a_difference_beyond_the_step_errors_is_decided_inside_them_a_tie():
    a, b = Measured(1.0, step=0.01), Measured(1.03, step=0.015)
    assert cmp(a, b) == -1 and cmp(b, a) == 1  # 0.03 > 0.025
    assert cmp(a, Measured(1.02, step=0.015)) == 0  # 0.02 <= 0.025
    assert cmp(Measured(1.0, floor=0.01), Measured(1.015, floor=0.01)) == 0
    assert cmp(Measured(1.0, floor=0.01), Measured(1.025, floor=0.01)) == -1
    assert cmp(Measured(INF), Measured(INF)) == 0  # two runs that never settle
    assert cmp(Measured(1.0), Measured(INF)) == -1 and cmp(Measured(INF, step=INF), Measured(1.0)) == 0


def test_paired_seeds_decide_what_a_common_spread_would_tie():
    """Both cells move together over the seeds (sd 0.1 each) but keep their difference 0.05: paired, the
    difference has sd 0 and is decided; unpaired (the bound sd_a + sd_b) it is a tie."""
    common = (0.0, 0.1, -0.1, 0.2, -0.2, 0.05, -0.05, 0.0)
    a = Measured(1.0, seeds=tuple(1.0 + c for c in common))
    b = Measured(1.05, seeds=tuple(1.05 + c for c in common))
    assert cmp(a, b) == -1
    sd = seed_sd(a.seeds)
    assert cmp(Measured(1.0, spread=sd), Measured(1.05, spread=sd)) == 0
    # independent seeds: the difference's own sd decides
    noisy = Measured(1.05, seeds=tuple(1.05 - c for c in common))
    d = noisy - a
    assert d.sd() == pytest.approx(2 * sd, rel=1e-12)
    assert cmp(a, noisy) == (0 if 0.05 <= K_SD * d.sd() else -1) == 0


def test_seeds_not_run_are_skipped_and_a_diverged_seed_unbounds_the_cell():
    half = (1.0, 1.1, 0.9, 1.0, math.nan, math.nan, math.nan, math.nan)
    assert seed_sd(half, 1.0) == pytest.approx(0.0816496580927726, rel=1e-12)
    assert seed_sd((1.0, 1.0, INF, 1.0), 1.0) == INF
    # a cell lower at seed 0 but never settling on one seed: no decision
    a = Measured(1.0, seeds=(1.0, 1.0, INF, 1.0))
    b = Measured(2.0, seeds=(2.0, 2.0, 2.0, 2.0))
    assert cmp(a, b) == 0 and cmp(b, a) == 0
    # the infinite seed on the side the comparison already goes: decided
    assert cmp(Measured(3.0, seeds=(3.0, 3.0, INF, 3.0)), b) == 1


def test_ratios_and_means_carry_their_errors():
    r = Measured(1.0, step=0.01) / Measured(2.0, step=0.04)
    assert r.x == 0.5 and r.step == pytest.approx(0.5 * (0.01 + 0.02), rel=1e-12)  # relative errors add
    g = 1 - r
    assert g.x == 0.5 and g.step == r.step
    m = mean([Measured(1.0, step=0.1, seeds=(1.0, 2.0)), Measured(3.0, step=0.3, seeds=(3.0, 6.0))])
    assert m.x == 2.0 and m.step == pytest.approx(0.2) and m.seeds == (2.0, 4.0)
    u = Band(rel=0.005).value(2.0)
    assert u.floor == pytest.approx(0.01) and Band(dt=0.01).value(3.0, time=True).floor == 0.01


def test_uniform_band_comparisons_as_before():
    band = Band(rel=0.005, dt=0.01)
    v = band.value
    assert cmp(v(1.0), v(1.009)) == 0 and cmp(v(1.0), v(1.011)) == -1 and cmp(v(1.011), v(1.0)) == 1
    u = Band(abs_=0.01).value
    assert cmp(u(0.10), u(0.119)) == 0 and cmp(u(0.10), u(0.121)) == -1
    t = lambda x: v(x, time=True)  # noqa: E731  a settling time carries dt, not rel
    assert cmp(t(1.0), t(1.015)) == 0 and cmp(t(1.0), t(1.025)) == -1


def _fake_features(planted):
    """A features_of stand-in: each run's features from its step and seed (planted(step, seed, speed))."""

    def features_of(params, label=""):
        return [{"RMS_xy": planted(p.sim.step, p.seed, p.speed), "t_pos": 1.0} for p in params]

    return features_of


def test_measure_records_the_planted_step_error_and_seeds(monkeypatch):
    from replication.engine.params import RunParams

    h = RunParams().sim.step
    planted = lambda step, seed, speed: speed * (1 + 0.01 * (step / h)) + 0.001 * seed  # noqa: E731
    monkeypatch.setattr(errors, "features_of", _fake_features(planted))
    p = RunParams()
    runs = [(("circle", "proposed", 0.5, False), p)]
    E = errors.measure(runs, "test", seeds=(0, 1, 2))
    row = E[E.feature == "RMS_xy"].iloc[0]
    x, ref = planted(h, 0, p.speed), planted(h / B.REFINEMENT, 0, p.speed)
    assert row.value == x and row.ref == ref and row.step_err == pytest.approx(abs(x - ref), rel=1e-12)
    assert [row.s0, row.s1, row.s2] == [planted(h, s, p.speed) for s in (0, 1, 2)]
    assert all(math.isnan(row[f"s{s}"]) for s in B.SEEDS[3:])
    step, floor, seeds, _ = errors_of(E)[runs[0][0]]["t_pos"]
    assert step == 0 and floor == p.sim.record_dt  # a settling time carries one record interval


def _table(value=lambda p, s, v, n: {"proposed": 1.0, "group1": 1.2, "group2": 1.5}[s] * (1 + v)):
    rows = [
        {
            "trajectory": p,
            "strategy": s,
            "speed": v,
            "neso": n,
            "RMS_xy": value(p, s, v, n),
            "RMS_theta": value(p, s, v, n),
        }
        for p, s, v, n in cells()
    ]
    return pd.DataFrame(rows)


def _errors(F, seed_scale=lambda s: 0.001):
    """Error rows for table F: step error 0.1 % and seeds x (1 + seed_scale(strategy) z_s), z_s fixed."""
    z = (0.0, 1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 0.0)
    rows = []
    for r in F.itertuples(index=False):
        for f in ("RMS_xy", "RMS_theta"):
            x = getattr(r, f)
            rows.append(
                {"trajectory": r.trajectory, "strategy": r.strategy, "speed": r.speed, "neso": r.neso, "feature": f}
                | {"value": x, "ref": x, "step_err": 1e-3 * x, "record_dt": 0.01}
                | {c: x * (1 + seed_scale(r.strategy) * zi) for c, zi in zip(B.SEED_COLS, z)}
            )
    return pd.DataFrame(rows)


def test_perturbing_one_strategy_leaves_every_comparison_between_the_other_two(monkeypatch):
    """Every comparison the claims make, logged: with Group 2's seed spread raised 1000-fold (a reading that
    changes only its runs), each comparison between Group 1 and the proposed law comes out the same."""
    F = _table()
    log: list = []

    def logging_cmp(a, b):
        c = B.cmp(a, b)
        log.append((a.x, b.x, c))
        return c

    monkeypatch.setattr(cf, "cmp", logging_cmp)
    g2 = {x for x in F[F.strategy == "group2"][["RMS_xy", "RMS_theta"]].to_numpy().ravel()}

    def comparisons(E):
        log.clear()
        T = measured_table(F, E)
        for c in CLAIMS:
            try:
                c.evaluate(T)
            except KeyError:  # a claim needing a feature this table lacks
                pass
        return sorted((a, b, c) for a, b, c in log if a not in g2 and b not in g2)

    calm = comparisons(_errors(F))
    wild = comparisons(_errors(F, lambda s: 1.0 if s == "group2" else 0.001))
    assert calm and calm == wild
    # and the perturbation does reach Group 2's comparisons (the test can fail)
    log.clear()
    T = measured_table(F, _errors(F, lambda s: 1.0 if s == "group2" else 0.001))
    assert cmp(T("RMS_xy", "circle", "group2", 0.5, False), T("RMS_xy", "circle", "group1", 0.5, False)) == 0


def test_a_band_measured_on_other_runs_is_refused():
    F = _table()
    E = _errors(F)
    E.loc[0, "value"] *= 1.01
    with pytest.raises(SystemExit, match="was not measured on these runs"):
        measured_table(F, E, "results/band.csv")
