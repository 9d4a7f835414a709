"""The scorecard's status of a claim and the accuracy split, on inputs whose answer is known."""

from __future__ import annotations

import pandas as pd
import pytest

from replication.analysis.band import Band
from replication.analysis.cells import cells_of
from replication.analysis.claims import SPLIT, accuracy
from replication.analysis.scorecard import STATUSES, classify
from replication.paper import STRATEGIES, cells

REPLICATED, NOT_REPLICATED, DEPENDS, UNSUPPORTED = STATUSES


@pytest.mark.parametrize(
    "verdicts, paper, want",
    [
        (["holds"] * 5, "holds", REPLICATED),
        (["holds", "holds", "n/a"], "not in the tables", REPLICATED),  # a diverged reading is not counted
        (["fails", "tie", "fails"], "-", NOT_REPLICATED),  # ties are not support
        (["holds", "fails", "tie"], "holds", DEPENDS),
        (["holds"] * 3, "fails", UNSUPPORTED),  # the paper's own tables fail it: whatever ours say
        (["holds"] * 3, "tie", UNSUPPORTED),
        (["n/a", "n/a"], "-", "n/a"),
    ],
)
def test_classify(verdicts, paper, want):
    assert classify(verdicts, paper) == want, (verdicts, paper)


def _features(value):
    rows = []
    for p, s, v, n in cells():
        f = {m: value(part, s) for part, ms in SPLIT.items() for m in ms}
        rows.append({"trajectory": p, "strategy": s, "speed": v, "neso": n, **f})
    return pd.DataFrame(rows)


def test_accuracy_split_counts_each_part_of_the_run_separately():
    """The proposed law lowest over the whole run, Group 1 after convergence, all three tied in the window."""
    lowest = {"whole run": "proposed", "after convergence": "group1"}

    def value(part, s):
        return 1.0 if part == "inside the window" else (0.5 if s == lowest[part] else 1.0 + STRATEGIES.index(s))

    A = accuracy(cells_of(_features(value), Band(rel=0.01))).set_index(["part", "strategy"])
    n = len(cells()) // len(STRATEGIES) * 2
    assert A.loc[("whole run", "proposed"), "lowest"] == n and A.loc[("whole run", "group1"), "lowest"] == 0
    assert A.loc[("after convergence", "group1"), "lowest"] == n
    assert A.loc[("after convergence", "proposed"), "lowest"] == 0
    assert (A.loc["inside the window"].tied == n).all() and (A.loc["inside the window"].lowest == 0).all()
    assert A.loc[("whole run", "proposed"), "median_position"] == 0.5
