"""The scorecard: every row of the ledger with its verdict on our default reading, across the readings that
change it, on the paper's own Tables 3-8 (as printed and without the cells D-TABLES suspects), under the
digital profile, and the status REPORT.md gives it.  Reads result files only.

    python -m replication scorecard [--out results/scorecard.csv]    # + results/accuracy.csv

The accuracy split (``accuracy``, results/accuracy.csv): for each strategy, in how many of the cell-metrics
(path x speed x NESO x {position, heading}) it alone is lowest (and tied for lowest) on the whole-run RMS, the
RMS after its own convergence outside the disturbance window, and the RMS inside the window (features.py),
each within its family's band, with the median of its values.

Across the readings: C1-C18 over the readings of the search (results/readings.csv; a reading with a
diverged run is n/a and not counted), T3 over the placements, exponents and floors of theory.t3_readings
(results/theory.json), C16 over the placements and exponents of the edot_floor study; the other rows are
judged on the default reading only (the search's factors do not enter them).

Status (``classify``), in this order:
    not supported by the paper's own tables   the same claim function does not hold on Tables 3-8 as printed
    replicated                                 holds in every reading judged
    not replicated                             holds in none
    depends on reading                         holds in some; the deciding choices are named (readings.deciding)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from ..outputs import write_text
from ..paper import STRATEGIES
from .band import BAND_CSV, cmp, load_errors
from .claim_functions import Cells
from .claims import CLAIMS, NOT_IN_TABLES, STUDY_CLAIMS, THEORY_CLAIMS, measured_table
from .readings import FACTORS, deciding

STATUSES = ("replicated", "not replicated", "depends on reading", "not supported by the paper's own tables")
UNJUDGED = ("n/a", NOT_IN_TABLES, "", "-")


def classify(verdicts: list[str], paper: str) -> str:
    """The status of a claim from its verdicts over the readings judged (n/a dropped) and its verdict on the
    paper's own tables (NOT_IN_TABLES or "-" when the tables cannot judge it)."""
    if paper in ("fails", "tie"):
        return STATUSES[3]
    judged = [v for v in verdicts if v not in UNJUDGED]
    if not judged:
        return "n/a"
    if all(v == "holds" for v in judged):
        return STATUSES[0]
    if not any(v == "holds" for v in judged):
        return STATUSES[1]
    return STATUSES[2]


def _row(cid, text, default, across, paper="-", clean="-", digital="-", deciders="") -> dict:
    judged = [v for v in across if v not in UNJUDGED]
    return {
        "id": cid,
        "claim": text,
        "default": default,
        "readings_holds": sum(v == "holds" for v in judged),
        "readings_judged": len(judged),
        "readings_searched": len(across),
        "paper": paper,
        "paper_clean": clean,
        "digital": digital,
        "status": classify(across, paper),
        "deciding": deciders,
    }


def scorecard(root: str | Path = "results") -> pd.DataFrame:
    root = Path(root)
    L = pd.read_csv(root / "claims.csv", keep_default_na=False).set_index("id")
    R = pd.read_csv(root / "readings.csv", keep_default_na=False)
    digital = root / "digital_1khz" / "claims.csv"
    D = pd.read_csv(digital, keep_default_na=False).set_index("id") if digital.exists() else None
    theory = json.loads((root / "theory.json").read_text())
    rows = []
    for c in THEORY_CLAIMS:
        verdict = theory[c.id][0]
        across, deciders = [verdict], ""
        if f"{c.id}_readings" in theory:
            T = pd.DataFrame(theory[f"{c.id}_readings"])
            across = list(T.verdict)
            deciders = ", ".join(f"{n} ({100 * d:+.0f} pt)" for n, d in deciding(T, _factors(T), "verdict"))
        rows.append(_row(c.id, c.text, verdict, across, deciders=deciders))
    for c in CLAIMS:
        r = L.loc[c.id]
        dec = ", ".join(f"{n} ({100 * d:+.0f} pt)" for n, d in deciding(R, FACTORS, c.id)[:3])
        clean = r.get("paper_verdict_clean", "") or "-"
        rows.append(
            _row(
                c.id,
                c.text,
                r.verdict,
                list(R[c.id]),
                r.paper_verdict,
                clean,
                D.loc[c.id, "verdict"] if D is not None and c.id in D.index else "-",
                dec,
            )
        )
    for c in STUDY_CLAIMS:
        f = root / "ablations" / f"{c.judged_by}_claim.json"
        if not f.exists():
            continue
        s = json.loads(f.read_text())
        across = [r["verdict"] for r in s.get("readings", [])] or [s["verdict"]]
        deciders = ""
        if s.get("readings"):
            held = sorted({f"{r['reaching']}/{r['exponents']}" for r in s["readings"] if r["verdict"] == "holds"})
            deciders = "holds with " + ", ".join(held) if held else ""
        rows.append(_row(c.id, c.text, s["verdict"], across, deciders=deciders))
    return pd.DataFrame(rows)


SPLIT = {
    "whole run": ("RMS_xy", "RMS_theta"),
    "after convergence": ("steady_xy", "steady_theta"),
    "inside the window": ("win_err", "win_theta"),
}


def accuracy(T: Cells) -> pd.DataFrame:
    """One row per strategy and part of the run (SPLIT): cell-metrics where it alone is lowest, tied for
    lowest, judged, and the median of its position [m] and heading [rad] values (T carries each value's
    measured errors)."""
    rows = []
    for part, values in SPLIT.items():
        for s in STRATEGIES:
            wins = ties = n = 0
            mine = {m: [] for m in values}
            for p, v, ne in T.cells():
                for m in values:
                    x = {c: T(m, p, c, v, ne) for c in STRATEGIES}
                    if any(np.isnan(y.x) for y in x.values()):
                        continue
                    others = min((y for c, y in x.items() if c != s), key=float)
                    c = cmp(x[s], others)
                    n, wins, ties = n + 1, wins + (c < 0), ties + (c == 0)
                    mine[m].append(x[s].x)
            rows.append(
                {"part": part, "strategy": s, "lowest": wins, "tied": ties, "judged": n}
                | {
                    f"median_{what}": float(np.median(mine[m])) if mine[m] else np.nan
                    for what, m in zip(("position", "heading"), values)
                }
            )
    return pd.DataFrame(rows)


def _factors(T: pd.DataFrame):
    """The factor columns of a table of readings (0/1 columns named as the search's factors)."""
    return [f for f in FACTORS if f.name in T]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/scorecard.csv")
    a = ap.parse_args(argv)
    S = scorecard()
    write_text(a.out, S.to_csv(index=False))
    A = accuracy(measured_table(pd.read_csv("results/features.csv"), load_errors(BAND_CSV), BAND_CSV))
    write_text(Path(a.out).with_name("accuracy.csv"), A.to_csv(index=False, float_format="%.6g"))
    for r in S.itertuples():
        print(f"{r.id:5s} {r.default:6s} {r.readings_holds:>4}/{r.readings_judged:<4} paper {r.paper:18s} {r.status}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
