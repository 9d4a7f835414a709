"""The reading search (replication.readings): which runs each choice steers, the distinct-run bookkeeping,
the scores on inputs with known answers, and the generated best-fit profile."""

from __future__ import annotations

import pandas as pd
import pytest
import yaml

from replication.analysis.band import PAPER_BAND
from replication.analysis.features import paper_features
from replication.analysis.readings import FACTORS, NAMES, best_fit_yaml, score
from replication.analysis.search import distinct_runs, steering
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
}


@pytest.fixture(scope="module")
def steer():
    sets = table_overrides()
    return [cell_key(c) for c in compose_all(sets)], steering(sets)


@pytest.mark.parametrize("factor", NAMES)
def test_each_choice_steers_exactly_the_runs_that_use_it(steer, factor):
    keys, st = steer
    i = NAMES.index(factor)
    strategy, path = EXPECTED_SCOPE[factor]
    want = {k for k in keys if (strategy is None or k[1] == strategy) and (path is None or k[0] == path)}
    got = {k for k, s in zip(keys, st) if i in s}
    assert got == want, f"{factor}: steers {len(got)} cells, expected {len(want)}: {sorted(got ^ want)[:4]}"


def test_distinct_runs_are_every_subset_of_each_cells_steering_factors(steer):
    assert len(distinct_runs(None, [(0, 2), (1,), ()])) == 4 + 2 + 1
    _, st = steer
    assert len(distinct_runs(None, st)) == sum(2 ** len(s) for s in st) == 3024


def test_score_of_the_papers_own_table_against_itself():
    """Ours = the paper: every cell-metric with a unique paper winner agrees, |log ratio| = 0, and the
    proposed-best count is the paper's (34 of 36 proposed, by the ledger's reading of Tables 3-8)."""
    P = paper_features()
    F = P.assign(**{c: float("nan") for c in ("t_pos", "t_vel", "overshoot", "win_err", "pre_err")})
    r = score(F, P, PAPER_BAND)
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
    r = score(F, P, PAPER_BAND)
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
