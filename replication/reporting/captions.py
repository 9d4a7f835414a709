"""Captions of Figures 4-18 and the tables of measurements beside them (REPORT.md Appendix F), one builder per
kind of figure (paper.FIGURE_KINDS), every number measured from the result files the figure is drawn from
(measure.py, floors.py), none typed.

``caption(number)`` gives a figure's caption: what is drawn and the finding, at most CAPTION_WORDS words;
``measurements(number)`` the measurements behind it, as (quantity, value) rows, which the report prints as
the figure's table.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from ..paper import FIGURES, PATH_LABEL, STRATEGIES
from ..style import FACTOR_MARKERS, MARKER_NAMES, name
from . import floors as floors_mod
from . import measure
from .figbase import HIRATE, HIRATE_HALF, PANEL, RESULTS, Runs, window, window_fractions
from .pathplots import ZOOM_STEPS, ZOOMS, farthest, tight_drawn, width_text, zoom_half_width
from .timeseries import LEFT, break_time
from .voltages import U_SUPPLY, voltage_scale

CAPTION_WORDS = 200  # a caption's longest; the measurements go to the figure's table
GROWS = 1.2  # the oscillation "grows" when its last windows' peak-to-peak exceeds the first's by this factor
COINCIDE = 0.01  # [m] two paths closer than this at the same instant are drawn as one line at the panel's scale
EARLY = 0.05  # a stretch where two paths part that starts before this fraction of the run is the start-up's
MOVES = 0.1  # halving the step "moves" f or the peak-to-peak when some window's changes by more than this share
WHOLE = 0.05  # a period is a whole number of steps when within this share of a step of one
OFF_TREND = 1.2  # a quadratic detrend reads a window this much above its cycle: the path's own u_r left in it
UNIT = {"e_x": "m", "e_y": "m", "e_theta": "rad", "e_v": "m/s", "e_omega": "rad/s"}


def number_of(traj: str, kind: str) -> int:
    return next(n for n, tk in FIGURES.items() if tk == (traj, kind))


def span(values, fmt: str = ".2g", unit: str = "") -> str:
    """'a' or 'a-b' (the range of values) with an optional unit."""
    lo, hi = min(values), max(values)
    text = f"{lo:{fmt}}" if f"{lo:{fmt}}" == f"{hi:{fmt}}" else f"{lo:{fmt}}-{hi:{fmt}}"
    return f"{text} {unit}".rstrip()


def by_speed(runs: Runs, values: dict, fmt: str, unit: str = "") -> str:
    """'a / b / c unit' over the path's speeds, in the panels' order."""
    return "/".join(f"{values[v]:{fmt}}" for v in runs.speeds()) + (f" {unit}" if unit else "")


def _time_axis_text(runs: Runs) -> str:
    breaks = sorted({break_time(runs(STRATEGIES[0], v, n)) for v in runs.speeds() for n in (False, True)})
    at = "/".join(f"{b:g}" for b in breaks)
    return (
        f"each time axis is broken at {at} s (slashes; the transient, or the time before the disturbance window, "
        f"left, {100 * LEFT:.0f} % of the width; both parts linear)"
    )


def _hirate_text() -> str:
    return (
        "drawn from the table runs recorded at 1 kHz (the same runs: same metrics as Tables 3-8), as min-max "
        "envelopes over 10 ms: the tables' 100 Hz record has 3-4 samples a cycle of the proposed law's limit cycle "
        "and aliases it into a band"
    )


# ------------------------------------------------------------------------------------------ paths
def _paths(traj: str, neso: bool) -> tuple[str, list]:
    runs, fine = Runs(RESULTS, traj), Runs(HIRATE, traj)
    vs = runs.speeds()
    win = window_fractions(runs("proposed", vs[0], neso))
    rows, far_text = [], []
    for k, (frac, _, tight) in enumerate(ZOOMS[traj], start=1):
        where = f"zoom {k} ({frac:g} T, {'inside' if win and win[0] <= frac <= win[1] else 'outside'} the window)"
        drawn = [v for v in vs if not tight or tight_drawn(fine, v, neso, frac)]
        if not drawn:
            rows.append((f"{where}, tighter", "no tighter than the zoom before it in any panel: not drawn"))
            continue
        rows.append(
            (
                f"{where}: width in " + "/".join(f"({PANEL[vs.index(v)]})" for v in drawn),
                "/".join(width_text(zoom_half_width(fine, v, neso, frac, tight)) for v in drawn),
            )
        )
        d = {v: measure.distances(fine, v, neso, frac) for v in drawn}
        scale, unit = (1000, "mm") if tight else (100, "cm")
        for c in STRATEGIES:
            if tight and any(farthest(fine, v, neso, frac) == c for v in drawn):
                rows.append((f"{where}: {name(c)}", "off the tight zoom's edge (the farthest)"))
                continue
            rows.append(
                (
                    f"{where}: {name(c)}'s path from the point [{unit}]",
                    "/".join(f"{scale * d[v][c]:.2f}" for v in drawn),
                )
            )
        far = [v for v in drawn if not tight and max(d[v], key=d[v].get) == "proposed"]
        if far:
            far_text.append(f"zoom {k} at {', '.join(f'{v:g}' for v in far)} m/s")
    rows += _under(runs, neso)
    back = []
    for v in vs:
        r = runs("proposed", v, neso)
        t, c0 = r["t"], r["theta"][0]
        along = (r["x"] - r["x"][0]) * np.cos(c0) + (r["y"] - r["y"][0]) * np.sin(c0)
        reverse = r["v"] < 0
        back.append((float(-along[t < 2.0].min()), float(t[reverse].max()) if reverse.any() else 0.0))
    rows.append(
        ("This Paper backs up at the start [m] (v < 0 until [s])", "/".join(f"{b[0]:.2f} ({b[1]:.2f})" for b in back))
    )
    text = (
        f"Tracking trajectories of the {PATH_LABEL[traj]} path {'with' if neso else 'without'} NESO at the three "
        "speeds (a-c); reference dotted, its arrowhead the direction of travel; black dot and the arrow beside it: "
        "start pose and heading. Lines are drawn widest first (Group 2 under Group 1 under This Paper) so that a "
        "line under another shows on both sides of it. Numbered insets zoom on the reference point (+) at a "
        "fraction of the run, on a side of the path, never at a corner; they are drawn from the same runs "
        f"recorded at 1 kHz, with the same width with and without NESO, never narrower than {ZOOM_STEPS} sample "
        "steps; distances are from the point to the nearest point of each path, between samples too. "
        + (
            f"This Paper's robot is the farthest from the reference at {'; '.join(far_text)}, although the paper "
            "claims it tracks most precisely. "
            if far_text
            else ""
        )
        + f"It first backs up, by up to {max(b[0] for b in back):.2f} m: with the command filter started on the "
        "kinematic law's V_c(0) (D-INIT) its v_c turns negative while e_y is large; started at rest "
        "(reading.filter_start=rest) it does not reverse. Zoom widths and distances: the table below"
    )
    return text, rows


def _under(runs: Runs, neso: bool) -> list:
    """Where the widest line (drawn first) runs under the next one: the share of the run they stay within
    COINCIDE of each other at the same instant, where they part, and by how much at most."""
    a, b = STRATEGIES[0], STRATEGIES[1]
    vs = runs.speeds()
    ap = {v: measure.apart(runs, v, neso, a, b, COINCIDE) for v in vs}
    parted = []
    for v in vs:
        st = ap[v]["stretches"]
        parted.append(", ".join(f"{s[0]:.2f}-{s[1]:.2f}" for s in st) or "nowhere")
    return [
        (
            f"{name(a)} within {100 * COINCIDE:g} cm of {name(b)} (same instant) [% of the run]",
            by_speed(runs, {v: 100 * ap[v]["share"] for v in vs}, ".0f"),
        ),
        (f"{name(a)} and {name(b)} farther apart [fractions of the run]", " / ".join(parted)),
        (
            f"{name(a)} and {name(b)}: largest distance [cm] (at [T])",
            "/".join(f"{100 * ap[v]['max']:.1f} ({ap[v]['at']:.2f})" for v in vs),
        ),
    ]


# ------------------------------------------------------------------------------------------ time series
def _pose_errors(traj: str) -> tuple[str, list]:
    hi = Runs(HIRATE, traj)
    fl = floors_mod.load()
    g = fl["paths"][traj]["pose"]
    floor, numerical = floors_mod.plot_floor(fl, "pose", traj)
    assert not numerical, "a pose-error level is set by the step: the caption needs a band"
    low = g["lowest_level"]
    shares = {(v, n): measure.largest_share(hi, v, n) for n in (False, True) for v in hi.speeds()}
    rows = [
        ("axes' floor (the decade of the lowest settled level)", f"{floor:g}"),
        (
            f"lowest settled level (median over the last {100 * (1 - fl['settled_from']):.0f} % of a run)",
            f"{low['signal']} of {name(low['strategy'])}, {low['speed']:g} m/s, NESO "
            f"{'on' if low['neso'] else 'off'}: {low['level']:.2g} {UNIT[low['signal']]}",
        ),
        (
            f"largest settled change when the step is halved ({fl['step']:g} -> {fl['half_step']:g} s)",
            (f"below {fl['factor']:g}x in every run"),
        ),
    ] + [
        (
            f"This Paper's |e_y| the largest of the three after {measure.TRANSIENT:g} s, NESO {'on' if n else 'off'}",
            (by_speed(hi, {v: 100 * shares[(v, n)] for v in hi.speeds()}, ".0f", "% of the time")),
        )
        for n in (False, True)
    ]
    text = (
        f"Pose errors |e_x|, |e_y|, |e_theta| in tracking the {PATH_LABEL[traj]} path: (a-c) without NESO, (d-f) "
        f"with NESO; grey: the disturbance window; {_hirate_text()}. Log axes labelled every second decade, from "
        f"{floor:g} (the decade of this path's lowest settled pose error; lower values drawn at it) to twice each "
        f"row's peak; {_time_axis_text(hi)}. Halving the step moves no settled pose error by more than "
        f"{fl['factor']:g}x: nothing drawn is the integrator's. After {measure.TRANSIENT:g} s This Paper's |e_y| is "
        f"the largest of the three for {span([100 * s for s in shares.values()], '.0f', '%')} of the time (by "
        "panel): Theorem 1 has no predefined-time term in e_y, which converges only asymptotically (section 6)"
    )
    return text, rows


def _velocity_errors(traj: str) -> tuple[str, list]:
    fl = floors_mod.load()
    g = fl["paths"][traj]["velocity"]
    floor, numerical = floors_mod.plot_floor(fl, "velocity", traj)
    assert numerical, "no velocity-error level is set by the step: the caption describes a band that is not drawn"
    hi = Runs(HIRATE, traj)
    ripple = [
        p for v in hi.speeds() for n in (False, True) for p in measure.oscillation(hi("proposed", v, n), "v")["pp"]
    ]
    per = g["highest_step_set_per_strategy"]
    rows = [
        (
            f"runs whose settled level moves by more than {fl['factor']:g}x at h/2",
            f"{len(g['step_set_runs'])} of {g['runs']}",
        ),
        *(
            (
                f"{name(c)}: highest such level at h -> h/2 [m/s or rad/s]",
                f"{per[c]['level']:.2g} -> {per[c]['level_half']:.2g}",
            )
            for c in STRATEGIES
            if per.get(c)
        ),
        ("hatched band (numerical floor)", f"{floor / 10:g} to {floor:g}"),
        ("This Paper's oscillation in v, peak to peak (1 kHz record)", span(ripple, ".2g", "m/s")),
    ] + _before_window(traj, floor)
    corner = bool(len(measure.corners(hi("proposed", hi.speeds()[-1], False))))
    text = (
        "Velocity errors |e_v| = |v_c - v| [m/s] and |e_omega| = |omega_c - omega| [rad/s] (v_c, omega_c: the "
        "kinematic law's filtered commands, not v_ref"
        + (", so where v_c falls at a corner v follows it and e_v stays small" if corner else "")
        + f") and the speed v against v_ref (dotted) in tracking the {PATH_LABEL[traj]} path: (a-c) without "
        f"NESO, (d-f) with NESO; grey: the disturbance window; {_hirate_text()}; {_time_axis_text(hi)}. Outside "
        f"the window the errors of {len(g['step_set_runs'])} of this path's {g['runs']} runs sit on settled levels "
        f"that halving the step moves by more than {fl['factor']:g}x: they are the integrator's. The hatched band, "
        f"from {floor / 10:g} to {floor:g} (the decade above the highest of them on this path), marks that "
        "numerical floor; lines inside it are pale, and the axes end at its bottom"
    )
    return text, rows


def _before_window(traj: str, floor: float) -> list:
    """Why |e_v| stays on the numerical floor before the disturbance window, if it does for every strategy:
    the largest |e_v| before the window against the floor, and the start that makes e_v(0) zero."""
    runs = Runs(RESULTS, traj)
    rs = {c: [runs(c, v, n) for v in runs.speeds() for n in (False, True)] for c in STRATEGIES}
    before = {c: max(float(np.abs(r["e_v"][r["t"] < window(r)[0]]).max()) for r in rs[c]) for c in STRATEGIES}
    starts = [r for c in STRATEGIES for r in rs[c]]
    ev0 = [abs(float(r["e_v"][0])) for r in starts]
    v0 = max(abs(float(r["v"][0])) for r in starts)
    rows = [("|e_v(0)| [m/s] (the robot starts at rest: |v(0)| at most " + f"{v0:.1g} m/s)", span(ev0, ".2g"))]
    if max(before.values()) >= floor:
        return rows
    eth0 = [float(r["e_theta"][0]) for r in starts]
    cos0 = [abs(float(r["v_ref"][0] * np.cos(r["e_theta"][0]))) for r in starts]
    assert np.allclose(ev0, cos0, rtol=1e-6, atol=0), "e_v(0) is not v_ref cos e_theta(0): the table's reason"
    assert np.allclose(np.cos(eth0), 0, atol=1e-9), "the start is not at right angles to the reference"
    return rows + [
        (
            "largest |e_v| before the window [m/s], on the floor for every strategy",
            "; ".join(f"{name(c)} {before[c]:.2g}" for c in STRATEGIES),
        ),
        (
            "why: the start is on the reference at right angles to it (e_theta(0) [rad])",
            f"{span(eth0, '.2f')}: every law's v_c starts at v_ref cos e_theta(0), zero to rounding, and nothing "
            "drives e_v before the window",
        ),
    ]


# ------------------------------------------------------------------------------------------ voltages
def _control(traj: str) -> tuple[str, list]:
    hi, lo = Runs(HIRATE, traj), Runs(RESULTS, traj)
    vs = hi.speeds()
    linear, _ = voltage_scale(hi)
    rows = []
    for k, (neso, v) in enumerate((n, v) for n in (False, True) for v in vs):
        p = {c: max(float(np.abs(hi(c, v, neso)[ch]).max()) for ch in ("u_r", "u_l")) for c in STRATEGIES}
        rows.append(
            (
                f"({'abcdef'[k]}) peak max(|u_r|, |u_l|) [V], " + "/".join(name(c) for c in STRATEGIES),
                "/".join(f"{p[c]:.0f}" for c in STRATEGIES),
            )
        )
    osc = {v: measure.oscillation(hi("proposed", v, False)) for v in vs}
    osc_on = {v: measure.oscillation(hi("proposed", v, True)) for v in vs}
    f_all = np.concatenate([o["f"] for o in osc.values()])
    first = [o["pp"][0] for o in osc.values() if o["pp"].size]
    last = [o["pp"][-1] for o in osc.values() if o["pp"].size]
    ey = np.concatenate([o["e_y"] for o in osc.values()])
    pp = np.concatenate([o["pp"] for o in osc.values()])
    r = float(np.corrcoef(np.log(ey), np.log(pp))[0, 1]) if pp.size > 2 else float("nan")
    h = lo("proposed", vs[0], False).config["sim"]["step"]
    whole = _whole_steps(f_all, h)
    half_rows, law = _at_half_step(traj, osc)
    df = dpp = 0.0
    for v in vs:
        ia, ib = measure.paired(osc[v], osc_on[v])
        df = max(df, float(np.abs(osc[v]["f"][ia] - osc_on[v]["f"][ib]).max(initial=0)))
        dpp = max(dpp, float(np.abs(osc[v]["pp"][ia] - osc_on[v]["pp"][ib]).max(initial=0)))
    grows = np.median(last) > GROWS * np.median(first)
    top = vs[-1]
    r_top = lo("proposed", top, False)
    at = (r_top["t"] >= 0.85 * r_top["t"][-1]) & (r_top["t"] < 0.85 * r_top["t"][-1] + measure.WIN)
    detrend = [(o["pp_detrend"], o["pp"]) for o in osc.values()]
    off = int(sum(np.count_nonzero(a > OFF_TREND * b) for a, b in detrend))
    rows += [
        ("(g) frequency of the cycle, without NESO", span(f_all, ".1f", "Hz")),
        (f"(g) windows whose period is a whole number of steps (h = {h:g} s)", f"{100 * whole:.0f} %"),
        *half_rows,
        (
            "(h) peak-to-peak about the one-period mean, first -> last window",
            (f"{span(first, '.2f', 'V')} -> {span(last, '.2f', 'V')}"),
        ),
        ("(i) correlation of log peak-to-peak with log median |e_y| over the windows", f"{r:.2f}"),
        ("with NESO (not drawn): largest difference from the same window without NESO", f"{df:.2f} Hz, {dpp:.2f} V"),
        (
            f"windows where a quadratic detrend would read more than {OFF_TREND:g}x the cycle (the path's own u_r)",
            f"{off} of {pp.size}",
        ),
        (
            f"(j) {top:g} m/s, 1 s from 0.85 T: mean crossings of the 100 Hz record / its spectrum / 1 kHz",
            (
                f"{measure.crossing_count(r_top):.1f} / "
                f"{measure.dominant_frequency(r_top['t'][at], r_top['u_r'][at]):.1f}"
                f" / {span(osc[top]['f'][-2:], '.1f')} Hz"
            ),
        ),
    ]
    text = (
        f"Armature voltages u_r, u_l of the three strategies on the {PATH_LABEL[traj]} path, (a-c) without NESO, "
        f"(d-f) with NESO, {_hirate_text()}; the voltage axes are linear within +-{linear:g} V and logarithmic "
        f"beyond (start and corner peaks drawn whole); {_time_axis_text(hi)}; dashed: the Qbot 2's "
        f"+-{U_SUPPLY:g} V supply, not enforced in the paper's runs. (g-i) This Paper's oscillation of u_r per 1 s "
        f"window after {measure.TRANSIENT:g} s, outside the disturbance window and {measure.AFTER_CORNER:g} s clear "
        f"of corners, without NESO (with NESO every window reads the same to {df:.2f} Hz and {dpp:.2f} V), speeds "
        f"by marker ({', '.join(MARKER_NAMES[FACTOR_MARKERS[k]] for k in range(len(vs)))}); amplitude: the "
        "peak-to-peak about u_r's one-period moving average; hollow: the same runs at h/2; grey lines in (g): "
        "the frequencies whose period is a whole number of steps. "
        + (
            "Neither f nor the amplitude moves with the step: the limit cycle is the law's, not the integrator's. "
            if law
            else "f or the amplitude moves with the step: the cycle is at least partly the integrator's. "
        )
        + (
            "Its amplitude grows as |e_y| decays (i): Theorem 1's sig(.)^(1/2) terms have an unbounded slope at zero. "
            if grows
            else ""
        )
        + "(j) 0.2 s of u_r at 1 kHz with the tables' 100 Hz samples (hollow), 3-4 a cycle"
        + _corner_text(traj, rows)
    )
    return text, rows


def _corner_text(traj: str, rows: list) -> str:
    """(k), (l): the corner spikes and the kick after them (rows appended to ``rows``), or '' on a path
    without corners."""
    hi, lo = Runs(HIRATE, traj), Runs(RESULTS, traj)
    vs = hi.speeds()
    top = vs[-1]
    if not measure.corner_spikes(hi("proposed", top, False)):
        return ""
    allp = {c: [s for v in vs for n in (False, True) for s in measure.corner_spikes(hi(c, v, n))] for c in STRATEGIES}
    lo_peaks = [abs(s["peak"]) for v in vs for n in (False, True) for s in measure.corner_spikes(lo("proposed", v, n))]
    prop = allp["proposed"]
    kicks = [s for s in prop if "kick" in s]
    rows += [
        *(
            (f"(k) corner peaks of |u_r|, {name(c)}", span([abs(s["peak"]) for s in allp[c]], ".0f", "V"))
            for c in STRATEGIES
        ),
        ("(k) This Paper's corner peaks in the 100 Hz record", span(lo_peaks, ".0f", "V")),
        (
            "(k) This Paper: peak after the corner / width at half height / above 12 V",
            (
                f"{span([1e3 * s['t_peak'] for s in prop], '.0f')} / {span([1e3 * s['width'] for s in prop], '.0f')} / "
                f"{span([1e3 * s['above'] for s in prop], '.0f')} ms"
            ),
        ),
        (
            "(l) the second kick off its surroundings / after the corner / from e_theta's zero",
            (
                f"{span([abs(s['kick_dev']) for s in kicks], '.1f', 'V')} / "
                f"{span([s['t_kick'] for s in kicks], '.2f', 's')} / "
                f"{span([1e3 * abs(s['t_kick'] - s['t_zero']) for s in kicks], '.0f', 'ms')}"
            ),
        ),
    ]
    return (
        f". (k) The spike of u_r at a corner ({top:g} m/s, without NESO; dots: the 1 ms samples), (l) the kick that "
        "follows at e_theta's zero crossing: Theorem 1's omega_c holds b2 sig(e_theta)^(1/2), whose slope is "
        "unbounded there, and the dynamic law feeds the derivative of omega_c forward"
    )


def _whole_steps(f, step: float) -> float:
    """Share of the windows whose period 1/f is a whole number of integration steps (to WHOLE of a step)."""
    period = 1 / np.asarray(f) / step
    return float(np.mean(np.abs(period - np.round(period)) < WHOLE))


def _at_half_step(traj: str, osc: dict) -> tuple[list, bool]:
    """The oscillation measured again in the same runs at h/2 (recorded at 1 kHz too), window by window: do
    f and the peak-to-peak move with the step (the integrator's cycle) or not (the law's)?  (rows, the
    cycle is the law's)."""
    half = Runs(HIRATE_HALF, traj)
    h2 = half("proposed", half.speeds()[0], False).config["sim"]["step"]
    f_h, f_h2, pp_h, pp_h2 = [], [], [], []
    for v, o in osc.items():
        o2 = measure.oscillation(half("proposed", v, False))
        ia, ib = measure.paired(o, o2)
        f_h += list(o["f"][ia])
        f_h2 += list(o2["f"][ib])
        pp_h += list(o["pp"][ia])
        pp_h2 += list(o2["pp"][ib])
    f_h, f_h2, pp_h, pp_h2 = map(np.asarray, (f_h, f_h2, pp_h, pp_h2))
    df, dpp = np.abs(f_h2 - f_h), np.abs(pp_h2 / pp_h - 1)
    moved = max(float((df / f_h).max()), float(dpp.max()))
    rows = [
        (f"at h/2 = {h2:g} s (hollow): f / peak-to-peak", f"{span(f_h2, '.1f', 'Hz')} / {span(pp_h2, '.2f', 'V')}"),
        (
            f"moved by halving the step, over the {f_h.size} windows both runs share: f, largest (median)",
            (f"{df.max():.2f} Hz ({np.median(df):.2f} Hz)"),
        ),
        (
            "moved by halving the step: peak-to-peak, largest (median)",
            (f"{100 * dpp.max():.1f} % ({100 * np.median(dpp):.1f} %)"),
        ),
        (
            "windows whose period is a whole number of steps at h/2 (by chance: " + f"{200 * WHOLE:.0f} %)",
            (f"{100 * _whole_steps(f_h2, h2):.0f} %"),
        ),
    ]
    return rows, moved <= MOVES


BUILDERS = {
    "paths_noneso": lambda traj: _paths(traj, neso=False),
    "paths_neso": lambda traj: _paths(traj, neso=True),
    "pose_errors": _pose_errors,
    "velocity_errors": _velocity_errors,
    "control": _control,
}


@cache
def _built(number: int) -> tuple[str, list]:
    traj, kind = FIGURES[number]
    text, rows = BUILDERS[kind](traj)
    words = len(text.split())
    assert words <= CAPTION_WORDS, f"Figure {number}'s caption has {words} words (at most {CAPTION_WORDS})"
    return text, rows


def caption(number: int) -> str:
    """Figure ``number``'s caption (what is drawn and the finding)."""
    return _built(number)[0]


def measurements(number: int) -> list[tuple[str, str]]:
    """The measurements behind Figure ``number``'s caption: (quantity, value) rows."""
    return _built(number)[1]
