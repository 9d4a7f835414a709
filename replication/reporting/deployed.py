"""REPORT.md's blocks on the deployed proposed law (section 11.1, Appendices J and L) and the bottom line's
sentence on it, from results/deployed/ (analysis/deployed.py), results/claims.csv (the continuous default's
ledger) and results/digital_1khz/claims.csv (the paper's law under the profile).  Nothing here simulates."""

from __future__ import annotations

import math

import pandas as pd

from ..analysis.claims import CLAIMS
from ..layout import label
from .blocks import cell, pct

ROOT = "results/deployed"
DECIDED = ("holds", "fails")


def _load():
    C = pd.read_csv(f"{ROOT}/cells.csv")
    L = pd.read_csv(f"{ROOT}/claims.csv", keep_default_na=False)
    B = pd.read_csv(f"{ROOT}/band.csv")
    cont = pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id").verdict
    digital = pd.read_csv("results/digital_1khz/claims.csv", keep_default_na=False).set_index("id").verdict
    return C, L, B, cont, digital


def _variants(C: pd.DataFrame) -> list[str]:
    return [s for s in dict.fromkeys(C.strategy) if s != "continuous"]


def _ratio(C: pd.DataFrame, v: str) -> tuple[float, float, float, int, int]:
    """(median, min, max of RMS_xy / the continuous law's, lost runs, runs) of variant v."""
    r = C[C.strategy == v]
    return float(r.ratio.median()), float(r.ratio.min()), float(r.ratio.max()), int(r.lost.sum()), len(r)


def survivors(L: pd.DataFrame, cont: pd.Series, v: str) -> tuple[list[str], list[str], int]:
    """(claims that hold continuously and still hold with variant v deployed, claims that hold deployed but not
    continuously, deployed ties) among the comparative claims."""
    d = L[L.variant == v].set_index("id").verdict
    ids = [c.id for c in CLAIMS]
    keep = [i for i in ids if cont[i] == "holds" and d[i] == "holds"]
    gained = [i for i in ids if cont[i] != "holds" and d[i] == "holds"]
    return keep, gained, int((d[ids] == "tie").sum())


