"""Captions of Figures 4-18, one builder per kind of figure (paper.FIGURE_KINDS), every number measured from
the result files the figure is drawn from (measure.py, floors.py), none typed.

``caption(number)`` gives a figure's caption; ``CAPTIONS[kind].format(n=<path label>)`` the same, for the
report's call by kind and path label.
"""

from __future__ import annotations

import numpy as np

from ..paper import FIGURES, PATH_LABEL, STRATEGIES
from ..style import FACTOR_MARKERS, name
from . import floors as floors_mod
from . import measure
from .figbase import HIRATE, HIRATE_HALF, PANEL, RESULTS, Runs, window, window_fractions
from .pathplots import ZOOMS, farthest, tight_drawn, width_text, zoom_half_width
from .timeseries import EXPANDED
from .voltages import U_SUPPLY

GROWS = 1.2  # the oscillation "grows" when its last windows' peak-to-peak exceeds the first's by this factor
COINCIDE = 0.01  # [m] two paths closer than this at the same instant are drawn as one line at the panel's scale
EARLY = 0.05  # a stretch where two paths part that starts before this fraction of the run is the start-up's
OFF_TREND = 1.2  # a window's peak-to-peak is the path's as much as the cycle's when it exceeds pp_cycle by this
MOVES = 0.1  # halving the step "moves" f or the peak-to-peak when some window's changes by more than this share
WHOLE = 0.05  # a period is a whole number of steps when within this share of a step of one
MARKER_NAMES = {"o": "circles", "s": "squares", "^": "triangles", "D": "diamonds", "v": "down-triangles", "P": "pluses"}
UNIT = {"e_x": "m", "e_y": "m", "e_theta": "rad", "e_v": "m/s", "e_omega": "rad/s"}


def number_of(traj: str, kind: str) -> int:
    return next(n for n, tk in FIGURES.items() if tk == (traj, kind))


def span(values, fmt: str = ".2g", unit: str = "") -> str:
    """'a' or 'a-b' (the range of values) with an optional unit."""
    lo, hi = min(values), max(values)
    text = f"{lo:{fmt}}" if f"{lo:{fmt}}" == f"{hi:{fmt}}" else f"{lo:{fmt}}-{hi:{fmt}}"
    return f"{text} {unit}".rstrip()


def _transient_text() -> str:
    return (
        f"the first {measure.TRANSIENT:g} s take {100 * EXPANDED:.0f} % of each panel's width (dotted line at "
        f"{measure.TRANSIENT:g} s)"
    )


# ------------------------------------------------------------------------------------------ paths
def paths(traj: str, neso: bool) -> str:
    runs = Runs(RESULTS, traj)
    vs = runs.speeds()
    r0 = runs("proposed", vs[0], neso)
    win = window_fractions(r0)
    zooms = []
    for k, (frac, _, tight) in enumerate(ZOOMS[traj], start=1):
        if tight:
            zooms.append(_tight_zoom(runs, neso, k, frac))
            continue
        inside = bool(win and win[0] <= frac <= win[1])
        widths = "/".join(f"{200 * zoom_half_width(runs, v, neso, frac):g}" for v in vs)
        d = {v: measure.distances(runs, v, neso, frac) for v in vs}
        dist = "; ".join(f"{name(c)} " + "/".join(f"{100 * d[v][c]:.1f}" for v in vs) for c in STRATEGIES)
        far = [v for v in vs if max(d[v], key=d[v].get) == "proposed"]
        zooms.append(
            f"zoom {k} at {frac:g} T ({'inside' if inside else 'outside'} the disturbance window, "
            f"{win[0]:g}-{win[1]:g} T), {widths} cm wide in (a)/(b)/(c); the robots pass the reference point (+) "
            f"at [cm] {dist}"
            + (
                f"; the proposed robot is the farthest from the reference there at {', '.join(f'{v:g}' for v in far)} "
                "m/s, although the paper claims the proposed law tracks most precisely"
                if far
                else ""
            )
        )
    back = []
    for v in vs:
        r = runs("proposed", v, neso)
        t, c0 = r["t"], r["theta"][0]
        along = (r["x"] - r["x"][0]) * np.cos(c0) + (r["y"] - r["y"][0]) * np.sin(c0)
        reverse = r["v"] < 0
        back.append((float(-along[t < 2.0].min()), float(t[reverse].max()) if reverse.any() else 0.0))
    return (
        f"Tracking trajectories of the {PATH_LABEL[traj]} path {'with' if neso else 'without'} NESO: (a-c) the three "
        f"speeds. Insets (numbered squares on the paths, no ticks: their width is written above them): "
        + "; ".join(zooms)
        + _under(runs, neso)
        + ". Open circle and the arrow beside it: start pose and heading; arrowhead on the reference: direction of "
        f"travel. The proposed robot first backs up, by {span([b[0] for b in back], '.2f', 'm')} (v < 0 until "
        f"{span([b[1] for b in back], '.2f', 's')}): with the command filter started on the kinematic law's V_c(0) "
        "(D-INIT) its v_c turns negative (z integrates -k2 atan(e_y) while e_y is large) and the dynamic law "
        "follows; started at rest (reading.filter_start=rest) it does not reverse"
    )


