"""The committed Tables 3-8 are what the code computes: a sample of table cells (every path and strategy,
NESO off and on) is simulated afresh and compared with tables/all.csv (the "ours" column, printed to six
significant digits).  Any change of the numerics must come with the tables that make all writes."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from replication.paper import PATHS, STRATEGIES, speeds
from replication.running.batch import run_many
from replication.running.compose import cell_key, compose_all, table_overrides

ALL = Path(__file__).resolve().parent.parent / "tables" / "all.csv"
PRINTED = 1e-5  # relative: %.6g keeps six significant digits


def _sample():
    """One speed per path, rotating through the speed levels, every strategy, NESO off and on."""
    picks = {p: speeds(p)[i % len(speeds(p))] for i, p in enumerate(PATHS)}
    return [o for o, c in zip(table_overrides(), compose_all(table_overrides())) if c.speed == picks[cell_key(c)[0]]]


def test_sample_covers_every_path_and_strategy():
    keys = {cell_key(c)[:2] for c in compose_all(_sample())}
    assert keys == {(p, s) for p in PATHS for s in STRATEGIES}, keys


@pytest.fixture(scope="module")
def fresh():
    cfgs = compose_all(_sample())
    return {cell_key(c): r for c, r in zip(cfgs, run_many(cfgs))}


def test_fresh_runs_reproduce_the_committed_tables(fresh):
    T = pd.read_csv(ALL)
    bad = []
    for (traj, strategy, speed, neso), res in fresh.items():
        rows = T[(T.trajectory == traj) & (T.strategy == strategy) & (T.speed == speed) & (T.neso == neso)]
        for r in rows.itertuples():
            got = res.metrics[r.metric]
            if abs(got / r.ours - 1) > PRINTED:
                bad.append((traj, strategy, speed, neso, r.metric, r.ours, got))
    assert len(fresh) == 2 * len(PATHS) * len(STRATEGIES) and not bad, f"(cell, metric, committed, fresh): {bad}"