def deployed_block() -> str:
    """Section 11.1: the ledger with each variant in the paper's law's place, beside the continuous default and
    the paper's law under the profile; RMS against the continuous law; the band; which claims survive."""
    C, L, B, cont, digital = _load()
    vs = _variants(C)
    by = {v: L[L.variant == v].set_index("id") for v in vs}
    head = ["id", "claim", "continuous (default)", "1 kHz profile: This Paper", *(f"1 kHz profile: {v}" for v in vs)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in CLAIMS:
        row = [c.id, cell(c.text), cont[c.id], digital[c.id]]
        row += [f"**{by[v].loc[c.id, 'verdict']}**" for v in vs]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    notes = []
    for v in vs:
        med, lo, hi, lost, n = _ratio(C, v)
        keep, gained, ties = survivors(L, cont, v)
        held = [c.id for c in CLAIMS if cont[c.id] == "holds"]
        b = B[(B.variant == v) & (B.family == "RMS")].iloc[0]
        decided = sum(by[v].loc[c.id, "verdict"] in DECIDED for c in CLAIMS)
        notes.append(
            f"**{v}** ({label('controller', v)}): RMS_xy / the continuous law's over its {n} runs: median {med:.2f}, "
            f"range {lo:.2f}-{hi:.2f}; {lost} of {n} runs lost. Its band: step error {pct(b.step_err)} (h/8, "
            f"largest at {b.step_cell}) + seed spread {pct(b.seed_err)} ({b.seeds:g} seeds, largest at "
            f"{b.seed_cell}); {decided} of {len(CLAIMS)} verdicts decided, {ties} tied. Of the {len(held)} claims "
            f"that hold in the continuous default ({', '.join(held)}), {len(keep)} still hold deployed"
            + (f" ({', '.join(keep)})" if keep else "")
            + (f"; holding deployed but not continuously: {', '.join(gained)}" if gained else "")
            + "."
        )
    lines += ["\n\n".join(notes), "", f"In one sentence: {sentence()}", ""]
    return "\n".join(lines)


def sentence() -> str:
    """The bottom line's sentence on deployment: can the paper's design run at 1 kHz, and at what cost in
    accuracy (the best variant by its worst cell)."""
    C, L, B, cont, digital = _load()
    vs = _variants(C)
    best = min(vs, key=lambda v: _ratio(C, v)[2])
    med, lo, hi, lost, n = _ratio(C, best)
    keep, _, ties = survivors(L, cont, best)
    held = sum(cont[c.id] == "holds" for c in CLAIMS)
    paper = C[C.strategy == "continuous"]
    works = lost == 0 and hi <= 2.0
    verdict = "can" if works else "cannot yet"
    return (
        f"The paper's design {verdict} be deployed at 1 kHz (Qbot 2 sensing, +-12 V, 1 ms driver) once its dynamic "
        f"law is designed on the first-order model: {best} tracks in {n - lost} of {n} runs at a median "
        f"{med:.2f}x (at worst {hi:.2f}x) the continuous law's RMS_xy, where the paper's law as printed needs "
        f"{_paper_need()} ; {len(keep)} of the {held} comparative claims that hold for the continuous law still "
        f"hold ({ties} tied){'' if len(paper) else ''}."
    )


def _paper_need() -> str:
    """What the paper's law needs under the profile's sensing and limit, from the digital study's finding."""
    import re
    from pathlib import Path

    md = Path("results/ablations/digital.md")
    if not md.is_file():
        return "more than the profile gives"
    m = re.search(r"qbot2 sensing, \+-12 V, dV/dt measured: [^;]*?This Paper ([^,;]+)", md.read_text())
    return f"{m.group(1)} there" if m else "more than the profile gives"


def deployed_evidence_block() -> str:
    """Appendix J: each claim's evidence with each variant deployed."""
    C, L, *_ = _load()
    vs = _variants(C)
    head = ["id", *(f"evidence ({v})" for v in vs)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    by = {v: L[L.variant == v].set_index("id") for v in vs}
    for c in CLAIMS:
        lines.append("| " + " | ".join([c.id, *(cell(by[v].loc[c.id, "evidence"]) for v in vs)]) + " |")
    return "\n".join(lines) + "\n"


def deployed_limits_block() -> str:
    """Appendix L: what each variant gives up against the continuous law, over the 18 runs of each."""
    C, *_ = _load()
    rows = ["continuous", *_variants(C)]
    lines = [
        "| strategy | u_peak [V]: median (max) | share of samples at the limit: median (max) | chattering [V]: median "
        "(max) | S in its layer before T3 (initial transient) | RMS_xy / continuous: median (max) |",
        "|---|---|---|---|---|---|",
    ]
    for s in rows:
        r = C[C.strategy == s]
        inT3 = int((r.t_S <= r.T3).sum())
        ratio = "1 (the reference)" if s == "continuous" else f"{r.ratio.median():.2f} ({r.ratio.max():.2f})"
        lines.append(
            f"| {s} | {r.u_peak.median():.3g} ({r.u_peak.max():.3g}) | {pct(r.at_limit.median())} "
            f"({pct(r.at_limit.max())}) | {r.chatter.median():.3g} ({r.chatter.max():.3g}) | {inT3} of {len(r)} | "
            f"{ratio} |"
        )
    never = C[(C.strategy != "continuous") & ~C.t_S.apply(math.isfinite)]
    lines += [
        "",
        "u_peak: the largest |u_r|, |u_l| of a run (the continuous law has no limit); the share of samples with a "
        "wheel at the voltage limit; chattering: the RMS of the sample-to-sample change of u_r and u_l after the "
        "initial transient (at every 1 ms sample, the continuous law's at its 1 ms step); S: the time S last leaves "
        "its layer before the disturbance window (and, on the square, the first corner), against T3"
        + (f"; {len(never)} variant runs never settle there" if len(never) else "")
        + ".",
    ]
    return "\n".join(lines) + "\n"
