"""REPORT.md's blocks on the deployed proposed law (section 11.1, Appendices J and K) and the bottom line's
sentence on it, from results/deployed/ (analysis/deployed.py), results/claims.csv (the continuous default's
ledger) and results/digital_1khz/claims.csv (the paper's law under the profile).  Nothing here simulates."""

from __future__ import annotations

import math

import pandas as pd

from ..analysis.band import TIE
from ..analysis.claims import CLAIMS
from ..analysis.deployed_rates import DEGRADE, tracking
from ..layout import label
from .blocks import cell, pct

ROOT = "results/deployed"
RATES = f"{ROOT}/rates.csv"
DECIDED = ("holds", "fails")
TARGET = 2.0  # the deployment goal: RMS_xy within 2x the continuous law's in every cell, no run lost


def _load():
    C = pd.read_csv(f"{ROOT}/cells.csv")
    L = pd.read_csv(f"{ROOT}/claims.csv", keep_default_na=False)
    cont = pd.read_csv("results/claims.csv", keep_default_na=False).set_index("id").verdict
    digital = pd.read_csv("results/digital_1khz/claims.csv", keep_default_na=False).set_index("id").verdict
    return C, L, cont, digital


def _variants(C: pd.DataFrame) -> list[str]:
    return [s for s in dict.fromkeys(C.strategy) if s != "continuous"]


def _ratio(C: pd.DataFrame, v: str) -> tuple[float, float, float, int, int]:
    """(median, min, max of RMS_xy / the continuous law's, lost runs, runs) of variant v (a lost run's ratio
    counts as infinite)."""
    r = C[C.strategy == v]
    x = r.ratio.where(~r.lost.astype(bool), math.inf)
    return float(x.median()), float(x.min()), float(x.max()), int(r.lost.sum()), len(r)


def survivors(L: pd.DataFrame, cont: pd.Series, v: str) -> tuple[list[str], list[str], int]:
    """(claims that hold continuously and still hold with variant v deployed, claims that hold deployed but not
    continuously, deployed ties) among the comparative claims."""
    d = L[L.variant == v].set_index("id").verdict
    ids = [c.id for c in CLAIMS]
    keep = [i for i in ids if cont[i] == "holds" and d[i] == "holds"]
    gained = [i for i in ids if cont[i] != "holds" and d[i] == "holds"]
    return keep, gained, int((d[ids] == TIE).sum())


def _cells_table(C: pd.DataFrame, vs: list[str]) -> list[str]:
    """Every cell: the continuous law's RMS_xy and each variant's ratio to it (lost: marked), with the
    variant's own band of RMS_xy (relative step error + 2 sd of its seeds)."""
    head = ["path", "speed [m/s]", "NESO", "continuous RMS_xy [m]"]
    head += [f"{v}: ratio (step err + seed 2 sd)" for v in vs]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    ref = C[C.strategy == "continuous"]
    for r in ref.itertuples():
        row = [r.trajectory, f"{r.speed:g}", "on" if r.neso else "off", f"{r.RMS_xy:.4g}"]
        for v in vs:
            (x,) = C[
                (C.strategy == v) & (C.trajectory == r.trajectory) & (C.speed == r.speed) & (C.neso == r.neso)
            ].itertuples()
            band = f"{pct(x.step_rel)} + {pct(x.seed_rel)}"
            row.append(f"lost ({band})" if x.lost else f"{x.ratio:.2f} ({band})")
        lines.append("| " + " | ".join(row) + " |")
    return lines


