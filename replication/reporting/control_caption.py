"""The caption of the control-input figures (Figures 8, 13, 18) and the table of their measurements: the
peaks, the proposed law's limit cycle measured in the 1 kHz record and again at half the step (is it the law's
or the integrator's?), how its amplitude follows |e_y|, what the 100 Hz record reads, and on a path with
corners the spike and the kick after each corner.  Every number from the result files (measure.py)."""

from __future__ import annotations

import numpy as np

from ..paper import PATH_LABEL, STRATEGIES
from ..style import name
from . import measure
from .figbase import BIN, HIRATE, HIRATE_HALF, RESULTS, Runs, hirate_text, record_rate, span
from .timeseries import time_axis_text
from .voltages import U_SUPPLY, voltage_scale

GROWS = 1.2  # the oscillation "grows" when its last windows' peak-to-peak exceeds the first's by this factor
MOVES = 0.1  # halving the step "moves" f or the peak-to-peak when some window's changes by more than this share
WHOLE = 0.05  # a period is a whole number of steps when within this share of a step of one
OFF_TREND = 1.2  # a quadratic detrend reads a window this much above its cycle: the path's own u_r left in it


def control(traj: str) -> tuple[str, list]:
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
        (
            "(g-i) the windows, 1 s each",
            f"after {measure.TRANSIENT:g} s, outside the disturbance window, "
            f"{measure.AFTER_CORNER:g} s clear of corners",
        ),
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
    drawn = hirate_text(lo, f"as min-max envelopes over {BIN} ms")
    rate = record_rate(lo)
    text = (
        f"Armature voltages u_r, u_l on the {PATH_LABEL[traj]} path, (a-c) NESO off, (d-f) on, {drawn}; voltage "
        f"axes linear within +-{linear:g} V, logarithmic beyond (peaks drawn whole); {time_axis_text(hi)}; dashed: "
        f"the Qbot 2's +-{U_SUPPLY:g} V supply (not enforced). (g-i) This Paper's u_r oscillation per 1 s window "
        "of the settled run, NESO off (on: the same, the table); speeds by marker; amplitude: peak-to-peak about "
        "the one-period moving average; hollow: the same runs at h/2; grey in (g): frequencies of a whole number "
        "of steps per period. "
        + (
            "Neither f nor amplitude moves with the step: the cycle is the law's, not the integrator's. "
            if law
            else "f or the amplitude moves with the step: the cycle is at least partly the integrator's. "
        )
        + (
            "Its amplitude grows as |e_y| decays (i): Theorem 1's sig(.)^(1/2) terms have an unbounded slope at zero. "
            if grows
            else ""
        )
        + f"(j) 0.2 s of u_r at 1 kHz with the tables' {rate:g} Hz samples (hollow), "
        f"{span([rate / f_all.max(), rate / f_all.min()], '.1f')} a cycle" + _corner_text(traj, rows)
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
        f". (k) u_r's spike at a corner ({top:g} m/s, NESO off; dots: 1 ms samples); (l) the kick at e_theta's "
        "zero crossing, where Theorem 1's b2 sig(e_theta)^(1/2) in omega_c has unbounded slope, fed forward as "
        "omega_c's derivative"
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
