"""Digital implementation: sample rate, dV/dt source, sensing and the voltage limit."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.ticker import NullFormatter

from ...paper import STRATEGIES
from ...style import LINES, WIDTH, top_legend
from .common import StudySummary, mark_failed

DEGRADE = 2.0  # a digital run "stops tracking" when it diverges or its RMS_xy exceeds DEGRADE x the reference


def summarize(df: pd.DataFrame) -> StudySummary:
    """Worst RMS_xy over the three paths relative to each strategy's 10 kHz run with exact sensing, measured
    dV/dt and no voltage limit (within 0.6 % of the continuous controller), against the sample rate; one
    panel per (sensing, voltage limit) row and dV/dt source column; crosses: a path diverged."""
    ts, src, um = "digital.sample_time", "digital.dvdt_source", "sim.u_max"
    df = df.copy()
    df["rate"] = 1.0 / df[ts]
    ok = df[df.status == "ok"]
    base = (ok[ts] == ok[ts].min()) & (ok[src] == "measured") & (ok.sensing == "ideal") & (ok[um] == math.inf)
    ref = ok[base].set_index(["strategy", "trajectory_name"]).RMS_xy
    rows = [(sen, lim) for sen in ("ideal", "qbot2") for lim in (math.inf, 12.0)]
    sources = ["measured", "neso", "difference"]
    fig, axes = plt.subplots(len(rows), 3, figsize=(WIDTH, 7.6), layout="constrained", sharex=True, sharey=True)
    tracks = {}  # (sensing, limit, source, strategy) -> lowest rate [Hz] down to which every path tracks
    for i, (sen, lim) in enumerate(rows):
        for j, so in enumerate(sources):
            a = axes[i, j]
            first = (i, j) == (0, 0)
            for c in STRATEGIES:
                d = df[(df.sensing == sen) & (df[um] == lim) & (df[src] == so) & (df.controller == c)]
                worst, failed_at = {}, []
                for rate, g in d.groupby("rate"):
                    good = g[g.status == "ok"]
                    if len(good) < len(g):
                        failed_at.append(rate)
                    else:
                        worst[rate] = max(r.RMS_xy / ref[(c, r.trajectory_name)] for r in good.itertuples())
                label, colour, ls = LINES[c]
                x = sorted(worst)
                a.plot(x, [worst[r] for r in x], color=colour, ls=ls, marker="o", ms=3, label=label if first else None)
                label_failed = f"{label.split(' (')[0]}: a path diverged" if first else None
                mark_failed(a, failed_at, colour, label_failed, row=STRATEGIES.index(c))
                ok_rates = []
                for r in sorted(d["rate"].unique(), reverse=True):  # from the fastest down, to the first failure
                    if r in worst and worst[r] <= DEGRADE:
                        ok_rates.append(r)
                    else:
                        break
                tracks[sen, lim, so, c] = min(ok_rates) if ok_rates else None
            a.axhline(DEGRADE, color="black", lw=0.6, ls=":", label=f"{DEGRADE:g}x: stops tracking" if first else None)
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_title(f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt: {so}", fontsize=7)
            if i == len(rows) - 1:
                a.set_xlabel("controller sample rate [Hz]")
            if j == 0:
                a.set_ylabel("worst RMS$_{xy}$ / reference")
    rates = sorted(df["rate"].unique())
    for a in axes.flat:
        a.set_xticks(rates, [f"{r:g}" for r in rates])
        a.xaxis.set_minor_formatter(NullFormatter())
    top_legend(fig, list(axes.flat), ncol=4)
    fig.suptitle(
        "three paths at the middle speed, NESO on, plant integrated at 1e-4 s; reference: the strategy's 10 kHz run "
        "with exact sensing, measured dV/dt, no limit",
        fontsize=7,
        y=-0.01,
        va="top",
    )
    fmt = lambda r: "never (not even 10 kHz)" if r is None else f"{r:g} Hz"  # noqa: E731
    parts = [
        f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt {so}: "
        + ", ".join(f"{c} {fmt(tracks[sen, lim, so, c])}" for c in STRATEGIES)
        for sen, lim in rows
        for so in sources
    ]
    prop = ok[(ok.controller == "proposed") & (ok.sensing == "ideal") & (ok[um] == math.inf)]
    bounds = []
    for col, bound, what in (("t_zeta_pre", "T2", "zeta below 1e-3 m"), ("t_S_pre", "T3", "S in its layer")):
        (value,) = prop[bound].unique()  # the study runs the law at its default bounds
        name = f"{bound} = {value:g} s ({what})"
        for so, g in prop.groupby(src):
            held = [r for r, gg in g.groupby("rate") if len(gg) == 3 and bool((gg[col] <= gg[bound]).all())]
            bounds.append(
                f"{name}, dV/dt {so}: "
                + (", ".join(f"{r:g}" for r in sorted(held, reverse=True)) + " Hz" if held else "at no rate")
            )
    text = (
        f"Lowest sample rate down to which a strategy tracks on all three paths (no divergence, worst RMS_xy <= "
        f"{DEGRADE:g}x its reference): " + "; ".join(parts) + ". Predefined-time bounds over the initial transient "
        "(exact sensing, no limit), rates at which every path of the proposed law meets them: "
        + "; ".join(bounds)
        + "."
    )
    return StudySummary(fig, text)