def _tight_zoom(runs: Runs, neso: bool, k: int, frac: float) -> str:
    """A tight zoom's part of the caption: where it is drawn, its widths, who it leaves out, the distances."""
    vs = runs.speeds()
    drawn = [v for v in vs if tight_drawn(runs, v, neso, frac)]
    if not drawn:
        return f"zoom {k} (a tighter one at {frac:g} T) is no tighter than the first in any panel and not drawn"
    panels = "/".join(f"({PANEL[vs.index(v)]})" for v in drawn)
    widths = "/".join(width_text(zoom_half_width(runs, v, neso, frac, tight=True)) for v in drawn)
    out = sorted({farthest(runs, v, neso, frac) for v in drawn}, key=STRATEGIES.index)
    d = {v: measure.distances(runs, v, neso, frac) for v in drawn}
    near = [c for c in STRATEGIES if c not in out]
    dist = "; ".join(f"{name(c)} " + "/".join(f"{1000 * d[v][c]:.2f}" for v in drawn) for c in near)
    return (
        f"zoom {k} at the same point, tighter, {widths} wide in {panels} (drawn where it is tighter than zoom "
        f"{k - 1}), sized on the robots but the farthest ({' and '.join(name(c) for c in out)}, off its edge) so that "
        f"the lines merged in zoom {k - 1} separate; the others pass the point at [mm] {dist}"
    )


def _under(runs: Runs, neso: bool) -> str:
    """Where the widest line (drawn first) runs under the next one: the share of the run they stay within
    COINCIDE of each other at the same instant, where they part, and by how much at most."""
    a, b = STRATEGIES[0], STRATEGIES[1]
    vs = runs.speeds()
    ap = [measure.apart(runs, v, neso, a, b, COINCIDE) for v in vs]
    first = [x["stretches"][0] for x in ap if x["stretches"] and x["stretches"][0][0] < EARLY]
    later = [s for x in ap for s in x["stretches"] if s[0] >= EARLY]
    parts = []
    if first:
        parts.append(f"in the start-up (to {span([s[1] for s in first], '.2f')} T)")
    if later:
        parts.append(f"from {span([s[0] for s in later], '.2f')} T to {span([s[1] for s in later], '.2f')} T")
    return (
        f". {name(a)}'s line is the widest, drawn first, so that where it runs under {name(b)}'s it shows on both "
        f"sides of it: the two robots stay within {100 * COINCIDE:g} cm of each other (at the same instant) for "
        f"{span([100 * x['share'] for x in ap], '.0f', '%')} of the run (by panel); they part by more "
        + (" and ".join(parts) if parts else "nowhere")
        + f", by at most {span([100 * x['max'] for x in ap], '.1f', 'cm')} (at {span([x['at'] for x in ap], '.2f')} T)"
    )


