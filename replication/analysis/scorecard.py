"""The scorecard: every row of the ledger with its verdict on our default reading, across the readings that
change it, on the paper's own Tables 3-8 (as printed and without the cells D-TABLES suspects), under the
digital profile, and the status REPORT.md gives it.  Reads result files only.

    python -m replication scorecard [--out results/scorecard.csv]

The scorecard is the exploration's verdict on the core's ledger: it reads the ledger (results/claims.csv,
results/theory.json) and adds what the readings, the digital profile and the studies say; nothing of it
feeds the ledger.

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

import pandas as pd

from ..outputs import write_text
from .claims import CLAIMS, NOT_IN_TABLES, STUDY_CLAIMS, THEORY_CLAIMS
from .readings import FACTORS, deciding

NAMED = ("literal", "best_fit")  # the named readings whose verdicts the scorecard shows beside the default's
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


def _row(cid, text, default, across, paper="-", clean="-", digital="-", deciders=(), named=None, plausible=None):
    """A scorecard row; ``deciders`` the deciding choices, the one that moves the verdict most first (written
    joined, and the first alone: REPORT reads it, no string is split again); ``named`` {reading: verdict} for
    the named readings of the search, ``plausible`` the verdicts in the readings that fit the paper as well as
    the best fit (results/readings.csv plausible)."""
    judged = [v for v in across if v not in UNJUDGED]
    pl = [v for v in (plausible or []) if v not in UNJUDGED]
    return {
        "id": cid,
        "claim": text,
        "default": default,
        "readings_holds": sum(v == "holds" for v in judged),
        "readings_judged": len(judged),
        "readings_searched": len(across),
        **{f"in_{n}": (named or {}).get(n, "-") for n in NAMED},
        "plausible_holds": sum(v == "holds" for v in pl),
        "plausible_judged": len(pl),
        "paper": paper,
        "paper_clean": clean,
        "digital": digital,
        "status": classify(across, paper),
        "deciding": ", ".join(deciders),
        "deciding_top": deciders[0] if deciders else "",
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
        across, deciders = [verdict], []
        if f"{c.id}_readings" in theory:
            T = pd.DataFrame(theory[f"{c.id}_readings"])
            across = list(T.verdict)
            deciders = [f"{n} ({100 * d:+.0f} pt)" for n, d in deciding(T, _factors(T), "verdict")]
        rows.append(_row(c.id, c.text, verdict, across, deciders=deciders))
    named = {n: R[R.named.str.split().apply(lambda x, n=n: n in x)] for n in NAMED}
    for c in CLAIMS:
        r = L.loc[c.id]
        dec = [f"{n} ({100 * d:+.0f} pt)" for n, d in deciding(R, FACTORS, c.id)[:3]]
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
                {n: g[c.id].iloc[0] for n, g in named.items() if len(g)},
                list(R.loc[R.plausible == 1, c.id]),
            )
        )
    for c in STUDY_CLAIMS:
        f = root / "ablations" / f"{c.judged_by}_claim.json"
        if not f.exists():
            continue
        s = json.loads(f.read_text())
        across = [r["verdict"] for r in s.get("readings", [])] or [s["verdict"]]
        deciders = []
        if s.get("readings"):
            held = sorted({f"{r['reaching']}/{r['exponents']}" for r in s["readings"] if r["verdict"] == "holds"})
            deciders = [f"holds with {held[0]}", *held[1:]] if held else []
        rows.append(_row(c.id, c.text, s["verdict"], across, deciders=deciders))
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
    for r in S.itertuples():
        print(f"{r.id:5s} {r.default:6s} {r.readings_holds:>4}/{r.readings_judged:<4} paper {r.paper:18s} {r.status}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
