"""REPORT.md's bottom line, recomputed from the small result tables committed beside it (results/*.csv,
results/theory.json: what a reader can check without rebuilding) by code independent of the report's:
every number the paragraph states is found again here from the tables, and the paragraph itself is what the
report's generator writes from those files."""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
NEEDED = ["scorecard.csv", "readings.csv", "accuracy.csv", "claims.csv", "features.csv", "band.csv", "theory.json"]


@pytest.fixture(scope="module")
def bottom() -> str:
    missing = [f for f in NEEDED if not (RESULTS / f).exists()]
    assert not missing, f"committed result tables missing: {missing} (make report writes them)"
    text = (ROOT / "REPORT.md").read_text()
    m = re.search(r"<!-- begin generated: bottom_line -->\n(.*?)\n<!-- end generated: bottom_line -->", text, re.S)
    assert m, "REPORT.md has no bottom line block"
    return m.group(1)


def _has(text: str, number: str) -> None:
    assert number in text, f"the bottom line lacks {number!r}: {text}"


def test_the_bottom_line_is_what_the_committed_tables_give(bottom, monkeypatch):
    from replication.reporting import answer

    monkeypatch.chdir(ROOT)
    assert answer.bottom_line_block().strip() == bottom.strip()


def test_the_offset_recomputed_from_tables_3_to_8(bottom):
    """The signed offset from tables/all.csv (ours and the paper's value per cell), not from the search."""
    T = pd.read_csv(ROOT / "tables" / "all.csv")
    ratio = T.ours / T.paper
    med = float(np.exp(np.median(np.log(ratio))))
    _has(bottom, f"median ours/paper {med:.2f}")
    _has(bottom, f"typically {100 * (1 - med):.0f} % below")
    _has(bottom, f"{100 * (ratio < 1).mean():.0f} % of the 108 cells below")
    _has(bottom, f"{100 * ((ratio >= 0.8) & (ratio <= 1.2)).mean():.0f} % within 0.8-1.2")
    for s, g in T.groupby("strategy"):
        assert f"{float(np.exp(np.median(np.log(g.ours / g.paper)))):.2f}" in bottom, s


def test_the_statuses_recomputed_from_the_verdicts(bottom):
    """Each claim's status from its verdicts across the readings and on the paper's tables (the rule of
    REPORT.md's answer, written again here), counted."""
    S = pd.read_csv(RESULTS / "scorecard.csv", keep_default_na=False)
    R = pd.read_csv(RESULTS / "readings.csv", keep_default_na=False)
    status = {}
    for r in S.itertuples():
        if r.id in R:  # the search's claims: from every reading's verdict
            judged = [v for v in R[r.id] if v != "n/a"]
            holds, n = sum(v == "holds" for v in judged), len(judged)
        else:  # the theory's and the studies' claims: their own readings' counts
            holds, n = int(r.readings_holds), int(r.readings_judged)
        if r.paper in ("fails", "tie"):
            status[r.id] = "not supported"
        elif n and holds == n:
            status[r.id] = "replicated"
        elif n and holds == 0:
            status[r.id] = "not replicated"
        else:
            status[r.id] = "depends"
    n = Counter(status.values())
    _has(
        bottom,
        f"Of the paper's {len(S)} claims in our ledger, {n['replicated']} replicate, {n['not replicated']} do not",
    )
    _has(
        bottom, f"{n['not supported']} are not supported by its own Tables 3-8 and {n['depends']} depend on the reading"
    )


def test_what_holds_in_every_reading_recomputed(bottom):
    theory = json.loads((RESULTS / "theory.json").read_text())
    worst = max(theory["T1_starts"], key=lambda r: r["at_T1"])
    _has(bottom, f"max(|e_x|, |e_theta|) is {worst['at_T1']:.3g} at t_zeta + T1")
    _has(bottom, f"only {worst['after_zeta']:.1f} s after zeta = 0")
    printed = next(r for r in theory["T2_readings"] if r["vc_printed"])
    _has(bottom, f"from {printed['late']} of {printed['cases']} starts")
    R = pd.read_csv(RESULTS / "readings.csv", keep_default_na=False)
    judged = R[R.C1 != "n/a"]
    ratio = judged.steady_xy_ratio.astype(float)
    _has(bottom, f"a median {ratio.min():.1f}-{ratio.max():.1f} times it")
    larger = int((ratio > 1).sum())
    _has(bottom, "in every reading" if larger == len(judged) else f"in {larger} of the {len(judged)} readings")
    # and the ratio is what features.csv gives at the defaults: recomputed from the runs' features
    F = pd.read_csv(RESULTS / "features.csv")
    w = F.pivot_table(index=["trajectory", "speed", "neso"], columns="strategy", values="steady_xy")
    r0 = float(np.median(w.proposed / w[["group1", "group2"]].min(axis=1)))
    assert math.isclose(r0, float(R.loc[R.changes == 0, "steady_xy_ratio"].iloc[0]), rel_tol=1e-5)
    _has(bottom, f"defaults {r0:.1f})")