# ------------------------------------------------------------------------------------------ time series
def pose_errors(traj: str) -> str:
    runs = Runs(RESULTS, traj)
    fl = floors_mod.load()
    floor, _ = floors_mod.plot_floor(fl, "pose")
    low = fl["groups"]["pose"]["lowest_level"]
    shares = [measure.largest_share(runs, v, neso) for neso in (False, True) for v in runs.speeds()]
    assert fl["groups"]["pose"]["floor"] is None, "a pose-error level is set by the step: the caption needs a band"
    return (
        f"Pose errors |e_x|, |e_y|, |e_theta| in tracking the {PATH_LABEL[traj]} path: (a-c) without NESO, (d-f) "
        f"with NESO; grey: the disturbance window. Log axes labelled every second decade, from {floor:g} (lower "
        f"values clipped), the "
        f"decade of the lowest settled level of any pose error over the 54 runs ({low['signal']} of "
        f"{name(low['strategy'])}, {low['path']}, {low['level']:.2g} {UNIT[low['signal']]}; settled: the median over "
        f"the last {100 * (1 - fl['settled_from']):.0f} % of a run), to twice each row's peak; halving the step moves "
        f"no settled pose-error level by more than {fl['factor']:g}x, so nothing drawn is the integrator's; "
        f"{_transient_text()}. After {measure.TRANSIENT:g} s the proposed law's |e_y| is the largest of the three for "
        f"{span([100 * s for s in shares], '.0f', '%')} of the time (by panel): Theorem 1 has no predefined-time "
        "term in e_y, which converges only asymptotically (section 6)"
    )


def velocity_errors(traj: str) -> str:
    fl = floors_mod.load()
    g = fl["groups"]["velocity"]
    floor, numerical = floors_mod.plot_floor(fl, "velocity")
    hi = Runs(HIRATE, traj)
    ripple = [
        p
        for v in hi.speeds()
        for neso in (False, True)
        for p in measure.oscillation(hi("proposed", v, neso), "v")["pp"]
    ]
    per = g["highest_step_set_per_strategy"]
    levels = "; ".join(
        f"{name(c)} {per[c]['level']:.2g} -> {per[c]['level_half']:.2g} m/s" for c in STRATEGIES if per.get(c)
    )
    assert numerical, "no velocity-error level is set by the step: the caption describes a band that is not drawn"
    return _velocity_text(traj, g, floor, per, fl, levels, ripple) + _before_window(traj, floor)


def _before_window(traj: str, floor: float) -> str:
    """Why |e_v| stays on the numerical floor before the disturbance window, if it does for every strategy:
    the largest |e_v| before the window against the floor, and the start that makes e_v(0) zero."""
    runs = Runs(RESULTS, traj)
    rs = {c: [runs(c, v, n) for v in runs.speeds() for n in (False, True)] for c in STRATEGIES}
    before = {c: max(float(np.abs(r["e_v"][r["t"] < window(r)[0]]).max()) for r in rs[c]) for c in STRATEGIES}
    starts = [r for c in STRATEGIES for r in rs[c]]
    ev0 = [abs(float(r["e_v"][0])) for r in starts]
    v0 = max(abs(float(r["v"][0])) for r in starts)
    rest = "v(0) = 0" if v0 == 0 else f"|v(0)| <= {v0:.1g} m/s"
    if max(before.values()) >= floor:
        return (
            f". |e_v| starts at {span(ev0, '.2g', 'm/s')}: the robot starts at rest ({rest}), off its velocity command"
        )
    eth0 = [float(r["e_theta"][0]) for r in starts]
    exy0 = max(max(abs(float(r["e_x"][0])), abs(float(r["e_y"][0]))) for r in starts)
    on_ref = "e_x(0) = e_y(0) = 0" if exy0 == 0 else f"|e_x(0)|, |e_y(0)| <= {exy0:.1g} m"
    cos0 = [abs(float(r["v_ref"][0] * np.cos(r["e_theta"][0]))) for r in starts]
    assert np.allclose(ev0, cos0, rtol=1e-6, atol=0), "e_v(0) is not v_ref cos e_theta(0): the caption's reason"
    assert np.allclose(np.cos(eth0), 0, atol=1e-9), "the start is not at right angles to the reference"
    return (
        ". Before the disturbance window |e_v| stays on the numerical floor for every strategy (largest before "
        "the window over the six panels: "
        + "; ".join(f"{name(c)} {before[c]:.2g}" for c in STRATEGIES)
        + f" m/s, below the band's top, {floor:g} m/s): the robot starts at rest ({rest}) on the reference "
        f"({on_ref}) at right angles to it (e_theta(0) = {span(eth0, '.2f', 'rad')}), "
        f"so every law's velocity command starts at v_ref cos e_theta(0), zero to rounding (|e_v(0)| = "
        f"{span(ev0, '.2g', 'm/s')}), and with no disturbance before the window nothing drives e_v off zero: "
        "what is drawn there, for every strategy alike, is the integrator's error"
    )


