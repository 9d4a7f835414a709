"""Assemble REPORT.md from its hand-written source and the generated pieces (`make report`).

    python -m replication report [--src report/REPORT.src.md] [--out REPORT.md]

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

import numpy as np
import pandas as pd

from ..analysis.band import PAPER_BAND
from ..analysis.claims import CLAIMS, EXPECTED, NOT_IN_TABLES, STUDY_CLAIMS, THEORY_CLAIMS
from ..analysis.readings import DECIDES, FACTORS, MATCH_RATIO, common, deciding, flipped, ranked, status
from ..layout import studies, study_title
from ..outputs import write_text
from ..paper import FIGURES, PATH_LABEL, STRATEGIES, STRATEGY_LABEL, TABLES, figure_stem
from ..paper import N_CELL_METRICS as N
from .captions import CAPTIONS

# the strategies as the report's prose names them (the proposed law is the paper's "This Paper")
SHORT = {s: ("proposed" if s == "proposed" else STRATEGY_LABEL[s].split(" (")[0]) for s in STRATEGIES}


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
            f"**Figure {n}.** {CAPTIONS[kind].format(n=PATH_LABEL[traj])}. "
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
    for c in THEORY_CLAIMS:
        verdict, ev = theory[c.id]
        lines.append(f"| {c.id} | {c.source} | {c.text} | **{verdict}** | {cell(ev)} | - | `{c.test}` |")
    for r in L.itertuples():
        flag = "" if r.verdict == EXPECTED[r.id][0] else " (differs from the ledger's expected verdict!)"
        paper = "-" if r.paper_verdict == NOT_IN_TABLES else f"{r.paper_verdict}: {cell(r.paper_evidence)}"
        if r.paper_verdict == "fails":
            paper = "**not supported by the paper's own tables**: " + paper
        lines.append(
            f"| {r.id} | {r.source} | {r.claim} | **{r.verdict}**{flag} | {cell(r.evidence)} | {paper} | `{r.test}` |"
        )
    for c, r in study_claims():
        row = [c.id, c.source, c.text, f"**{r['verdict']}**", cell(r["evidence"]), "-", f"`{c.test}`"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def study_claims() -> list[tuple]:
    """(ledger row, its verdict and evidence) of every claim judged on a study (the study's aggregation
    writes results/ablations/<study>_claim.json)."""
    out = []
    for c in STUDY_CLAIMS:
        f = Path(f"results/ablations/{c.judged_by}_claim.json")
        if f.exists():
            out.append((c, json.loads(f.read_text())))
    return out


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
        lines.append(f"| {dev} | {cell(choice)} | " + " | ".join(cells) + " |")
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
            f"### {title}\n\n`conf/study/{study}.yaml`; `python -m replication simulate -m +study={study} "
            f"hydra/launcher=local`.\n\n{body}"
        )
    return "\n".join(out)


def _readings():
    """The search's readings (results/readings.csv), its factors, and the cells each factor steers."""
    R = pd.read_csv("results/readings.csv", keep_default_na=False)
    return R, FACTORS, pd.read_csv("results/readings_factors.csv", keep_default_na=False)


def band_block() -> str:
    L = pd.read_csv("results/claims.csv", keep_default_na=False)
    return f"Tie band of our runs: {L.band.iloc[0]}. The paper's tables: {PAPER_BAND.describe()}.\n"


def summary_block() -> str:
    R, factors, _ = _readings()
    L = pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id")
    lines = ["| id | claim | status | paper's own tables |", "|---|---|---|---|"]
    for c in CLAIMS:
        r = L.loc[c.id]
        lines.append(
            f"| {c.id} | {c.text} | {cell(status(c.id, R, factors, r.verdict, r.paper_verdict))} | {r.paper_verdict} |"
        )
    theory = json.loads(Path("results/theory.json").read_text())
    others = [(c.id, c.text, theory[c.id][0]) for c in THEORY_CLAIMS]
    others += [(c.id, c.text, r["verdict"]) for c, r in study_claims()]
    for cid, text, verdict in others:
        head = "replicated" if verdict == "holds" else "not replicated"
        lines.append(f"| {cid} | {text} | {head} (default reading; not part of the search) | - |")
    default = R[R.changes == 0].iloc[0]
    lines += [
        "",
        f"Headline count (proposed strategy lowest, of {N} cell-metrics): default reading {default.best}"
        f"{f' (+{default.best_tied} tied)' if default.best_tied else ''}; over the {len(R)} readings of the search "
        f"{R.best.min()} to {R.best.max()} (median {R.best.median():.0f}); winners agree with the paper in "
        f"{default.agree}/{N} by default, {R.agree.min()} to {R.agree.max()} over the search.",
    ]
    return "\n".join(lines) + "\n"


