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
FIGURE = "figures/deployed_rates"
SENSING = "qbot2"  # the profile's sensing: the runs the figure draws (exact sensing is for the bounds only)
STRIP_ROW = 0.055  # height of one strategy's row of the failure strip, relative to its panel (five rows: a cross
# and a pentagon at one rate stay apart)
KHZ = 1e3  # [Hz]: the figure's rate axis in kHz, so that its seven tick labels fit a third of the width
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
    """Appendix K.5: the lowest sample rate per strategy and variant (analysis/deployed_rates.py), then the
    figure of every run (rates_figure) with its caption."""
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
        "",
        f"![RMS_xy against the sample rate under the profile]({FIGURE}.png)",
        "",
        rates_caption(),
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


def _reference(C: pd.DataFrame, path: str, speed: float) -> float:
    """The continuous law's RMS_xy [m] on ``path`` at ``speed`` with the NESO on (cells.csv), NaN if absent."""
    r = C[(C.strategy == "continuous") & C.neso.astype(bool) & (C.trajectory == path) & (C.speed == speed)]
    return float(r.RMS_xy.iloc[0]) if len(r) else math.nan


def _lost(P: pd.DataFrame) -> tuple[pd.Series, pd.Series]:
    """(the runs of P that diverged, those that finished off the path): rates.csv's lost runs, split."""
    diverged = P.status != "ok"
    return diverged, P.lost.astype(bool) & ~diverged


def _failures(P: pd.DataFrame, who: list[str]) -> tuple[dict[str, list], dict[str, list]]:
    """({strategy: rates [kHz] of its runs that diverged}, {strategy: rates of those that finished off the
    path}) of one path's runs P."""
    return tuple({c: list(P[m & (P.controller == c)].rate / KHZ) for c in who} for m in _lost(P))


def rates_figure(D: pd.DataFrame, C: pd.DataFrame):
    """RMS_xy against the sample rate under the profile (D: rates.csv, its SENSING runs), one panel per path
    on an RMS axis of its own, a line per strategy and variant over the runs that finished on the path; above
    each panel a failure strip, one row per strategy, a cross where a run diverged and a pentagon where it
    finished off the path; the continuous law's RMS_xy on that path (C: cells.csv, dotted) and TARGET times
    it (dashed)."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullLocator

    from ..analysis.studies.plotting import failure_strip, readable_log
    from ..style import DEFAULT, LIMIT, NESO_MARKER, WIDTH, ordered, plot, top_legend

    D = D[D.sensing == SENSING]
    paths = list(dict.fromkeys(D.trajectory))
    who = ordered(D.controller.unique())
    rates = sorted(D.rate.unique() / KHZ)
    fig = plt.figure(figsize=(WIDTH, 3.0), layout="constrained")
    gs = fig.add_gridspec(2, len(paths), height_ratios=[STRIP_ROW * len(who), 1])
    axes = [fig.add_subplot(gs[1, j]) for j in range(len(paths))]
    strips = [fig.add_subplot(gs[0, j], sharex=axes[j]) for j in range(len(paths))]
    for j, p in enumerate(paths):
        a, P = axes[j], D[D.trajectory == p]
        for c in who:
            ok = P[(P.controller == c) & ~P.lost.astype(bool)].sort_values("rate")
            plot(a, ok.rate / KHZ, ok.RMS_xy, c, marker=NESO_MARKER[True], ms=2.6)
        failed, off = _failures(P, who)
        failure_strip(strips[j], failed, first=j == 0, rows=who, lost=off)
        (speed,) = P.speed.unique()
        ref = _reference(C, p, speed)
        if math.isfinite(ref):
            a.axhline(ref, **DEFAULT, label="continuous This Paper (1 ms step)")
            a.axhline(TARGET * ref, **LIMIT, label=f"{TARGET:g}x the continuous law (the target)")
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xticks(rates, [f"{r:g}" for r in rates])
        a.xaxis.set_minor_locator(NullLocator())
        readable_log(a)
        a.set_xlabel("sample rate [kHz]")
        strips[j].set_title(f"{p}, {speed:g} m/s, NESO on")
    axes[0].set_ylabel("RMS$_{xy}$ [m]")
    top_legend(fig, [*axes, *strips], ncol=3)
    return fig


def rates_caption() -> str:
    """The sample-rate figure's caption, from the files it reads (rates.csv, cells.csv)."""
    from ..style import name, ordered

    D, C = pd.read_csv(RATES), pd.read_csv(f"{ROOT}/cells.csv")
    Q = D[D.sensing == SENSING]
    at = [(p, float(Q[Q.trajectory == p].speed.iloc[0])) for p in dict.fromkeys(Q.trajectory)]
    diverged, off = _lost(Q)
    refs = [p for p, v in at if math.isfinite(_reference(C, p, v))]
    some = "" if len(refs) == len(at) else f"; drawn on {', '.join(refs)} only"
    who = "; ".join(f"{c}: {name(c)}" for c in ordered(Q.controller.unique()))
    vs = [v for v in _variants(C) if v in set(Q.controller)]
    return (
        f"Figure K.5: RMS_xy against the sample rate under the profile's sensing, voltage limit and driver, "
        f"{Q.rate.nunique()} rates from {Q.rate.max():g} Hz down to {Q.rate.min():g} Hz (both axes logarithmic, "
        f"each panel with an RMS axis of its own): one panel per path at its middle speed "
        f"({', '.join(f'{p} {v:g} m/s' for p, v in at)}), NESO on (squares); one line per strategy and variant "
        f"in its colour and line style over its runs that finished on the path (the table's {who}; "
        f"{' and '.join(vs)}: the first-order variants of K.1-K.2). Above each panel a "
        f"strip with one row per strategy: a cross where a run diverged ({int(diverged.sum())} of the {len(Q)} "
        f"runs), a pentagon where it finished off the path ({int(off.sum())}); neither is drawn as data. "
        f"Dotted: the continuous proposed law's RMS_xy on that path at its 1 ms step (K.4's reference{some}); "
        f"dashed: {TARGET:g}x it, the deployment target. The {len(D) - len(Q)} runs with exact sensing (the "
        "table's T2 and T3 columns) are not drawn ([PDF](figures/deployed_rates.pdf))."
    )


def main(argv: list[str] | None = None) -> int:
    """figures/deployed_rates.{pdf,png} from results/deployed/rates.csv and cells.csv."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..outputs import save_figure
    from ..style import STYLE

    with plt.rc_context(STYLE):  # savefig reads it too: its tight box holds the legend above the panels
        save_figure(rates_figure(pd.read_csv(RATES), pd.read_csv(f"{ROOT}/cells.csv")), FIGURE)
    return 0


if __name__ == "__main__":
    import sys

    sys.exit(main())