def _velocity_text(traj, g, floor, per, fl, levels, ripple) -> str:
    return (
        f"Velocity errors |e_v|, |e_omega| (log axes, labelled every second decade) and the speed v against v_ref "
        f"(dotted, drawn on top) in tracking the {PATH_LABEL[traj]} path: (a-c) without NESO, (d-f) with NESO; grey: "
        f"the disturbance window; {_transient_text()}. Outside the window the errors of {len(g['step_set_runs'])} of "
        f"the 54 runs sit on settled levels that halving the step ({fl['step']:g} -> {fl['half_step']:g} s) moves by "
        f"more than {fl['factor']:g}x ({levels}): they are the integrator's, not the laws'. The hatched band, "
        f"{floor / 10:g} to {floor:g} (the decade above the highest of them; one floor for the three paths), marks "
        f"the numerical floor, and the axes end at its bottom. The proposed law's oscillation "
        f"(Figure {number_of(traj, 'control')}) moves v "
        f"by {span(ripple, '.2g', 'm/s')} peak to peak in the 1 kHz record, too little to see at this scale"
    )


# ------------------------------------------------------------------------------------------ voltages
def control(traj: str) -> str:
    hi, lo = Runs(HIRATE, traj), Runs(RESULTS, traj)
    vs = hi.speeds()
    peaks = []
    for k, (neso, v) in enumerate((n, v) for n in (False, True) for v in vs):
        p = {c: max(float(np.abs(hi(c, v, neso)[ch]).max()) for ch in ("u_r", "u_l")) for c in STRATEGIES}
        peaks.append(f"({'abcdef'[k]}) " + "/".join(f"{p[c]:.0f}" for c in STRATEGIES))
    osc = {(v, n): measure.oscillation(hi("proposed", v, n)) for v in vs for n in (False, True)}
    f_all = np.concatenate([o["f"] for o in osc.values()])
    first = [o["pp"][0] for o in osc.values() if o["pp"].size]
    last = [o["pp"][-1] for o in osc.values() if o["pp"].size]
    ey = np.concatenate([o["e_y"] for o in osc.values()])
    pp = np.concatenate([o["pp"] for o in osc.values()])
    r = float(np.corrcoef(np.log(ey), np.log(pp))[0, 1]) if pp.size > 2 else float("nan")
    whole = _whole_steps(f_all, lo("proposed", vs[0], False).config["sim"]["step"])
    top = vs[-1]
    r_top = lo("proposed", top, False)
    counted = measure.crossing_count(r_top)
    at = (r_top["t"] >= 0.85 * r_top["t"][-1]) & (r_top["t"] < 0.85 * r_top["t"][-1] + measure.WIN)
    spectral = measure.dominant_frequency(r_top["t"][at], r_top["u_r"][at])
    osc_top = osc[(top, False)]
    text = (
        f"Armature voltages u_r, u_l of the three strategies on the {PATH_LABEL[traj]} path, from the table runs "
        f"re-simulated with a 1 kHz record (the tables keep 100 Hz; same configuration, seed and step, checked to be "
        f"the same runs: same metrics as Tables 3-8): (a-c) without NESO, (d-f) with NESO; min-max envelopes "
        f"over 10 ms; {_transient_text()}; linear axes clipped at 1.5x the larger of {U_SUPPLY:g} V and the 99th "
        f"percentile of |u|; carets: clipped spikes, one row per strategy; peaks of max(|u_r|, |u_l|) over the whole "
        f"run, start included [V], "
        f"{'/'.join(name(c) for c in STRATEGIES)}: {', '.join(peaks)}; dashed: the Qbot 2's +-{U_SUPPLY:g} V "
        f"supply, not enforced in the paper's runs. (g-i) The proposed law's oscillation of u_r, per 1 s window "
        f"after the first {measure.TRANSIENT:g} s, outside the disturbance window and {measure.AFTER_CORNER:g} s clear "
        f"of corners (markers: speeds; hollow: with NESO): {span(f_all, '.1f', 'Hz')}; the period is a whole number "
        f"of integration steps in {100 * whole:.0f} % of the windows, hence the steps of f. "
        + _at_half_step(traj, osc)
        + (
            f"Its peak-to-peak grows from {span(first, '.2f', 'V')} in the first window to {span(last, '.2f', 'V')} in "
            f"the last as |e_y| decays (i; correlation of log peak-to-peak with log |e_y| over the windows {r:.2f}): "
            "Theorem 1's sig(.)^(1/2) terms have an unbounded slope at zero, and the smaller the input k2 atan(e_y), "
            "the nearer zero e_x and e_theta stay"
            if np.median(last) > GROWS * np.median(first)
            else f"Its peak-to-peak stays at {span(pp, '.2f', 'V')} while |e_y| stays at {span(ey, '.1g', 'm')} (i)"
        )
        + _off_trend(osc, hi)
        + f". (j) 0.2 s of u_r at {top:g} m/s: the 100 Hz record of the tables has 3-4 samples a cycle; counting "
        f"its mean crossings over 1 s from 0.85 T gives {counted:.1f} Hz, its spectrum {spectral:.1f} Hz, the 1 kHz "
        f"record {span(osc_top['f'][-2:], '.1f', 'Hz')} (the last windows)"
    )
    spikes = measure.corner_spikes(hi("proposed", top, False))
    if not spikes:
        return text
    allp = {c: [s for v in vs for n in (False, True) for s in measure.corner_spikes(hi(c, v, n))] for c in STRATEGIES}
    lo_peaks = [abs(s["peak"]) for v in vs for n in (False, True) for s in measure.corner_spikes(lo("proposed", v, n))]
    prop = allp["proposed"]
    kicks = [s for s in prop if "kick" in s]
    return text + (
        f". (k) The spike of u_r at a corner, {top:g} m/s without NESO: the proposed law's corner peaks of |u_r| "
        f"{span([abs(s['peak']) for s in prop], '.0f', 'V')} "
        f"over all corners and runs (the 100 Hz record: {span(lo_peaks, '.0f', 'V')}), "
        f"{span([1e3 * s['t_peak'] for s in prop], '.0f', 'ms')} after the corner, "
        f"{span([1e3 * s['width'] for s in prop], '.0f', 'ms')} wide at half height, above {U_SUPPLY:g} V for "
        f"{span([1e3 * s['above'] for s in prop], '.0f', 'ms')}; "
        + "; ".join(f"{name(c)} {span([abs(s['peak']) for s in allp[c]], '.0f', 'V')}" for c in STRATEGIES[:-1])
        + f". (l) The second kick, {span([abs(s['kick_dev']) for s in kicks], '.1f', 'V')} off its surroundings, "
        f"comes {span([s['t_kick'] for s in kicks], '.2f', 's')} after each corner, within "
        f"{span([1e3 * abs(s['t_kick'] - s['t_zero']) for s in kicks], '.0f', 'ms')} of e_theta's zero crossing: "
        "Theorem 1's omega_c holds b2 sig(e_theta)^(1/2), whose slope is unbounded there, and the dynamic law feeds "
        "the derivative of omega_c forward"
    )