def deployed_block() -> str:
    """Section 11.1: the ledger with each variant in the paper's law's place, beside the continuous default and
    the paper's law under the profile; RMS against the continuous law per cell; the bands; which claims
    survive."""
    C, L, cont, digital = _load()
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
    paper_ties = int(sum(digital[c.id] == TIE for c in CLAIMS))
    for v in vs:
        med, lo, hi, lost, n = _ratio(C, v)
        keep, gained, ties = survivors(L, cont, v)
        held = [c.id for c in CLAIMS if cont[c.id] == "holds"]
        r = C[C.strategy == v]
        decided = sum(by[v].loc[c.id, "verdict"] in DECIDED for c in CLAIMS)
        notes.append(
            f"**{v}** ({label('controller', v)}): RMS_xy / the continuous law's over its {n} runs: median {med:.2f}, "
            f"range {lo:.2f}-{hi:.2f}; {lost} of {n} runs lost. Its own band of RMS_xy per cell: step error (h/8) "
            f"median {pct(r.step_rel.median())}, largest {pct(r.step_rel.max())}; seed spread (2 sd over "
            f"{r.seeds.max():g} seeds) median {pct(r.seed_rel.median())}, largest {pct(r.seed_rel.max())}. With each "
            f"value's own band, {decided} of {len(CLAIMS)} verdicts are decided and {ties} tied (the paper's law "
            f"under the profile: {paper_ties} tied). Of the {len(held)} claims that hold in the continuous default "
            f"({', '.join(held)}), {len(keep)} still hold deployed"
            + (f" ({', '.join(keep)})" if keep else "")
            + (f"; holding deployed but not continuously: {', '.join(gained)}" if gained else "")
            + "."
        )
    lines.append("\n\n".join(notes))
    return "\n".join(lines) + "\n"


def deployed_cells_block() -> str:
    """Appendix K: every cell, the continuous law's RMS_xy and each variant's ratio to it, with its band."""
    C, *_ = _load()
    return "\n".join(_cells_table(C, _variants(C))) + "\n"


def sentence() -> str:
    """The bottom line's sentence on deployment: can the paper's design run at 1 kHz, and at what cost in
    accuracy (the best variant by its worst cell)."""
    C, L, cont, _ = _load()
    vs = _variants(C)
    best = min(vs, key=lambda v: (_ratio(C, v)[3], _ratio(C, v)[2]))
    med, lo, hi, lost, n = _ratio(C, best)
    keep, _, ties = survivors(L, cont, best)
    held = sum(cont[c.id] == "holds" for c in CLAIMS)
    works = lost == 0 and hi <= TARGET
    head = (
        f"The paper's design can be deployed at 1 kHz (Qbot 2 sensing, +-12 V, 1 ms driver lag) once Theorem 2 is "
        f"designed on the first-order model: {best} tracks in all {n} runs at {lo:.2f}-{hi:.2f}x (median "
        f"{med:.2f}x) the continuous law's RMS_xy"
        if works
        else f"The paper's design is not yet deployable at 1 kHz: the best variant, {best}, loses {lost} of {n} runs "
        f"and reaches at worst {hi:.2f}x the continuous law's RMS_xy"
    )
    return (
        f"{head}; {len(keep)} of the {held} comparative claims that hold for the continuous law still hold with it "
        f"in the paper's law's place ({ties} tied)."
    )


def deployed_answer_block() -> str:
    """The bottom line's sentence on deployment, as a block of its own (the integrator places it)."""
    return sentence() + "\n"