def readings_block() -> str:
    R, factors, F = _readings()
    lines = [
        "| factor | deviation | alternative (default: conf/reading/default.yaml) | cells | strategies | paths |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r.factor} | {r.deviation} | {cell(r.alternative)} | {r.cells} | {r.strategies} | {r.paths} |"
        for r in F.itertuples()
    ]
    top = ranked(R)
    lines += [
        "",
        f"The ten best-agreeing readings (agree: our lowest strategy is the paper's, of {N} cell-metrics; best: the "
        "proposed strategy lowest; med: median |log(ours / paper)| over the 108 cells and per strategy):",
        "",
        "| rank | choices flipped from the defaults | agree | best | med | "
        + " | ".join(f"med {SHORT[s]}" for s in STRATEGIES)
        + " |",
        "|---|---|---|---|---|" + "---|" * len(STRATEGIES),
    ]
    for i, (_, r) in enumerate(top.head(10).iterrows(), 1):
        lines.append(
            f"| {i} | {cell(flipped(r, factors))} | {r.agree}{f' (+{r.agree_tied})' if r.agree_tied else ''} | "
            f"{r.best}{f' (+{r.best_tied})' if r.best_tied else ''} | {r.med_log:.3f} | "
            + " | ".join(f"{r[f'med_log_{s}']:.3f}" for s in STRATEGIES)
            + " |"
        )
    default = R[R.changes == 0].iloc[0]
    tol = float(np.log(MATCH_RATIO))
    both = R[(R.agree == N) & (R.med_log <= tol)]
    closest = R.sort_values("med_log").iloc[0]
    diverged = int((R.C1 == "n/a").sum())
    lines += [
        "",
        f"Default reading: agree {default.agree}/{N}, best {default.best}/{N}, "
        f"median |log ratio| {default.med_log:.3f}. "
        f"Does any reading reproduce both the paper's ranking (all {N} winners) and its magnitudes (median "
        f"|log ratio| <= log {MATCH_RATIO:g} = {tol:.3f})? **{'yes' if len(both) else 'no'}**"
        + (f" ({len(both)} readings)." if len(both) else ": ")
        + (
            ""
            if len(both)
            else f"the most winners any reading matches is {R.agree.max()}/{N}; the closest magnitudes are "
            f"{closest.med_log:.3f} ({cell(flipped(closest, factors))}, agree {closest.agree}/{N})."
        ),
        f"{diverged} of the {len(R)} readings contain a diverged run (their claims are n/a and their cells do not "
        "count as agreements).",
        "",
        "Which choices decide each claim (the change of the share of readings in which the claim holds when one "
        f"choice is flipped, listed from {100 * DECIDES:.0f} percentage points):",
        "",
        "| claim | verdicts over the readings | deciding choices | set alike in every reading where it holds |",
        "|---|---|---|---|",
    ]
    for c in CLAIMS:
        counts = R[c.id].value_counts()
        shown = ", ".join(f"{v} {n}" for v, n in counts.items())
        dec = ", ".join(f"{n} ({100 * d:+.0f} pt)" for n, d in deciding(R, factors, c.id)) or "none"
        lines.append(f"| {c.id} | {shown} | {cell(dec)} | {cell(common(R, factors, c.id))} |")
    return "\n".join(lines) + "\n"


def digital_block() -> str:
    """The ledger of the 54 runs under reading=digital_1khz beside the continuous default's."""
    L = pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id")
    D = pd.read_csv("results/digital_1khz/claims.csv", keep_default_na=False).set_index("id")
    F = pd.read_csv("results/features.csv")
    G = pd.read_csv("results/digital_1khz/features.csv")
    key = ["trajectory", "strategy", "speed", "neso"]
    m = F.merge(G, on=key, suffixes=("", "_d"))
    lines = [
        "| id | claim | continuous (default) | digital: 1 kHz, Qbot 2 sensing, +-12 V, 1 ms lag | evidence (digital) |",
        "|---|---|---|---|---|",
    ]
    for c in CLAIMS:
        changed = " (changed)" if D.loc[c.id, "verdict"] != L.loc[c.id, "verdict"] else ""
        lines.append(
            f"| {c.id} | {c.text} | {L.loc[c.id, 'verdict']} | **{D.loc[c.id, 'verdict']}**{changed} | "
            f"{cell(D.loc[c.id, 'evidence'])} |"
        )
    ratio = ", ".join(
        f"{s} {np.median(g.RMS_xy_d / g.RMS_xy):.2f} (range {(g.RMS_xy_d / g.RMS_xy).min():.2f}-"
        f"{(g.RMS_xy_d / g.RMS_xy).max():.2f})"
        for s, g in m.groupby("strategy", sort=False)
    )
    links = ", ".join(f"[Table {n}](tables/digital_1khz/table{n}.md)" for n in sorted(TABLES.values()))
    lines += ["", f"RMS_xy digital / continuous over the 18 runs of each strategy, median: {ratio}. Tables: {links}."]
    return "\n".join(lines) + "\n"


BLOCKS = {
    "digital": digital_block,
    "band": band_block,
    "summary": summary_block,
    "readings": readings_block,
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
