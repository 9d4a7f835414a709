"""Digital implementation: sample rate, dV/dt source, sensing and the voltage limit."""

from __future__ import annotations

import math

import pandas as pd
from matplotlib.ticker import NullFormatter

from ...paper import STRATEGIES
from ...style import LIMIT, name, plot, top_legend
from .common import StudySummary, fixed_text
from .plotting import failure_strip, grid, marker_of

DEGRADE = 2.0  # a digital run "stops tracking" when it diverges or its RMS_xy exceeds DEGRADE x the reference


def summarize(df: pd.DataFrame) -> StudySummary:
    """Worst RMS_xy over the three paths relative to each strategy's 10 kHz run with exact sensing, measured
    dV/dt and no voltage limit (within 0.6 % of the continuous controller), against the sample rate; one
    panel per (sensing, voltage limit) row and dV/dt source column; the strip above each: rates at which a
    path diverged (the number: how many)."""
    ts, src, um = "digital.sample_time", "digital.dvdt_source", "sim.u_max"
    df = df.copy()
    df["rate"] = 1.0 / df[ts]
    ok = df[df.status == "ok"]
    base = (ok[ts] == ok[ts].min()) & (ok[src] == "measured") & (ok.sensing == "ideal") & (ok[um] == math.inf)
    ref = ok[base].set_index(["strategy", "trajectory_name"]).RMS_xy
    rows = [(sen, lim) for sen in ("ideal", "qbot2") for lim in (math.inf, 12.0)]
    sources = ["measured", "neso", "difference"]
    fig, axes, strips = grid(len(rows), 3, 9.0, sharey=True)
    tracks = {}  # (sensing, limit, source, strategy) -> lowest rate [Hz] down to which every path tracks
    for i, (sen, lim) in enumerate(rows):
        for j, so in enumerate(sources):
            a = axes[i, j]
            diverged = {}
            for c in STRATEGIES:
                d = df[(df.sensing == sen) & (df[um] == lim) & (df[src] == so) & (df.controller == c)]
                worst = {}
                for rate, g in d.groupby("rate"):
                    good = g[g.status == "ok"]
                    diverged.setdefault(c, []).extend([rate] * int((g.status == "failed").sum()))
                    if len(good) == len(g):
                        worst[rate] = max(r.RMS_xy / ref[(c, r.trajectory_name)] for r in good.itertuples())
                x = sorted(worst)
                plot(a, x, [worst[r] for r in x], c, marker=marker_of(ok), ms=3)  # NESO's marker (one setting)
                ok_rates = []
                for r in sorted(d["rate"].unique(), reverse=True):  # from the fastest down, to the first failure
                    if r in worst and worst[r] <= DEGRADE:
                        ok_rates.append(r)
                    else:
                        break
                tracks[sen, lim, so, c] = min(ok_rates) if ok_rates else None
            failure_strip(strips[i, j], diverged, first=j == 0)
            a.axhline(DEGRADE, **LIMIT, label=f"{DEGRADE:g}x: stops tracking")
            a.set_xscale("log")
            a.set_yscale("log")
            strips[i, j].set_title(
                f"{sen}, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt {so}", fontsize=7
            )
            if i == len(rows) - 1:
                a.set_xlabel("controller sample rate [Hz]")
            if j == 0:
                a.set_ylabel("worst RMS$_{xy}$ / reference")
    rates = sorted(df["rate"].unique())
    for a in axes.flat:
        a.set_xticks(rates, [f"{r:g}" for r in rates], rotation=90)
        a.xaxis.set_minor_formatter(NullFormatter())
        a.set_xlim(rates[0] / 1.3, rates[-1] * 1.8)  # room right of the fastest rate for the strip's counts
    top_legend(fig, list(axes.flat) + list(strips.flat), ncol=4)
    fmt = lambda r: "never (not even 10 kHz)" if r is None else f"{r:g} Hz"  # noqa: E731
    parts = [
        f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt {so}: "
        + ", ".join(f"{name(c)} {fmt(tracks[sen, lim, so, c])}" for c in STRATEGIES)
        for sen, lim in rows
        for so in sources
    ]
    prop = ok[(ok.controller == "proposed") & (ok.sensing == "ideal") & (ok[um] == math.inf)]
    bounds = []
    for col, bound, what in (("t_zeta_pre", "T2", "zeta below 1e-3 m"), ("t_S_pre", "T3", "S in its layer")):
        (value,) = prop[bound].unique()  # the study runs the law at its default bounds
        label = f"{bound} = {value:g} s ({what})"
        for so, g in prop.groupby(src):
            held = [r for r, gg in g.groupby("rate") if len(gg) == 3 and bool((gg[col] <= gg[bound]).all())]
            bounds.append(
                f"{label}, dV/dt {so}: "
                + (", ".join(f"{r:g}" for r in sorted(held, reverse=True)) + " Hz" if held else "at no rate")
            )
    text = (
        f"Lowest sample rate down to which a strategy tracks on all three paths (no divergence, worst RMS_xy <= "
        f"{DEGRADE:g}x its reference): " + "; ".join(parts) + ". Predefined-time bounds over the initial transient "
        "(exact sensing, no limit), rates at which every path of the proposed law meets them: "
        + "; ".join(bounds)
        + "."
    )
    n_ok = int(base.sum())
    # the step of every finished run is its own sample period: the exponential integrator's (RK4's step check
    # refuses a step above 0.19 ms with the voltages held), so no single h is fixed
    at_rate = bool(len(ok)) and bool(((ok.h - ok[ts]).abs() <= 1e-12 * ok[ts]).all())
    step = "; h = the sample period, the exponential integrator" if at_rate else ""
    caption = (
        "Worst RMS_xy over the paths of each strategy with a sampled (digital) controller, relative to its run at "
        f"the fastest rate ({1 / ok[ts].min():g} Hz) with exact sensing, measured dV/dt and no voltage limit ({n_ok} "
        "reference runs), against the sample rate (log-log); rows: sensing (ideal, Qbot 2 encoders and pose noise) x "
        "voltage limit, columns: the source of dV/dt; a rate is drawn only where every path finished, the runs that "
        f"diverged are in the strip above each panel; dashed: {DEGRADE:g}x, where a strategy stops tracking "
        f"({fixed_text(df)}{step}). Finding: {text}"
    )
    return StudySummary(fig, caption)
