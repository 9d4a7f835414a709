"""Captions of Figures 4-18, one builder per kind of figure (paper.FIGURE_KINDS), every number measured from
the result files the figure is drawn from (measure.py, floors.py), none typed.

``caption(number)`` gives a figure's caption; ``CAPTIONS[kind].format(n=<path label>)`` the same, for the
report's call by kind and path label.
"""

from __future__ import annotations

import numpy as np

from ..paper import FIGURES, PATH_LABEL, STRATEGIES
from ..style import name
from . import floors as floors_mod
from . import measure
from .figbase import HIRATE, RESULTS, Runs, window_fractions
from .pathplots import ZOOMS, zoom_half_width
from .timeseries import EXPANDED
from .voltages import U_SUPPLY

GROWS = 1.2  # the oscillation "grows" when its last windows' peak-to-peak exceeds the first's by this factor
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
    for k, (frac, _) in enumerate(ZOOMS[traj], start=1):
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
        + ". Open circle and the arrow beside it: start pose and heading; arrowhead on the reference: direction of "
        f"travel. The proposed robot first backs up, by {span([b[0] for b in back], '.2f', 'm')} (v < 0 until "
        f"{span([b[1] for b in back], '.2f', 's')}): with the command filter started on the kinematic law's V_c(0) "
        "(D-INIT) its v_c turns negative (z integrates -k2 atan(e_y) while e_y is large) and the dynamic law "
        "follows; started at rest (reading.filter_start=rest) it does not reverse"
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
    period = 1 / f_all / lo("proposed", vs[0], False).config["sim"]["step"]
    whole = float(np.mean(np.abs(period - np.round(period)) < 0.05))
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
        + (
            f"Its peak-to-peak grows from {span(first, '.2f', 'V')} in the first window to {span(last, '.2f', 'V')} in "
            f"the last as |e_y| decays (i; correlation of log peak-to-peak with log |e_y| over the windows {r:.2f}): "
            "Theorem 1's sig(.)^(1/2) terms have an unbounded slope at zero, and the smaller the input k2 atan(e_y), "
            "the nearer zero e_x and e_theta stay"
            if np.median(last) > GROWS * np.median(first)
            else f"Its peak-to-peak stays at {span(pp, '.2f', 'V')} while |e_y| stays at {span(ey, '.1g', 'm')} (i)"
        )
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
