"""Digital implementation: sample rate, dV/dt source, sensing and the voltage limit, for the paper's three
strategies and the proposed law's first-order variants (REPORT.md section 11, Appendix L)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from ...layout import controllers
from ...paper import STRATEGIES
from ...style import LIMIT, name, plot, top_legend
from .common import StudySummary, fixed_text, left_path
from .plotting import failure_strip, grid

# a digital run "stops tracking" when it diverges, leaves the path or its RMS_xy exceeds DEGRADE x the reference
DEGRADE = 2.0


def strategies(df: pd.DataFrame) -> list[str]:
    """The study's strategies: the paper's three in their order, then the other controllers of conf/."""
    present = set(df.strategy.dropna())
    return [c for c in [*STRATEGIES, *(c for c in controllers() if c not in STRATEGIES)] if c in present]


def _worst(g: pd.DataFrame, ref: pd.Series, c: str) -> float:
    """The largest RMS_xy / reference over the paths of the runs g of strategy c."""
    return max(r.RMS_xy / ref[(c, r.trajectory_name)] for r in g.itertuples())


def _rate_text(r) -> str:
    return "never (not even 10 kHz)" if r is None else f"{r:g} Hz"


def summarize(df: pd.DataFrame) -> StudySummary:
    """Worst RMS_xy over the three paths relative to each strategy's run at the fastest rate with exact
    sensing, measured dV/dt and no voltage limit (the median over the seeds), against the
    sample rate; one panel per (sensing, voltage limit) row and dV/dt source column; the strip above each:
    rates at which a path diverged (x) or left the path (o) (the number: how many runs).  With several seeds
    the line is the median over the seeds of the worst ratio and the whiskers its range over the seeds."""
    ts, src, um = "digital.sample_time", "digital.dvdt_source", "sim.u_max"
    df = df.copy()
    df["rate"] = 1.0 / df[ts]
    if "seed" not in df:
        df["seed"] = 0
    df["lost"] = left_path(df) if "e_max" in df else False
    ok = df[df.status == "ok"]
    seeds = sorted(df.seed.dropna().unique())
    base = (ok[ts] == ok[ts].min()) & (ok[src] == "measured") & (ok.sensing == "ideal") & (ok[um] == math.inf)
    ref = ok[base].groupby(["strategy", "trajectory_name"]).RMS_xy.median()
    rows = [(sen, lim) for sen in ("ideal", "qbot2") for lim in (math.inf, 12.0)]
    sources = ["measured", "neso", "difference"]
    who = strategies(df)
    fig, axes, strips = grid(len(rows), 3, 10.0, sharey=True)
    tracks = {}  # (sensing, limit, source, strategy) -> lowest rate [Hz] down to which every path and seed tracks
    for i, (sen, lim) in enumerate(rows):
        for j, so in enumerate(sources):
            a = axes[i, j]
            diverged, lost = {}, {}
            for c in who:
                d = df[(df.sensing == sen) & (df[um] == lim) & (df[src] == so) & (df.strategy == c)]
                line, lo, hi, good_rates = {}, {}, {}, []
                for rate, g in d.groupby("rate"):
                    diverged.setdefault(c, []).extend([rate] * int((g.status == "failed").sum()))
                    lost.setdefault(c, []).extend([rate] * int(g.lost.sum()))
                    fine = g[(g.status == "ok") & ~g.lost]
                    if len(fine) == len(g):
                        worst = [_worst(gs, ref, c) for _, gs in fine.groupby("seed")]
                        line[rate], lo[rate], hi[rate] = float(np.median(worst)), min(worst), max(worst)
                        if max(worst) <= DEGRADE:
                            good_rates.append(rate)
                x = sorted(line)
                plot(a, x, [line[r] for r in x], c, marker="o", ms=3)
                if len(seeds) > 1 and x:
                    a.vlines(x, [lo[r] for r in x], [hi[r] for r in x], colors=a.lines[-1].get_color(), lw=0.7)
                ok_rates = []
                for r in sorted(d["rate"].unique(), reverse=True):  # from the fastest down, to the first failure
                    if r in good_rates:
                        ok_rates.append(r)
                    else:
                        break
                tracks[sen, lim, so, c] = min(ok_rates) if ok_rates else None
            failure_strip(strips[i, j], diverged, first=j == 0, rows=who, lost=lost)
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
    parts = [
        f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt {so}: "
        + ", ".join(f"{name(c)} {_rate_text(tracks[sen, lim, so, c])}" for c in who)
        for sen, lim in rows
        for so in sources
    ]
    text = (
        f"Lowest sample rate down to which a strategy tracks on all three paths"
        f"{f' at all {len(seeds)} seeds' if len(seeds) > 1 else ''} (no divergence, no run off the path, worst "
        f"RMS_xy <= {DEGRADE:g}x its reference): " + "; ".join(parts) + ". " + _bounds_text(ok) + _seed_text(df, ref)
    )
    n_ok = int(base.sum())
    # the step of every finished run is its own sample period: the exponential integrator's (RK4's step check
    # refuses a step above 0.19 ms with the voltages held), so no single h is fixed
    at_rate = bool(len(ok)) and bool(((ok.h - ok[ts]).abs() <= 1e-12 * ok[ts]).all())
    step = "; h = the sample period, the exponential integrator" if at_rate else ""
    variants = [c for c in who if c not in STRATEGIES]
    also = f", and the first-order variants {', '.join(name(c) for c in variants)}" if variants else ""
    caption = (
        f"Worst RMS_xy over the paths of each strategy{also} with a sampled (digital) controller, relative to its "
        f"run at the fastest rate ({1 / ok[ts].min():g} Hz) with exact sensing, measured dV/dt and no voltage limit "
        f"({n_ok} reference runs), against the sample rate (log-log); rows: sensing (ideal, Qbot 2 encoders and pose "
        "noise) x voltage limit, columns: the source of dV/dt (the variants read none, so their curves repeat in "
        "every column); a rate is drawn only where every path finished on the path"
        + (
            f"; seeds {', '.join(f'{s:g}' for s in seeds)}: the line is the median over the seeds, the whiskers "
            "their range"
            if len(seeds) > 1
            else ""
        )
        + f"; the strip above each panel: runs that diverged (x) or left the path (o); dashed: {DEGRADE:g}x, where a "
        f"strategy stops tracking ({fixed_text(df)}{step}). Finding: {text}"
    )
    return StudySummary(fig, caption)


def _bounds_text(ok: pd.DataFrame) -> str:
    """The rates at which the predefined-time bounds hold over the initial transient on every path and seed
    (exact sensing; each voltage limit), for every strategy whose runs measure them (Theorem 1's kinematic law:
    the proposed law and its variants)."""
    if "T2" not in ok:
        return ""
    out = []
    for lim in sorted(ok["sim.u_max"].unique(), reverse=True):
        for c in [c for c in strategies(ok) if ok[ok.strategy == c].T2.notna().any()]:
            g0 = ok[(ok.strategy == c) & (ok.sensing == "ideal") & (ok["sim.u_max"] == lim)]
            for col, bound in (("t_zeta_pre", "T2"), ("t_S_pre", "T3")):
                (value,) = g0[bound].unique()  # the study runs the laws at their default bounds
                held = {
                    so: [
                        r
                        for r, gg in g.groupby("rate")
                        if gg.trajectory_name.nunique() == 3 and bool((gg[col] <= gg[bound]).all())
                    ]
                    for so, g in g0.groupby("digital.dvdt_source")
                }
                where = "; ".join(
                    f"dV/dt {so} " + (", ".join(f"{r:g}" for r in sorted(h, reverse=True)) + " Hz" if h else "no rate")
                    for so, h in held.items()
                )
                lim_text = "no limit" if lim == math.inf else f"+-{lim:g} V"
                out.append(f"{name(c)}, {lim_text}, {bound} = {value:g} s: {where}")
    return (
        "Predefined-time bounds over the initial transient with exact sensing (zeta below 1e-3 m before T2, S in its "
        "layer before T3), the rates at which every path meets them: " + " | ".join(out) + ". "
    )


def _seed_text(df: pd.DataFrame, ref: pd.Series) -> str:
    """What is inside the seed spread: per strategy, the largest range over the seeds of a point's worst ratio
    with the Qbot 2 sensor set, at the rates where every seed tracked, and how many points ranked differently at
    two seeds (one strategy tracking at a seed where another does not)."""
    if df.seed.nunique() < 2:
        return ""
    q = df[(df.sensing == "qbot2") & (df.status == "ok") & ~df.lost]
    widths = {}
    for c, g in q.groupby("strategy"):
        w = []
        for _, gp in g.groupby(["sim.u_max", "digital.dvdt_source", "rate"]):
            worst = [
                max(r.RMS_xy / ref[(c, r.trajectory_name)] for r in gs.itertuples()) for _, gs in gp.groupby("seed")
            ]
            if len(worst) == df.seed.nunique():
                w.append(max(worst) / min(worst))
        widths[c] = max(w) if w else math.nan
    return (
        "Inside the seed spread (Qbot 2 sensing: the pose-noise and disturbance draws): the largest ratio of a point's "
        "highest to lowest worst-RMS over the seeds is "
        + ", ".join(f"{name(c)} {widths[c]:.2f}" for c in strategies(q) if c in widths)
        + "; a rate counts as tracking only where every seed tracks."
    )
