"""The generated blocks of REPORT.md's body and appendices, each a function of result files (report.py
assembles them; answer.py holds the opening's).  Nothing here simulates."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..analysis.claims import CLAIMS, EXPECTED, NOT_IN_TABLES, STUDY_CLAIMS, THEORY_CLAIMS
from ..analysis.readings import DECIDES, FACTORS, MATCH_RATIO, common, deciding, flipped, ranked
from ..engine.result import load_cell
from ..layout import studies, study_title
from ..paper import FIGURES, STRATEGIES, TABLES, figure_stem
from ..paper import N_CELL_METRICS as N
from ..paper import cells as table_cells
from .captions import caption, measurements
from .numerics import K_SD, SHORT, _cell_of, _relative_errors, pct

DEVIATIONS = Path("report/deviations.csv")  # the hand-written deviations (REPORT.md section 3)
FAILED_TABLE = "\n| failed job |"  # where a study's summary lists its failed jobs (moved to the appendix)


def cell(text: str) -> str:
    """Text safe inside a Markdown table cell."""
    return str(text).replace("|", "\\|")


def tables_block() -> str:
    return "\n".join(Path(f"tables/table{n}.md").read_text() for n in sorted(TABLES.values()))


def figures_block() -> str:
    """Appendix F: each figure, its caption and the table of the measurements the caption draws on."""
    return "\n".join(
        f"**Figure {n}.** {caption(n)}. ([PDF](figures/{figure_stem(n)}.pdf))\n\n"
        f"![Figure {n}](figures/{figure_stem(n)}.png)\n\n"
        f"| Figure {n}: measured | value |\n|---|---|\n"
        + "".join(f"| {cell(q)} | {cell(v)} |\n" for q, v in measurements(n))
        for n in sorted(FIGURES)
    )


def _scorecard() -> pd.DataFrame:
    return pd.read_csv("results/scorecard.csv", keep_default_na=False).set_index("id")


def ledger_block() -> str:
    """The compact ledger: one row per claim, its verdicts and status; the evidence is appendix A's."""
    S, L = _scorecard(), pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id")
    lines = [
        "| id | claim | ours (default) | stricter reading | literal | best fit | readings where it holds "
        "| plausible readings | paper's tables (without suspect cells) | status |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in (*THEORY_CLAIMS, *CLAIMS, *STUDY_CLAIMS):
        if c.id not in S.index:
            continue
        r = S.loc[c.id]
        strict = L.loc[c.id, "strict_verdict"] if c.id in L.index and L.loc[c.id, "strict_verdict"] else "-"
        flag = "" if c.id not in EXPECTED or r.default == EXPECTED[c.id][0] else " (not the expected verdict!)"
        across = f"{r.readings_holds}/{r.readings_judged}" if r.readings_judged > 1 else "one reading judged"
        plausible = f"{r.plausible_holds}/{r.plausible_judged}" if r.plausible_judged else "-"
        paper = "-" if r.paper in ("-", NOT_IN_TABLES) else r.paper
        if r.paper_clean not in ("", "-"):
            paper += f" ({r.paper_clean})"
        top = r.deciding_top  # the choice that moves it most (all of them: section 9)
        status = r.status + (f": {top}" if r.status == "depends on reading" and top else "")
        row = [c.id, c.text, f"**{r.default}**{flag}", strict, r.in_literal, r.in_best_fit, across]
        row += [plausible, paper, cell(status)]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def evidence_block() -> str:
    """Appendix A: every claim's evidence, our numbers and the paper's tables'."""
    L = pd.read_csv("results/claims.csv", keep_default_na=False)
    theory = json.loads(Path("results/theory.json").read_text())
    lines = [
        "| id | source | evidence (our numbers, default reading) | the paper's own Tables 3-8 | test |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {c.id} | {c.source} | {cell(theory[c.id][1])} | - | `{c.test}` |" for c in THEORY_CLAIMS]
    for r in L.itertuples():
        ev = cell(r.evidence) + (f" Stricter reading: {cell(r.strict_evidence)}" if r.strict_verdict else "")
        paper = "-" if r.paper_verdict == NOT_IN_TABLES else f"{r.paper_verdict}: {cell(r.paper_evidence)}"
        if getattr(r, "paper_verdict_clean", ""):
            paper += (
                f"; without the {r.suspect_rows} suspect rows: {r.paper_verdict_clean}: {cell(r.paper_evidence_clean)}"
            )
        lines.append(f"| {r.id} | {r.source} | {ev} | {paper} | `{r.test}` |")
    for c in STUDY_CLAIMS:
        f = Path(f"results/ablations/{c.judged_by}_claim.json")
        if f.exists():
            lines.append(f"| {c.id} | {c.source} | {cell(json.loads(f.read_text())['evidence'])} | - | `{c.test}` |")
    return "\n".join(lines) + "\n"


def _score(r) -> str:
    """ " wins/compared" of a ledger row (its counts fields), or nothing."""
    return f" {int(float(r.wins))}/{int(float(r.compared))}" if str(r.compared) not in ("", "nan", "None") else ""


def sensitivity_block() -> str:
    """Appendix B: the one-at-a-time table behind the sensitivity map."""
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
            cells.append(f"{mark}{v}{_score(g.loc[i]) if i in ('C1', 'C2') else ''}{mark}")
        lines.append(f"| {dev} | {cell(choice)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _variants() -> tuple[pd.DataFrame, pd.DataFrame]:
    S = pd.read_csv("results/sensitivity.csv", keep_default_na=False)
    V = pd.read_csv("results/sensitivity_features.csv")
    return S, V


def _effect(S: pd.DataFrame, V: pd.DataFrame, choice: str, full: bool = True) -> str:
    """A variant's measured effect: the verdicts it changes (``full``: which, else how many) and the proposed
    law's RMS_xy against the defaults' (median and range of the ratio over its 18 runs)."""
    key = ["trajectory", "strategy", "speed", "neso"]
    base = S[S.choice == "defaults"].set_index("claim").verdict
    mine = S[S.choice == choice].set_index("claim").verdict
    changed = [f"{c} {base[c]} -> {v}" for c, v in mine.items() if v != base[c]]
    d = V[V.choice == "defaults"].set_index(key).RMS_xy
    v = V[V.choice == choice].set_index(key).RMS_xy
    r = (v / d).xs("proposed", level="strategy").dropna()
    rms = f"proposed RMS_xy x{r.median():.3g} ({r.min():.3g}-{r.max():.3g})" if len(r) else "runs diverged"
    n_div = int(v.isna().sum())
    return (
        f"{choice}: {rms}"
        + (f", {n_div} runs diverged" if n_div else "")
        + (
            ("; verdicts: " + ", ".join(changed) if full else f"; {len(changed)} verdicts change")
            if changed
            else "; no verdict changes"
        )
    )


def _deviation_rows(full: bool = True) -> list[tuple[dict, str]]:
    """(hand-written row of report/deviations.csv, measured effect of the other reading) per deviation."""
    S, V = _variants()
    out = []
    for r in csv.DictReader(DEVIATIONS.open()):
        choices = list(dict.fromkeys(S[S.deviation == r["id"]].choice))
        out.append((r, "<br>".join(cell(_effect(S, V, ch, full)) for ch in choices) or "-"))
    return out


def deviations_block() -> str:
    """Section 3, compact: each deviation's reading and the measured effect of the other (appendix H: in full)."""
    lines = [
        "| id | our reading (config) | measured effect of the other reading (sensitivity study, section 9) |",
        "|---|---|---|",
    ]
    rows = _deviation_rows(full=False)
    lines += [f"| {r['id']} | {cell(r['our reading (config)'])} | {effect} |" for r, effect in rows]
    return "\n".join(lines) + "\n"


def deviations_full_block() -> str:
    """Appendix H: the hand-written deviations (report/deviations.csv) with the measured effect."""
    rows = _deviation_rows()
    head = [*rows[0][0].keys(), "measured effect of the other reading (sensitivity study, section 9)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cell(v) for v in r.values()) + f" | {effect} |" for r, effect in rows]
    return "\n".join(lines) + "\n"


def disturbance_block() -> str:
    """Section 5: the 54 runs under each reading of the disturbance (D-DIST variants of the sensitivity
    study): proposed lowest (of the cell-metrics), NESO lowering RMS (of the comparisons), diverged runs."""
    S, V = _variants()
    lines = [
        "| reading | proposed lowest (of the cell-metrics) | NESO lowers RMS (comparisons) | diverged runs |",
        "|---|---|---|---|",
    ]
    for ch in ["defaults", *dict.fromkeys(S[S.deviation == "D-DIST"].choice)]:
        g = S[S.choice == ch].set_index("claim")
        f = V[V.choice == ch]
        div = int(f.RMS_xy.isna().sum())
        neso = _score(g.loc["C3"]).strip() or "-"
        shown = ", ".join(
            _score(g.loc[c]).strip()
            + (f" ({int(float(g.loc[c, 'ties']))} tied)" if _score(g.loc[c]) and float(g.loc[c, "ties"]) else "")
            for c in ("C1", "C2")
        )
        lines.append(f"| {cell(ch)} | {shown} (without, with NESO) | {neso} | {div} |")
    return "\n".join(lines) + "\n"


def _study_parts(study: str) -> tuple[str, str]:
    """(body, failed-job table) of a study's summary."""
    md = Path(f"results/ablations/{study}.md")
    text = md.read_text() if md.exists() else "Not run in this build: `make ablations`.\n"
    body, _, failed = text.partition(FAILED_TABLE)
    return body.rstrip() + "\n", (FAILED_TABLE.lstrip("\n") + failed) if failed else ""


def _jobs_line(study: str) -> str:
    """Jobs (failed) of a study, from its tidy table (results/ablations/<study>.csv: a row per job, status)."""
    f = Path(f"results/ablations/{study}.csv")
    if not f.exists():
        return "-"
    jobs = pd.read_csv(f, usecols=["status"])
    return f"{len(jobs)} ({int((jobs.status != 'ok').sum())} failed)"


def ablations_block() -> str:
    """Section 10, compact: one row per study (appendix I: each study's figure, caption and finding)."""
    lines = ["| study | config | jobs (failed) | figure |", "|---|---|---|---|"]
    for study in studies():
        lines.append(
            f"| {cell(study_title(study))} | `conf/study/{study}.yaml` | {_jobs_line(study)} | "
            f"[PNG](figures/ablations/{study}.png), [PDF](figures/ablations/{study}.pdf) |"
        )
    return "\n".join(lines) + "\n"


def studies_full_block() -> str:
    """Appendix I: every study's summary (figure, caption with its finding), without the failed jobs."""
    out = []
    for study in studies():
        body = _study_parts(study)[0]
        out.append(
            f"### {study_title(study)}\n\n`conf/study/{study}.yaml`; `python -m replication simulate -m +study={study} "
            f"hydra/launcher=local`.\n\n{body}"
        )
    return "\n".join(out)


def failures_block() -> str:
    """Appendix: the failed jobs of every study (the full reasons are rows of results/ablations/<study>.csv)."""
    out = [f"### {study_title(s)}\n\n{failed}" for s in studies() if (failed := _study_parts(s)[1])]
    return "\n".join(out) or "No study job failed.\n"


def _readings():
    R = pd.read_csv("results/readings.csv", keep_default_na=False)
    return R, FACTORS, pd.read_csv("results/readings_factors.csv", keep_default_na=False)


def design_text() -> str:
    """The search's design in words (readings.GENERATORS, its defining relation and resolution)."""
    from ..analysis.readings import GENERATORS, defining_words, design, resolution

    n, p = len(FACTORS), len(GENERATORS)
    if not p:
        return f"a full factorial: all {2**n} readings, every main effect and interaction estimable"
    gens = "; ".join(f"{g} = {' x '.join(of)}" for g, of in GENERATORS.items())
    words = ", ".join(" ".join(sorted(w)) for w in defining_words())
    return (
        f"a regular 2^({n}-{p}) fraction: {len(design())} readings, {gens} (defining relation I = {words}), "
        f"resolution {resolution()}: every main effect and two-factor interaction is estimable, each two-factor "
        f"interaction aliased with a three-factor interaction (its product with the word) and each main effect "
        f"with a four-factor one"
    )


def factors_block() -> str:
    """Section 9: the design, the factors of the search and the cells each steers."""
    _, _, F = _readings()
    lines = [
        f"The design: {design_text()}.",
        "",
        "| factor | deviation | alternative (default: conf/reading/default.yaml) | cells | how | strategies | paths |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r.factor} | {r.deviation} | {cell(r.alternative)} | {r.cells} | {r.how} | {r.strategies} | {r.paths} |"
        for r in F.itertuples()
    ]
    return "\n".join(lines) + "\n"


def readings_block() -> str:
    """Appendix C: the top of the rule's ranking and which choices decide each claim."""
    R, factors, _ = _readings()
    lines = [
        f"The first ten readings in the rule's order (agree: our lowest strategy is the paper's, of {N} cell-metrics; "
        "best: the proposed strategy lowest; fit: the worst strategy's median |log(ours / paper)|, the rule's "
        "score; med: the median over the 108 cells and per strategy):",
        "",
        "| rank | choices flipped from the defaults | agree | best | fit | med | "
        + " | ".join(f"med {SHORT[s]}" for s in STRATEGIES)
        + " |",
        "|---|---|---|---|---|---|" + "---|" * len(STRATEGIES),
    ]
    for i, (_, r) in enumerate(ranked(R).head(10).iterrows(), 1):
        lines.append(
            f"| {i} | {cell(flipped(r, factors))} | {r.agree}{f' (+{r.agree_tied})' if r.agree_tied else ''} | "
            f"{r.best}{f' (+{r.best_tied})' if r.best_tied else ''} | {r.worst_med_log:.3f} | {r.med_log:.3f} | "
            + " | ".join(f"{r[f'med_log_{s}']:.3f}" for s in STRATEGIES)
            + " |"
        )
    tol = float(np.log(MATCH_RATIO))
    both = R[(R.agree == N) & (R.med_log <= tol)]
    closest = R.sort_values("med_log").iloc[0]
    diverged = int((R.C1 == "n/a").sum())
    lines += [
        "",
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


def _digital():
    L = pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id")
    D = pd.read_csv("results/digital_1khz/claims.csv", keep_default_na=False).set_index("id")
    return L, D


def digital_block() -> str:
    """Section 11: the ledger's verdicts under reading=digital_1khz beside the continuous default's
    (appendix J: the digital evidence)."""
    L, D = _digital()
    F = pd.read_csv("results/features.csv")
    G = pd.read_csv("results/digital_1khz/features.csv")
    key = ["trajectory", "strategy", "speed", "neso"]
    m = F.merge(G, on=key, suffixes=("", "_d"))
    changed = [c.id for c in CLAIMS if D.loc[c.id, "verdict"] != L.loc[c.id, "verdict"]]
    lines = [
        "| id | continuous (default) | digital: 1 kHz, Qbot 2 sensing, +-12 V, 1 ms lag |",
        "|---|---|---|",
    ]
    for c in CLAIMS:
        mark = " (changed)" if c.id in changed else ""
        lines.append(f"| {c.id} | {L.loc[c.id, 'verdict']} | **{D.loc[c.id, 'verdict']}**{mark} |")
    ratio = ", ".join(
        f"{s} {np.median(g.RMS_xy_d / g.RMS_xy):.2f} (range {(g.RMS_xy_d / g.RMS_xy).min():.2f}-"
        f"{(g.RMS_xy_d / g.RMS_xy).max():.2f})"
        for s, g in m.groupby("strategy", sort=False)
    )
    links = ", ".join(f"[Table {n}](tables/digital_1khz/table{n}.md)" for n in sorted(TABLES.values()))
    E = _relative_errors(pd.read_csv("results/digital_1khz/band.csv"))
    sim = load_cell("results/digital_1khz/runs", *table_cells()[0]).config["sim"]  # the runs' step and integrator
    if not np.allclose(E.step, sim["step"], rtol=1e-9, atol=0):
        raise SystemExit("error: results/digital_1khz/band.csv was measured at another step than its runs")
    rms = E[E.feature == "RMS_xy"]
    ties = int((D.loc[[c.id for c in CLAIMS], "verdict"] == "tie").sum())
    lines += [
        "",
        f"The profile's runs: h = {sim['step']:g} s, the {sim.get('integrator', 'rk4')} integrator. "
        f"Their own band (section 4), RMS_xy over the {len(rms)} runs: step error against h/"
        f"{int(E.refinement.iloc[0])} median {pct(rms.rel_step.median())}, largest {pct(rms.rel_step.max())} "
        f"({_cell_of(rms.loc[rms.rel_step.fillna(np.inf).idxmax()])}); {K_SD:g} sd over seeds median "
        f"{pct(rms.rel_seed.median())}, largest {pct(rms.rel_seed.max())} "
        f"({_cell_of(rms.loc[rms.rel_seed.fillna(np.inf).idxmax()])}); {ties} of the {len(CLAIMS)} verdicts are "
        "ties. "
        f"{len(changed)} of {len(CLAIMS)} verdicts change. RMS_xy digital / continuous over the "
        f"{len(m) // len(STRATEGIES)} runs of each strategy, median: {ratio}. Tables: {links}.",
    ]
    return "\n".join(lines) + "\n"


def digital_evidence_block() -> str:
    """Appendix J: each claim's evidence under reading=digital_1khz."""
    _, D = _digital()
    lines = ["| id | claim | evidence (digital) |", "|---|---|---|"]
    lines += [f"| {c.id} | {c.text} | {cell(D.loc[c.id, 'evidence'])} |" for c in CLAIMS]
    return "\n".join(lines) + "\n"


def theory_block() -> str:
    """Section 6: the bounds' table and T3 over the readings that change it."""
    theory = json.loads(Path("results/theory.json").read_text())
    t3 = "; ".join(
        f"{r['flips']}: {r['verdict']} (worst / T3 = {r['worst_over_T3']:.3g})" for r in theory["T3_readings"]
    )
    return Path("results/theory.md").read_text().rstrip() + f"\n\nT3 over the readings that change it: {t3}.\n"
