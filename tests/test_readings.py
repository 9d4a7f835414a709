"""The reading search (replication.readings): which runs each choice steers, the distinct-run bookkeeping,
the scores on inputs with known answers, and the generated best-fit profile."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest
import yaml

from replication.analysis.band import PAPER_BAND
from replication.analysis.cells import cells_of
from replication.analysis.features import paper_features
from replication.analysis.readings import FACTORS, NAMES, best_fit_yaml, choose, generalises, held_out, score
from replication.analysis.search import combine, distinct_runs, steering
from replication.engine.params import RunParams
from replication.running.compose import cell_key, compose_all, table_overrides

# Derived from the laws, not from the code: what each choice can touch.
EXPECTED_SCOPE = {
    "aitsmc_printed": ("group2", None),
    "adapt_integral": ("group2", None),
    "remark4_pq": ("proposed", None),
    "nonsingular": ("proposed", None),
    "floor_1e-4": ("proposed", None),
    "vc_printed": ("proposed", None),
    "eight_x0_neg": (None, "eight"),
    "eight_peak": (None, "eight"),
    "filter_rest": (None, None),
    "dist_force": (None, None),
    "window_seconds": (None, None),
    "noise_step": (None, None),
    "half_lap": (None, None),
    "rms_sum_world": "post hoc",  # changes how every run is measured, not a run
}


@pytest.fixture(scope="module")
def steer():
    sets = table_overrides()
    base, changes = steering(sets)
    return [cell_key(c) for c in compose_all(sets)], [tuple(sorted(c)) for c in changes], base, changes


@pytest.mark.parametrize("factor", NAMES)
def test_each_choice_steers_exactly_the_runs_that_use_it(steer, factor):
    keys, st, _, _ = steer
    i = NAMES.index(factor)
    scope = EXPECTED_SCOPE[factor]
    strategy, path = (None, None) if scope == "post hoc" else scope
    want = {k for k in keys if (strategy is None or k[1] == strategy) and (path is None or k[0] == path)}
    want = set() if scope == "post hoc" else want
    got = {k for k, s in zip(keys, st) if i in s}
    assert got == want, f"{factor}: steers {len(got)} cells, expected {len(want)}: {sorted(got ^ want)[:4]}"


def test_distinct_runs_are_the_designs_projections_on_each_cells_steering_factors(steer):
    """Under a full factorial a cell runs every subset of its steering factors; under the search's half fraction
    half_lap is set by four factors that steer every cell, so no cell runs more than its other factors ask
    (12096 runs, as the full factorial of the other twelve)."""
    full = list(itertools.product((0, 1), repeat=len(NAMES)))
    assert len(distinct_runs(None, [(0, 2), (1,), ()], full)) == 4 + 2 + 1
    st = steer[1]
    assert len(distinct_runs(None, st, full)) == sum(2 ** len(s) for s in st)
    h = NAMES.index("half_lap")
    assert all(h in s for s in st)
    assert len(distinct_runs(None, st)) == sum(2 ** (len(s) - 1) for s in st) == 12096


def test_the_design_is_a_resolution_five_half_fraction_with_the_defaults_and_the_literal_reading():
    from replication.analysis.readings import GENERATORS, aliases, defining_words, design, resolution

    D = np.array(design())
    assert D.shape == (2 ** (len(NAMES) - len(GENERATORS)), len(NAMES)) and len({tuple(r) for r in D}) == len(D)
    assert tuple(D[0]) == (0,) * len(NAMES)
    for g, of in GENERATORS.items():
        assert (D[:, NAMES.index(g)] == D[:, [NAMES.index(n) for n in of]].sum(axis=1) % 2).all()
    assert resolution() == 5 and [len(w) for w in defining_words()] == [5]
    # resolution V: no main effect or two-factor interaction is aliased with another of either
    effects = [frozenset([a]) for a in NAMES] + [frozenset(p) for p in itertools.combinations(NAMES, 2)]
    for e in effects:
        assert all(len(a) >= 3 for a in aliases(e)), (e, aliases(e))
    # each column balanced, each pair of columns a full 2^2 (the main effects orthogonal)
    assert (D.mean(axis=0) == 0.5).all()
    for i, j in itertools.combinations(range(len(NAMES)), 2):
        assert len({(a, b) for a, b in D[:, [i, j]]}) == 4
    literal = [int(n in ("aitsmc_printed", "vc_printed")) for n in NAMES]
    assert any((r == literal).all() for r in D)


def test_combined_parameters_are_the_composed_ones(steer):
    """The search puts each flipped factor's changed fields into the cell's parameters instead of composing
    every combination through Hydra: for every cell, all its steering factors at once and every second
    subset of them, the two agree."""
    keys, st, base, changes = steer
    sets, want = [], []
    for k, (o, s) in enumerate(zip(table_overrides(), st)):
        for sub in distinct_runs(None, [s])[:: max(1, 2 ** len(s) // 4)] + [(0, s)]:
            sets.append(o + [x for j in sub[1] for x in FACTORS[j].overrides])
            want.append((k, sub[1]))
    composed = [RunParams.from_cfg(c) for c in compose_all(sets)]
    for (k, sub), p in zip(want, composed):
        got = combine(base[k], [changes[k][j] for j in sub])
        assert got == p, f"{keys[k]} with {[NAMES[j] for j in sub]}: combined parameters differ from composed"


def test_combining_two_changes_of_one_field_is_refused(steer):
    _, st, base, changes = steer
    k = next(i for i, s in enumerate(st) if s)
    d = changes[k][st[k][0]]
    with pytest.raises(ValueError, match="two factors"):
        combine(base[k], [d, d])


def test_score_of_the_papers_own_table_against_itself():
    """Ours = the paper: every cell-metric with a unique paper winner agrees, |log ratio| = 0, and the
    proposed-best count is the paper's (34 of 36 proposed, by the ledger's reading of Tables 3-8)."""
    P = paper_features()
    F = P.assign(**{c: float("nan") for c in ("t_pos", "t_vel", "overshoot", "win_err", "pre_err")})
    r = score(cells_of(F, PAPER_BAND), cells_of(P, PAPER_BAND))
    assert r["agree"] + r["agree_tied"] == 36 and r["med_log"] == 0.0, r
    assert r["best"] == 34, r


def test_score_counts_disagreement():
    """Swap the proposed and Group 2 values everywhere: no cell where the paper's winner is the proposed
    law can agree, and the median |log ratio| is that of the swap."""
    P = paper_features()
    F = P.copy()
    for m in ("RMS_xy", "RMS_theta"):
        a, b = F.strategy == "proposed", F.strategy == "group2"
        F.loc[a, m], F.loc[b, m] = P.loc[b, m].to_numpy(), P.loc[a, m].to_numpy()
    r = score(cells_of(F, PAPER_BAND), cells_of(P, PAPER_BAND))
    assert r["best"] == 0 and r["agree"] <= 36 - 34, r
    assert r["med_log_group1"] == 0.0 and r["med_log_proposed"] > 0.1, r


@pytest.mark.parametrize("factor", FACTORS, ids=NAMES)
def test_best_fit_profile_sets_what_the_factor_sets(factor):
    row = pd.Series({**{n: int(n == factor.name) for n in NAMES}, "agree": 30, "med_log": 0.2})
    doc = yaml.safe_load(best_fit_yaml(row))
    assert doc["defaults"][0] == "default" and doc["defaults"][-1] == "_self_"
    for o in factor.overrides:
        key, value = o.split("=", 1)
        if key.startswith("+"):
            assert {"/" + key[1:]: value} in doc["defaults"], (o, doc["defaults"])
        else:
            assert str(doc[key.removeprefix("reading.")]) == value, (o, doc)


def test_the_best_fit_rule_weighs_magnitudes_not_proposed_wins():
    """Three readings: A agrees on 30 winners with huge magnitude errors, B on 29 with 3 ties (could reach 32)
    and small errors, C on 31 with no ties.  Candidates: a + t >= max a = 31: B (32) and C (31); among them the
    smallest median |log|: B, although C agrees more and A is the defaults."""
    agree = np.zeros((3, 36))
    agree[0, :30] = 1
    agree[1, :29], agree[1, 29:32] = 1, 0.5
    agree[2, :31] = 1
    logs = np.stack([np.full(108, 2.0), np.full(108, 0.1), np.full(108, 0.5)])
    pick = choose(agree, logs, np.array([0, 2, 1]), log_tie=0.005)
    assert pick.pop("tied_readings").tolist() == [1] and pick == {"chosen": 1, "candidates": 2, "tied": 1}, pick
    # a tie on magnitude is broken by the fewest changes from the defaults
    logs[2] = 0.1 + 1e-3
    pick = choose(agree, logs, np.array([0, 2, 1]), log_tie=0.005)
    assert pick.pop("tied_readings").tolist() == [1, 2] and pick == {"chosen": 2, "candidates": 2, "tied": 2}


def test_held_out_scores_and_whether_the_choice_generalises():
    """Reading 1 fits the circle and eight much better, reading 2 the square: chosen without the square,
    reading 1 is scored on the square where it is worse than the defaults: it does not generalise."""
    from replication.analysis.readings import CELL_METRICS, CELLS

    agree = np.ones((3, 36))
    logs = np.full((3, 108), 0.3)
    sq = np.array([c[0] == "square" for c in CELLS])
    logs[1, ~sq], logs[1, sq] = 0.05, 0.6
    logs[2, sq] = 0.05
    cv = held_out(agree, logs, np.array([0, 1, 1]), 0.005)
    assert len(cv) == 5 and set(cv.test) >= {"circle", "eight", "square", "RMS_xy", "RMS_theta"}, cv
    fold = cv[cv.test == "square"].iloc[0]
    assert fold.chosen == 1 and fold.chosen_log == pytest.approx(0.6) and fold.default_log == pytest.approx(0.3)
    assert fold.test_cell_metrics == sum(c[0] == "square" for c in CELL_METRICS) == 12
    assert not generalises(cv)
    better = cv.assign(chosen_log=0.01)
    assert generalises(better)


def test_the_fit_cannot_hide_one_strategy():
    """Reading 1 fits two strategies perfectly and misses the third by a factor e (|log| 1): its pooled median
    |log ratio| (0) beats reading 2's (0.3 everywhere), but its worst strategy's (1) does not: the rule picks 2."""
    from replication.analysis.readings import CELLS, fit

    agree = np.ones((3, 36))
    logs = np.full((3, 108), 0.5)
    g2 = np.array([c[1] == "group2" for c in CELLS])
    logs[1] = np.where(g2, -1.0, 0.0)
    logs[2] = 0.3
    assert np.median(np.abs(logs[1])) < np.median(np.abs(logs[2]))
    assert fit(logs).tolist() == [0.5, 1.0, pytest.approx(0.3)]
    assert choose(agree, logs, np.array([0, 1, 1]), log_tie=0.005)["chosen"] == 2


def test_a_post_hoc_factor_reads_what_the_run_so_configured_measures():
    """rms_sum_world reads the feature RMS_xy_sum_world of the defaults' run in RMS_xy's place: exactly the
    RMS_xy of the same run configured with rms.position = sum_world (the dynamics are the same)."""
    from replication.analysis.features import features
    from replication.running.batch import run_many

    o = ["trajectory=circle", "controller=proposed", "speed_level=1", "sim.laps=0.2"]
    a, b = run_many(compose_all([o, [*o, "reading.rms_position=sum_world"]]))
    assert features(a)["RMS_xy_sum_world"] == b.metrics["RMS_xy"] != a.metrics["RMS_xy"]
    (f,) = [f for f in FACTORS if f.post_hoc]
    assert f.post_hoc == (("RMS_xy", "RMS_xy_sum_world"),) and f.overrides == ("reading.rms_position=sum_world",)
