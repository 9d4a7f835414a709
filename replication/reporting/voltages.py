"""Figures 8, 13, 18: the armature voltages, drawn from the table runs recorded at 1 kHz (the same runs,
checked: figbase.Runs.same_runs_as), with the proposed law's oscillation measured at that rate.

(a-f) u_r and u_l of the three strategies (without NESO, with NESO) on a symmetric log axis, linear within
+-LINEAR V (the voltages after the transient, the oscillation undistorted) and logarithmic beyond it (the
start and the corner spikes, nothing clipped), one range for the whole figure; the time axis broken after
the transient as in Figures 6-7 (timeseries.split_time); min-max envelopes over 10 ms, so no peak of the band
is lost; the proposed law drawn first, under the baselines.  (g) frequency and (h) peak-to-peak of the
proposed law's oscillation per 1 s window (measure.oscillation: about its one-period moving average) over
the run, without NESO (with NESO every window reads the same: the caption gives by how much), with the same
runs at half the step as hollow markers (the comparison: is the cycle the law's or the integrator's?), (i) the
peak-to-peak against |e_y| in the same windows, (j) 0.2 s of u_r at 1 kHz with the 100 Hz samples of the
tables' record (hollow).  Paths whose reference has corners: (k) the spike at a corner, (l) the kick that
follows.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter, NullLocator

from ..paper import STRATEGIES
from ..style import COMPARE, FACTOR_MARKERS, GUIDE, INK, LIMIT, WIDTH, plot, top_legend
from . import measure
from .figbase import PANEL, Runs, envelope, neso_text, shade
from .pathplots import nice_up
from .timeseries import break_time, broken_time

U_SUPPLY = 12.0  # [V] Qbot 2 supply: drawn for reference, not enforced in the paper's runs (sim.u_max = inf)
SETTLED_PCT = 99.0  # the linear part of the voltage axes holds this percentile of |u| after the transient
HEADROOM = 1.3  # the axes reach this times the largest |u| of the figure (and the linear part its percentile)
STRETCH = 0.2  # [s] of the 1 kHz record drawn in (j)
LABEL_GAP = 0.1  # labelled ticks of the voltage axes lie at least this share of the axis' height apart
MIN_SPAN = 0.2  # (g) spans at least this share of its median frequency, (h) starts at 0: no magnified scatter


def round_ticks(lo: float, hi: float) -> list[float]:
    """At least two round ticks inside [lo, hi] on a log axis: the decades, else 1-2-5 x 10^k, else two
    values a third of the way in from either end."""
    decades = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    for subs in ((1,), (1, 2, 5)):
        ticks = [m * 10.0**k for k in decades for m in subs if lo <= m * 10.0**k <= hi]
        if len(ticks) >= 2:
            return ticks
    return [float(f"{v:.2g}") for v in np.geomspace(lo, hi, 4)[1:3]]


def voltage_scale(runs: Runs) -> tuple[float, float]:
    """(LINEAR, TOP) [V] of a figure's voltage axes: the linear part's half-width, a round value at or above
    HEADROOM x the SETTLED_PCT percentile of |u| after the transient and clear of the corners (as the
    oscillation is measured) over all its runs and both channels, and the axes' half-range, HEADROOM x the
    largest |u| (or the supply, if that is larger: its line is always drawn)."""
    settled, top = 0.0, 0.0
    for c in STRATEGIES:
        for v in runs.speeds():
            for neso in (False, True):
                r = runs(c, v, neso)
                t = r["t"]
                after = t >= break_time(r)
                for tc in measure.corners(r):  # the spike and the kick after a corner are not the settled u
                    after &= ~((t >= tc) & (t < tc + measure.AFTER_CORNER))
                for ch in ("u_r", "u_l"):
                    u = np.abs(r[ch])
                    settled = max(settled, float(np.percentile(u[after], SETTLED_PCT)))
                    top = max(top, float(u.max()))
    linear = nice_up(HEADROOM * settled)
    return linear, HEADROOM * max(top, U_SUPPLY, linear)


def symlog_axis(ax, linear: float, top: float, mark: float = U_SUPPLY) -> None:
    """u on a symmetric log axis: linear within +-linear; labelled ticks at 0, +-mark (the supply the dashed
    line draws: without its label the line reads as a value of the linear part), +-linear and the decades
    beyond it, in that order of priority, each at least LABEL_GAP of the axis' height from the others (closer
    ones print on top of each other); the linear part's edge, if it gives way, as an unlabelled minor tick."""
    ax.set_yscale("symlog", linthresh=linear, linscale=1.5)
    ax.set_ylim(-top, top)
    lo, hi = (ax.transScale.transform([(0.0, y)])[0, 1] for y in (-top, top))
    height = lambda y: (ax.transScale.transform([(0.0, y)])[0, 1] - lo) / (hi - lo)  # noqa: E731  (0 to 1)
    labelled = []
    decades = (10.0**k for k in range(math.ceil(math.log10(linear)), math.floor(math.log10(top)) + 1))
    for t in (mark, linear, *decades):
        if linear <= t <= top and all(abs(height(t) - height(b)) >= LABEL_GAP for b in labelled):
            labelled.append(t)
    ax.yaxis.set_major_locator(FixedLocator(sorted({0.0, *labelled, *(-b for b in labelled)})))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
    if linear in labelled:
        ax.yaxis.set_minor_locator(NullLocator())
    else:
        ax.yaxis.set_minor_locator(FixedLocator([-linear, linear]))
        ax.yaxis.set_minor_formatter(NullFormatter())


