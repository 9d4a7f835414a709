"""Assemble REPORT.md from its hand-written source and the generated pieces (`make report`).

    python -m replication.report [--src report/REPORT.src.md] [--out REPORT.md]

The prose lives in report/REPORT.src.md and is never overwritten; each line of the form
``<!-- generated: NAME -->`` is replaced by the block NAME built here from files made by earlier Make
rules (tables/, figures/, results/claims.csv, results/theory.*, results/sensitivity.csv,
results/convergence.csv).  Nothing here simulates.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import pandas as pd

from .catalog import FIGURE_KINDS, FIGURES, PATH_LABEL, TABLES, figure_stem, studies, study_title
from .claims import CLAIMS, EXPECTED, NOT_IN_TABLES
from .outputs import write_text

THEORY_CLAIMS = [
    (
        "T2",
        "Theorem 1, step 1",
        "zeta converges to 0 before T2 from any initial error",
        "tests/test_kinematic_theory.py::test_zeta_settles_before_T2",
    ),
    (
        "T1",
        "Theorem 1, step 2",
        "on zeta = 0, e_x and e_theta converge to 0 before T1",
        "tests/test_kinematic_theory.py::test_paper_claim_ex_etheta_zero_within_T1_after_zeta (strict xfail)",
    ),
    (
        "T3",
        "Theorem 2",
        "S reaches the sliding surface (boundary layer) before T3",
        "tests/test_sliding_mode_theory.py::test_S_reaches_layer_before_T3_proof_placement",
    ),
    ("NESO", "Section 3.2.1", "the NESO error system is Hurwitz and has a Lyapunov function", "tests/test_observer.py"),
]


def cell(text: str) -> str:
    """Text safe inside a Markdown table cell."""
    return str(text).replace("|", "\\|")


def tables_block() -> str:
    return "\n".join(Path(f"tables/table{n}.md").read_text() for n in sorted(TABLES.values()))


def figures_block() -> str:
    out = []
    for n in sorted(FIGURES):
        traj, kind = FIGURES[n]
        out.append(
            f"**Figure {n}.** {FIGURE_KINDS[kind].format(n=PATH_LABEL[traj])}. "
            f"([PDF](figures/{figure_stem(n)}.pdf))\n\n![Figure {n}](figures/{figure_stem(n)}.png)\n"
        )
    return "\n".join(out)


def ledger_block() -> str:
    L = pd.read_csv("results/claims.csv", keep_default_na=False)
    theory = json.loads(Path("results/theory.json").read_text())
    lines = [
        "| id | source | claim | verdict | evidence (our numbers) | the paper's own Tables 3-8 | test |",
        "|---|---|---|---|---|---|---|",
    ]
    for tid, src, text, test in THEORY_CLAIMS:
        verdict, ev = theory[tid]
        lines.append(f"| {tid} | {src} | {text} | **{verdict}** | {cell(ev)} | - | `{test}` |")
    for r in L.itertuples():
        flag = "" if r.verdict == EXPECTED[r.id][0] else " (differs from the ledger's expected verdict!)"
        paper = "-" if r.paper_verdict == NOT_IN_TABLES else f"{r.paper_verdict}: {cell(r.paper_evidence)}"
        if r.paper_verdict == "fails":
            paper = "**not supported by the paper's own tables**: " + paper
        lines.append(
            f"| {r.id} | {r.source} | {r.claim} | **{r.verdict}**{flag} | {cell(r.evidence)} | {paper} | `{r.test}` |"
        )
    return "\n".join(lines) + "\n"


def _score(evidence: str) -> str:
    m = re.search(r"\d+/\d+", str(evidence))
    return f" {m.group(0)}" if m else ""


def sensitivity_block() -> str:
    S = pd.read_csv("results/sensitivity.csv", keep_default_na=False)
    ids = [c.id for c in CLAIMS]
    lines = ["| deviation | choice | " + " | ".join(ids) + " |", "|---|---|" + "---|" * len(ids)]
    for (dev, choice), g in S.groupby(["deviation", "choice"], sort=False):
        g = g.set_index("claim")
        cells = []
        for i in ids:
            v = g.loc[i, "verdict"]
            base = S[(S.choice == "defaults") & (S.claim == i)].verdict.iloc[0]
            mark = "**" if (v != base and choice != "defaults") else ""
            cells.append(f"{mark}{v}{_score(g.loc[i, 'evidence']) if i in ('C1', 'C2') else ''}{mark}")
        lines.append(f"| {dev} | {choice} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def convergence_block() -> str:
    df = pd.read_csv("results/convergence.csv")
    steps = sorted(df.step.unique(), reverse=True)
    lines = ["| h [s] | h/2 [s] | worst relative RMS change | run |", "|---|---|---|---|"]
    for a, b in zip(steps[:-1], steps[1:]):
        d = df[df.step == a].set_index("run")
        worst = d[["rel_change_RMS_xy", "rel_change_RMS_theta"]].max(axis=1)
        diverged = df[df.step.isin([a, b]) & df.diverged].run.tolist()
        if diverged:
            lines.append(f"| {a:g} | {b:g} | diverged | {', '.join(sorted(set(diverged)))} |")
        else:
            lines.append(f"| {a:g} | {b:g} | {100 * worst.max():.3f} % | {worst.idxmax()} |")
    return "\n".join(lines) + "\n"


def ablations_block() -> str:
    out = []
    for study in studies():
        title = study_title(study)
        md = Path(f"results/ablations/{study}.md")
        body = md.read_text() if md.exists() else "Not run in this build: `make ablations`.\n"
        out.append(
            f"### {title}\n\n`conf/study/{study}.yaml`; `python -m replication.simulate -m +study={study} "
            f"hydra/launcher=local`.\n\n{body}"
        )
    return "\n".join(out)


BLOCKS = {
    "ablations": ablations_block,
    "tables": tables_block,
    "figures": figures_block,
    "ledger": ledger_block,
    "sensitivity": sensitivity_block,
    "theory": lambda: Path("results/theory.md").read_text(),
    "convergence": convergence_block,
}


def build(src: str) -> str:
    out = []
    for line in Path(src).read_text().splitlines():
        m = re.fullmatch(r"<!-- generated: (\w+) -->", line.strip())
        out.append(BLOCKS[m.group(1)]().rstrip() if m else line)
    return (
        "<!-- Generated by `make report` from report/REPORT.src.md; edit that file, not this one. -->\n"
        + "\n".join(out)
        + "\n"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--src", default="report/REPORT.src.md")
    ap.add_argument("--out", default="REPORT.md")
    a = ap.parse_args(argv)
    write_text(a.out, build(a.src))
    return 0


if __name__ == "__main__":
    sys.exit(main())
