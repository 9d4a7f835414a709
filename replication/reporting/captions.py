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
from ..style import name
from . import floors as floors_mod
from . import measure
from .control_caption import control
from .figbase import BIN, HIRATE, PANEL, RESULTS, Runs, by_speed, hirate_text, span, window, window_fractions
from .pathplots import ZOOM_STEPS, ZOOMS, farthest, tight_drawn, width_text, zoom_half_width
from .timeseries import PEAK_BIN, time_axis_text

CAPTION_WORDS = 200  # a caption's longest; the long measurements are the table beside it
COINCIDE = 0.01  # [m] two paths closer than this at the same instant are drawn as one line at the panel's scale
# how the error figures draw the 1 kHz record (timeseries.peak_envelope, figbase.envelope)
ERRORS_DRAWN = (
    f"an error as its peak envelope (the largest |e| per {PEAK_BIN} ms, over a limit-cycle period: its size, not "
    f"its zero crossings), a speed as min-max envelopes over {BIN} ms"
)
UNIT = {"e_x": "m", "e_y": "m", "e_theta": "rad", "e_v": "m/s", "e_omega": "rad/s"}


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
        far = [v for v in drawn if not tight and proposed_farthest(d[v], scale)]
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


def proposed_farthest(distance: dict, scale: float) -> bool:
    """Whether This Paper's path is the farthest from the point (``distance`` [m] by strategy) at the digits
    the table prints (``scale``: 100 for cm, 2 decimals): a tie at that precision is no finding."""
    shown = {c: round(scale * x, 2) for c, x in distance.items()}
    return shown["proposed"] > max(x for c, x in shown.items() if c != "proposed")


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
    drawn = hirate_text(Runs(RESULTS, traj), ERRORS_DRAWN)
    text = (
        f"Pose errors |e_x|, |e_y|, |e_theta| in tracking the {PATH_LABEL[traj]} path: (a-c) NESO off, (d-f) on; "
        f"grey: the disturbance window; {drawn}. Log axes labelled every second decade, from "
        f"{floor:g} (the decade of this path's lowest settled pose error; lower values drawn at it) to twice each "
        f"row's peak; {time_axis_text(hi)}. Halving the step moves no settled pose error by more than "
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
    ]
    extra, on_floor = _before_window(traj, floor)
    rows += extra
    corner = bool(len(measure.corners(hi("proposed", hi.speeds()[-1], False))))
    drawn = hirate_text(Runs(RESULTS, traj), ERRORS_DRAWN)
    text = (
        "Velocity errors |e_v| = |v_c - v| [m/s] and |e_omega| = |omega_c - omega| [rad/s] (v_c, omega_c: the "
        "filtered kinematic commands, not v_ref"
        + (", so where v_c falls at a corner v follows it and e_v stays small" if corner else "")
        + f") and the speed v against v_ref (dotted) on the {PATH_LABEL[traj]} path: (a-c) NESO off, (d-f) "
        f"on; grey: the disturbance window; {drawn}; "
        f"{time_axis_text(hi)}. Outside "
        f"the window the errors of {len(g['step_set_runs'])} of this path's {g['runs']} runs sit on settled levels "
        f"that halving the step moves by more than {fl['factor']:g}x: they are the integrator's. The hatched band, "
        f"from {floor / 10:g} to {floor:g} (the decade above the highest of them), marks that "
        "numerical floor; lines inside it are pale, and the axes end at its bottom"
        + (". Before the window every |e_v| is on it (the table: why)" if on_floor else "")
    )
    return text, rows


def _before_window(traj: str, floor: float) -> tuple[list, bool]:
    """(rows, whether |e_v| stays on the numerical floor before the disturbance window for every strategy):
    |e_v(0)|, and if it stays there the largest |e_v| before the window and the start that makes e_v(0) zero."""
    runs = Runs(RESULTS, traj)
    rs = {c: [runs(c, v, n) for v in runs.speeds() for n in (False, True)] for c in STRATEGIES}
    before = {c: max(float(np.abs(r["e_v"][r["t"] < window(r)[0]]).max()) for r in rs[c]) for c in STRATEGIES}
    starts = [r for c in STRATEGIES for r in rs[c]]
    ev0 = [abs(float(r["e_v"][0])) for r in starts]
    v0 = max(abs(float(r["v"][0])) for r in starts)
    rows = [("|e_v(0)| [m/s] (the robot starts at rest: |v(0)| at most " + f"{v0:.1g} m/s)", span(ev0, ".2g"))]
    if max(before.values()) >= floor:
        return rows, False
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
    ], True


BUILDERS = {
    "paths_noneso": lambda traj: _paths(traj, neso=False),
    "paths_neso": lambda traj: _paths(traj, neso=True),
    "pose_errors": _pose_errors,
    "velocity_errors": _velocity_errors,
    "control": control,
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