def _voltages(fig, runs: Runs):
    vs = runs.speeds()
    linear, top = voltage_scale(runs)
    axes = fig.subplots(4, 3, sharex="col")
    for block, neso in enumerate((False, True)):
        for col, v in enumerate(vs):
            rs = {c: runs(c, v, neso) for c in STRATEGIES}
            r0 = rs[STRATEGIES[0]]
            for ch, name in enumerate(("u_r", "u_l")):
                ax = axes[2 * block + ch, col]
                shade(ax, r0, label=(block, col, ch) == (0, 0, 0))
                symlog_axis(ax, linear, top)
                for sgn in (1, -1):
                    ax.axhline(sgn * U_SUPPLY, **LIMIT, label="$\\pm$12 V supply (not enforced)" if sgn > 0 else None)
                for z, c in enumerate(reversed(STRATEGIES)):  # the proposed law first: its band under the others
                    plot(ax, *envelope(rs[c]["t"], rs[c][name]), c, lw=0.6, zorder=2 + z)
                broken_time(ax, float(r0["t"][-1]), break_time(r0))
                if ch == 0:
                    ax.set_title(f"({PANEL[3 * block + col]}) {v} m/s, {neso_text(neso)}")
                if col == 0:
                    ax.set_ylabel(f"${name[0]}_{name[2]}$ [V]")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    return axes


def _oscillation_panels(axes, runs: Runs, runs_lo: Runs, runs_half: Runs):
    """(g)-(j): the oscillation of the runs without NESO (with NESO: the caption's measured difference),
    speeds by marker; hollow: the same runs at h/2."""
    vs = runs.speeds()
    fa, pa, ea, za = axes
    for k, v in enumerate(vs):
        r = runs("proposed", v, False)
        o = measure.oscillation(r)
        kw = dict(marker=FACTOR_MARKERS[k], ms=3, lw=0.6)
        label = f"{v} m/s"
        # no line across a left-out stretch (the disturbance window, a corner)
        gaps = np.flatnonzero(np.diff(o["t"]) > 1.5 * measure.WIN) + 1
        x = np.insert(o["t"] / r["t"][-1], gaps, np.nan)
        plot(fa, x, np.insert(o["f"], gaps, np.nan), "proposed", label=label, **kw)
        plot(pa, x, np.insert(o["pp"], gaps, np.nan), "proposed", label=label, **kw)
        plot(ea, o["e_y"], o["pp"], "proposed", label=label, **{**kw, "lw": 0})
        rh = runs_half("proposed", v, False)  # the comparison: the same runs at h/2, hollow rings, no line
        oh = measure.oscillation(rh)
        for a, y in ((fa, oh["f"]), (pa, oh["pp"])):
            plot(
                a,
                oh["t"] / rh["t"][-1],
                y,
                "proposed",
                ls="",
                marker=FACTOR_MARKERS[k],
                ms=5.5,
                mew=0.6,
                zorder=5,
                label="_h/2",
                **COMPARE,
            )
    half = runs_half("proposed", vs[0], False).config["sim"]["step"]
    plot(
        fa,
        [],
        [],
        "proposed",
        ls="",
        marker=FACTOR_MARKERS[0],
        ms=5.5,
        mew=0.6,
        label=f"hollow: the same runs at h/2 = {1e3 * half:g} ms",
        **COMPARE,
    )
    f_lo, f_hi = fa.dataLim.intervaly
    mid, half_span = (f_lo + f_hi) / 2, max((f_hi - f_lo) / 2, MIN_SPAN * (f_lo + f_hi) / 4)
    fa.set_ylim(mid - 1.15 * half_span, mid + 1.15 * half_span)
    h = runs("proposed", vs[0], False).config["sim"]["step"]
    lo_f, hi_f = fa.get_ylim()
    first = math.ceil(1 / (hi_f * h))
    for n in range(first, math.floor(1 / (lo_f * h)) + 1):  # the step grid the frequencies sit on
        label = f"grey: f = 1 / (n h), h = {1e3 * h:g} ms" if n == first else None
        fa.axhline(1 / (n * h), **(GUIDE | dict(lw=0.3)), label=label)
    pa.set_ylim(0, 1.15 * pa.dataLim.intervaly[1])
    fa.set_ylabel("frequency [Hz]")
    pa.set_ylabel("peak-to-peak [V]")
    ea.set_xscale("log")
    lo_x, hi_x = ea.dataLim.intervalx
    ea.set_xlim(lo_x / 1.3, hi_x * 1.3)
    ea.xaxis.set_major_locator(FixedLocator(round_ticks(*ea.get_xlim())))
    ea.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{1e3 * x:g}"))  # in mm: short labels
    ea.xaxis.set_minor_formatter(NullFormatter())
    ea.set_ylim(0, 1.15 * ea.dataLim.intervaly[1])
    ea.set_xlabel("median $|e_y|$ in the window [mm]")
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
    za.plot((lo["t"][ml] - t0) * 1e3, lo["u_r"][ml], ls="", marker="o", ms=3, color=INK, label="_100 Hz", **COMPARE)
    za.set_title("(j) line: 1 kHz, hollow: 100 Hz")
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