def _whole_steps(f, step: float) -> float:
    """Share of the windows whose period 1/f is a whole number of integration steps (to WHOLE of a step)."""
    period = 1 / np.asarray(f) / step
    return float(np.mean(np.abs(period - np.round(period)) < WHOLE))


def _at_half_step(traj: str, osc: dict) -> str:
    """The oscillation measured again in the same runs at h/2 (recorded at 1 kHz too), window by window: do
    f and the peak-to-peak move with the step (the integrator's cycle) or not (the law's)?"""
    half, hi = Runs(HIRATE_HALF, traj), Runs(HIRATE, traj)
    v0 = hi.speeds()[0]
    h, h2 = (r("proposed", v0, False).config["sim"]["step"] for r in (hi, half))
    f_h, f_h2, pp_h, pp_h2 = [], [], [], []
    for (v, n), o in osc.items():
        o2 = measure.oscillation(half("proposed", v, n))
        ia, ib = measure.paired(o, o2)
        f_h += list(o["f"][ia])
        f_h2 += list(o2["f"][ib])
        pp_h += list(o["pp"][ia])
        pp_h2 += list(o2["pp"][ib])
    f_h, f_h2, pp_h, pp_h2 = map(np.asarray, (f_h, f_h2, pp_h, pp_h2))
    df, dpp = np.abs(f_h2 - f_h), np.abs(pp_h2 / pp_h - 1)
    moved = max(float((df / f_h).max()), float(dpp.max()))
    text = (
        f"At half the step (h/2 = {h2:g} s, the same runs recorded at 1 kHz; small black markers in g, h) f is "
        f"{span(f_h2, '.1f', 'Hz')} and the peak-to-peak {span(pp_h2, '.2f', 'V')}: over the {f_h.size} windows "
        f"both runs share, f moves by at most {df.max():.2f} Hz (median {np.median(df):.2f} Hz) and the peak-to-peak "
        f"by at most {100 * dpp.max():.1f} % (median {100 * np.median(dpp):.1f} %)"
    )
    if moved <= MOVES:
        return text + (
            f"; neither moves with h by more than {100 * moved:.0f} %, where a cycle the integrator makes would (a "
            f"period of a fixed number of steps doubles f at h/2): the limit cycle is the law's, in the continuous "
            f"closed loop, and the step only pulls its period onto a whole number of steps (at h/2 a whole number "
            f"of its steps in {100 * _whole_steps(f_h2, h2):.0f} % of the windows, against {200 * WHOLE:.0f} % by "
            "chance), moving f by the fraction of a hertz above. "
        )
    return text + f"; they move with h by up to {100 * moved:.0f} %: the cycle is at least partly the integrator's. "