def rates_block() -> str:
    """Section 11.1: the lowest sample rate per strategy and variant (analysis/deployed_rates.py)."""
    D = pd.read_csv(RATES)
    T = tracking(D)
    hz = lambda r: "not even the fastest" if math.isnan(r) else f"{r:g} Hz"  # noqa: E731
    lines = [
        "| strategy | tracks down to | T2 (zeta, exact sensing) holds down to | T3 (S in its layer, exact sensing) "
        "holds down to | "
        "worst RMS_xy at 1 kHz / its fastest run | runs lost (rates) |",
        "|---|---|---|---|---|---|",
    ]
    for r in T.itertuples():
        g = D[(D.controller == r.controller) & (D.sensing == "qbot2") & D.lost.astype(bool)]
        lost = f"{len(g)} ({', '.join(f'{x:g}' for x in sorted(set(g.rate), reverse=True))} Hz)" if len(g) else "0"
        lines.append(
            f"| {r.controller} | {hz(r.lowest_rate)} | {hz(r.lowest_rate_T2)} | {hz(r.lowest_rate_T3)} | "
            f"{r.worst_ratio_1khz:.3g} | {lost} |"
        )
    n_rates, n_paths = D.rate.nunique(), D.trajectory.nunique()
    lines += [
        "",
        f"{len(D)} runs ({int((D.sensing == 'exact').sum())} of them with exact sensing, for the bounds): the profile "
        f"at {n_rates} sample rates ({D.rate.max():g} Hz down to {D.rate.min():g} Hz), "
        f"the {n_paths} paths at the middle speed, NESO on. Tracking: every path finishes on the path within "
        f"{DEGRADE:g}x the strategy's own run at the fastest rate, from the fastest rate down to the first failure; "
        "the bounds (zeta below 1 mm before T2, S in its layer before T3, over the initial transient, with exact "
        "sensing and the profile's limit and driver) from the fastest rate down to the first that misses them; "
        "not even the fastest: missed at every rate, or not measured here (the paper's strategies: the digital "
        "study's bounds, Appendix I).",
    ]
    return "\n".join(lines) + "\n"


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
    """Appendix K: what each variant gives up against the continuous law, over the 18 runs of each."""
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


FIGURE = "figures/deployed_rates"


def rates_figure(D: pd.DataFrame):
    """RMS_xy against the sample rate, one panel per path, a line per strategy and variant (the runs that
    finished on the path), the runs lost (diverged or off the path) as crosses on the panel's top edge, and
    the continuous law's RMS_xy on that path (dotted) and twice it (dashed: the target)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..style import LIMIT, plot, top_legend

    C = pd.read_csv(f"{ROOT}/cells.csv")
    cont = C[(C.strategy == "continuous") & C.neso.astype(bool)]
    D = D[D.sensing == "qbot2"]
    paths = list(dict.fromkeys(D.trajectory))
    fig, axes = plt.subplots(1, len(paths), figsize=(10.0, 3.4), sharey=True)
    top = D.RMS_xy[~D.lost.astype(bool)].max() * 3
    for a, p in zip(axes, paths):
        for c, g in D[D.trajectory == p].groupby("controller", sort=False):
            g = g.sort_values("rate")
            ok = g[~g.lost.astype(bool)]
            (line,) = plot(a, ok.rate, ok.RMS_xy, c, marker="o", ms=3)
            bad = g[g.lost.astype(bool)]
            if len(bad):
                a.plot(bad.rate, [top] * len(bad), "x", color=line.get_color(), ms=6, clip_on=False)
        (speed,) = D[D.trajectory == p].speed.unique()
        ref = cont[(cont.trajectory == p) & (cont.speed == speed)].RMS_xy
        if len(ref):
            a.axhline(float(ref.iloc[0]), color=LIMIT["color"], lw=0.6, ls=":", label="continuous This Paper")
            a.axhline(2 * float(ref.iloc[0]), **LIMIT, label="2x the continuous law (target)")
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_ylim(top=top * 1.05)
        a.set_xlabel("sample rate [Hz]")
        a.set_title(f"{p}, {speed:g} m/s, NESO on", fontsize=9)
    axes[0].set_ylabel("RMS_xy [m] (x on top: run lost)")
    top_legend(fig, list(axes), ncol=4)
    return fig


def main(argv: list[str] | None = None) -> int:
    """figures/deployed_rates.{pdf,png} from results/deployed/rates.csv and cells.csv."""
    from ..outputs import save_figure

    save_figure(rates_figure(pd.read_csv(RATES)), FIGURE)
    return 0


if __name__ == "__main__":
    import sys

    sys.exit(main())
