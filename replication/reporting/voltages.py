"""Figures 8, 13, 18: the armature voltages, drawn from the table runs recorded at 1 kHz (the same runs,
checked: figbase.Runs.same_runs_as), with the proposed law's oscillation measured at that rate.

(a-f) u_r and u_l of the three strategies (without NESO, with NESO) on linear axes clipped to the operating
range; a clipped spike is a triangle on the edge; the traces are min-max envelopes over 10 ms, so no peak
of the band is lost; the proposed law is drawn first, under the baselines.  (g) frequency and (h)
peak-to-peak of the proposed law's oscillation per 1 s window (measure.oscillation) over the run, with the
same runs at half the step on top (small black markers: is the cycle the law's or the integrator's?), (i) the
peak-to-peak against |e_y| in the same windows, (j) 0.2 s of u_r at 1 kHz with the 100 Hz samples of the
tables' record.  Paths whose reference has corners: (k) the spike at a corner, (l) the kick that follows.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

from ..paper import STRATEGIES
from ..style import FACTOR_MARKERS, INK, LIMIT, WIDTH, colour, plot, top_legend
from . import measure
from .figbase import PANEL, Runs, neso_text, shade
from .timeseries import expanded_time

U_SUPPLY = 12.0  # [V] Qbot 2 supply: drawn for reference, not enforced in the paper's runs (sim.u_max = inf)
BIN = 10  # samples of the 1 kHz record per min-max bin of the drawn traces (10 ms)
CLIP = 1.5  # the axes reach CLIP x max(U_SUPPLY, the 99th percentile of |u| of the panel's strategies)
STRETCH = 0.2  # [s] of the 1 kHz record drawn in (j)


def envelope(t, u, k: int = BIN):
    """(t, u) reduced to the min and the max of every k samples, in time order within each bin."""
    n = t.size // k * k
    tb, ub = t[:n].reshape(-1, k), u[:n].reshape(-1, k)
    lo, hi = ub.argmin(axis=1), ub.argmax(axis=1)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    rows = np.arange(tb.shape[0])
    ts = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    us = np.column_stack([ub[rows, first], ub[rows, second]]).ravel()
    return np.append(ts, t[n:]), np.append(us, u[n:])


def round_ticks(lo: float, hi: float) -> list[float]:
    """At least two ticks inside [lo, hi] on a log axis: the decades, else 1-3 steps, else 1-2-5, else two
    values a third of the way in from either end."""
    decades = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    for subs in ((1,), (1, 3), (1, 2, 5)):
        ticks = [m * 10.0**k for k in decades for m in subs if lo <= m * 10.0**k <= hi]
        if len(ticks) >= 2:
            return ticks
    return [float(f"{v:.2g}") for v in np.geomspace(lo, hi, 4)[1:3]]


def axis_limit(rs: dict, name: str) -> float:
    return max(CLIP * U_SUPPLY, *(CLIP * np.percentile(np.abs(r[name]), 99) for r in rs.values()))


def _voltages(fig, runs: Runs):
    vs = runs.speeds()
    axes = fig.subplots(4, 3, sharex="col")
    for block, neso in enumerate((False, True)):
        for col, v in enumerate(vs):
            rs = {c: runs(c, v, neso) for c in STRATEGIES}
            for ch, name in enumerate(("u_r", "u_l")):
                ax = axes[2 * block + ch, col]
                shade(ax, rs[STRATEGIES[0]], label=(block, col, ch) == (0, 0, 0))
                lim = axis_limit(rs, name)
                for z, c in enumerate(reversed(STRATEGIES)):  # the proposed law first: its band under the others
                    r = rs[c]
                    plot(ax, *envelope(r["t"], r[name]), c, lw=0.6, zorder=2 + z)
                    over = np.abs(r[name]) > lim
                    if over.any():  # a clipped spike: a caret at the edge it leaves by, one row per strategy
                        tt, uu = r["t"][over], r[name][over]
                        keep = np.r_[True, np.diff(tt) > 0.1]  # one per spike
                        k = STRATEGIES.index(c)
                        for sgn, marker in ((1, 6), (-1, 7)):
                            at = tt[keep][np.sign(uu[keep]) == sgn]
                            y = 0.97 - 0.07 * k if sgn > 0 else 0.03 + 0.07 * k
                            ax.plot(
                                at,
                                np.full(at.size, y),
                                ls="",
                                marker=marker,
                                ms=3.5,
                                color=colour(c),
                                transform=ax.get_xaxis_transform(),
                                zorder=6,
                                label=f"_{c} clipped",
                            )
                ax.set_ylim(-lim, lim)
                expanded_time(ax, rs[STRATEGIES[0]]["t"][-1])
                for sgn in (1, -1):
                    ax.axhline(sgn * U_SUPPLY, **LIMIT, label="$\\pm$12 V supply (not enforced)" if sgn > 0 else None)
                if ch == 0:
                    ax.set_title(f"({PANEL[3 * block + col]}) {v} m/s, {neso_text(neso)}")
                if col == 0:
                    ax.set_ylabel(f"${name[0]}_{name[2]}$ [V]")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].add_line(
        plt.Line2D([], [], ls="", marker=6, ms=4, color=INK, label="spike clipped (peaks in the caption)")
    )
    return axes


def _oscillation_panels(axes, runs: Runs, runs_lo: Runs, runs_half: Runs):
    vs = runs.speeds()
    fa, pa, ea, za = axes
    for k, v in enumerate(vs):
        for neso in (False, True):
            r = runs("proposed", v, neso)
            o = measure.oscillation(r)
            kw = dict(marker=FACTOR_MARKERS[k], ms=3, lw=0.6, mfc=colour("proposed") if not neso else "none")
            label = f"{v} m/s, {neso_text(neso)}"
            # no line across a left-out stretch (the disturbance window, a corner)
            gaps = np.flatnonzero(np.diff(o["t"]) > 1.5 * measure.WIN) + 1
            x = np.insert(o["t"] / r["t"][-1], gaps, np.nan)
            plot(fa, x, np.insert(o["f"], gaps, np.nan), "proposed", label=label, **kw)
            plot(pa, x, np.insert(o["pp"], gaps, np.nan), "proposed", label=label, **kw)
            plot(ea, o["e_y"], o["pp"], "proposed", label=label, **{**kw, "lw": 0})
    for k, v in enumerate(vs):  # the same runs at h/2 on top: small black markers, no line
        for neso in (False, True):
            r = runs_half("proposed", v, neso)
            o = measure.oscillation(r)
            for a, y in ((fa, o["f"]), (pa, o["pp"])):
                a.plot(o["t"] / r["t"][-1], y, ls="", marker=FACTOR_MARKERS[k], ms=1.5, mew=0, color=INK, zorder=5)
    half = runs_half("proposed", vs[0], False).config["sim"]["step"]
    fa.add_line(
        plt.Line2D(
            [], [], ls="", marker="o", ms=2, mew=0, color=INK, label=f"black: the same at h/2 = {1e3 * half:g} ms"
        )
    )
    fa.set_ylabel("frequency [Hz]")
    pa.set_ylabel("peak-to-peak [V]")
    ea.set_xscale("log")
    ea.xaxis.set_major_locator(FixedLocator(round_ticks(*ea.get_xlim())))
    ea.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    ea.xaxis.set_minor_formatter(NullFormatter())
    ea.set_xlabel("median $|e_y|$ in the window [m]")
    ea.set_ylabel("peak-to-peak [V]")
    for a, what in ((fa, "(g) frequency of $u_r$"), (pa, "(h) amplitude of $u_r$"), (ea, "(i) amplitude vs $|e_y|$")):
        a.set_title(what)
    for a in (fa, pa):
        a.set_xlabel("t / T (1 s windows)")
        a.set_xlim(0, 1)
    v, r = vs[-1], runs("proposed", vs[-1], False)
    lo = runs_lo("proposed", v, False)
    t0 = 0.85 * r["t"][-1]
    m = (r["t"] >= t0) & (r["t"] < t0 + STRETCH)
    ml = (lo["t"] >= t0) & (lo["t"] < t0 + STRETCH)
    plot(za, (r["t"][m] - t0) * 1e3, r["u_r"][m], "proposed", lw=0.8, label="_1 kHz")
    za.plot((lo["t"][ml] - t0) * 1e3, lo["u_r"][ml], ls="", marker="o", ms=3, mfc="none", color=INK, label="_100 Hz")
    za.set_title("(j) line: 1 kHz, o: 100 Hz")
    za.set_xlabel(f"t - 0.85 T [ms], {v} m/s")
    za.set_ylabel("$u_r$ [V]")


def _corner_panels(axes, runs: Runs):
    """(k) the spike at the first corner at the top speed without NESO, (l) the kick at e_theta's zero."""
    v = runs.speeds()[-1]
    sa, ka = axes
    rs = {c: runs(c, v, False) for c in STRATEGIES}
    tc = measure.corners(rs["proposed"])[0]
    spikes = measure.corner_spikes(rs["proposed"])[0]
    for c in reversed(STRATEGIES):
        r = rs[c]
        m = (r["t"] >= tc - 0.01) & (r["t"] < tc + 0.06)
        plot(sa, (r["t"][m] - tc) * 1e3, r["u_r"][m], c, lw=0.8, marker=".", ms=2)
        m = (r["t"] >= tc - 0.1) & (r["t"] < tc + 1.0)
        plot(ka, r["t"][m] - tc, r["u_r"][m], c, lw=0.8)
    sa.axhline(U_SUPPLY, **LIMIT)
    sa.set_title(f"(k) $u_r$ at the corner at {tc:.2f} s, {v} m/s")
    sa.set_xlabel("t - corner [ms] (dots: 1 ms samples)")
    sa.set_ylabel("$u_r$ [V]")
    ka.axvline(spikes["t_zero"], color=INK, lw=0.5, ls=":")
    ka.annotate(
        "$e_\\theta$ = 0",
        (spikes["t_zero"], 0.3),
        xycoords=("data", "axes fraction"),
        xytext=(3, 0),
        textcoords="offset points",
        fontsize=6,
        va="center",
    )
    lim = 1.5 * abs(spikes["kick"])
    ka.set_ylim(-lim, lim)
    for sgn in (1, -1):
        ka.axhline(sgn * U_SUPPLY, **LIMIT)
    ka.set_title("(l) after the corner (spike clipped)")
    ka.set_xlabel("t - corner [s]")


def control(runs: Runs, runs_lo: Runs, runs_half: Runs):
    has_corners = bool(len(measure.corners(runs("proposed", runs.speeds()[-1], False))))
    heights = [4.6, 1.75] + ([1.6] if has_corners else [])
    fig = plt.figure(figsize=(WIDTH, sum(heights) + 0.4), layout="constrained")
    blocks = fig.subfigures(len(heights), 1, height_ratios=heights, hspace=0.02)
    top = _voltages(blocks[0], runs)
    osc = blocks[1].subplots(1, 4, gridspec_kw={"width_ratios": [1, 1, 1, 1.1]})
    _oscillation_panels(osc, runs, runs_lo, runs_half)
    if has_corners:
        _corner_panels(blocks[2].subplots(1, 2), runs)
    top_legend(fig, [top[0, 0]], ncol=3)
    blocks[1].legend(
        *osc[0].get_legend_handles_labels(),
        loc="outside upper center",
        ncol=4,
        frameon=False,
        fontsize=6,
        handlelength=1.5,
        columnspacing=1.0,
    )
    return fig