def _off_trend(osc: dict, hi: Runs) -> str:
    """The windows whose peak-to-peak is the path's slow u_r as much as the cycle (measure.slow_left), and how
    alike the runs with and without NESO read (the hollow markers over the filled ones)."""
    T = {v: float(hi("proposed", v, False)["t"][-1]) for v in hi.speeds()}
    df = dpp = 0.0
    for v in hi.speeds():
        a, b = osc[(v, False)], osc[(v, True)]
        ia, ib = measure.paired(a, b)
        df = max(df, float(np.abs(a["f"][ia] - b["f"][ib]).max(initial=0)))
        dpp = max(dpp, float(np.abs(a["pp"][ia] - b["pp"][ib]).max(initial=0)))
    neso = (
        f". With NESO (hollow markers) every window reads within {df:.2f} Hz and {dpp:.2f} V of the same run without "
        "NESO (there is no disturbance outside the window), so the hollow markers sit on the filled ones"
    )
    off = {}
    for (v, _n), o in osc.items():
        for k in np.flatnonzero(o["pp"] > OFF_TREND * o["pp_cycle"]):
            off.setdefault((v, round(float(o["t"][k]), 6)), []).append((o["pp"][k], o["slow"][k], o["pp_cycle"][k]))
    if not off:
        return neso
    speeds = sorted({v for v, _ in off})
    shapes = sorted({MARKER_NAMES[FACTOR_MARKERS[hi.speeds().index(v)]] for v in speeds})
    rest = [
        p
        for v in speeds
        for n in (False, True)
        for t, p in zip(osc[(v, n)]["t"], osc[(v, n)]["pp"])
        if (v, round(float(t), 6)) not in off
    ]
    vals = [x for xs in off.values() for x in xs]
    where = ", ".join(f"{t / T[v]:.2f} T" for v, t in sorted(off))
    return neso + (
        f". The windows off the trend in (h) and (i), at {'/'.join(f'{v:g}' for v in speeds)} m/s ({where}; "
        f"peak-to-peak {span([x[0] for x in vals], '.2f', 'V')}, the {' and '.join(shapes)} above the others), are "
        f"not a larger cycle: there the path's own, slower u_r bends within the {measure.WIN:g} s window more than "
        f"the quadratic trend follows, and the detrend leaves {span([x[1] for x in vals], '.2f', 'V')} of it in the "
        "window (the peak-to-peak of u_r's one-period moving average about the quadratic); with that moving "
        f"average removed instead they read {span([x[2] for x in vals], '.2f', 'V')}, against "
        f"{span(rest, '.2f', 'V')} in the run's other windows"
    )


class Caption:
    """A kind's caption builder, called as the report does: ``.format(n=<path label>)``."""

    def __init__(self, build):
        self.build = build

    def format(self, n: str) -> str:
        return self.build(next(p for p, label in PATH_LABEL.items() if label == n))


CAPTIONS = {
    "paths_noneso": Caption(lambda traj: paths(traj, neso=False)),
    "paths_neso": Caption(lambda traj: paths(traj, neso=True)),
    "pose_errors": Caption(pose_errors),
    "velocity_errors": Caption(velocity_errors),
    "control": Caption(control),
}


def caption(number: int) -> str:
    traj, kind = FIGURES[number]
    return CAPTIONS[kind].build(traj)
