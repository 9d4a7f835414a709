"""Measurements that Figures 4-18 draw and their captions state, from result files only: the proposed
law's voltage oscillation (frequency and peak-to-peak per window of the 1 kHz record), the voltage spikes at
the square's corners (peak, width, the second kick), the distance of each robot's path from the reference at
a zoomed instant (point to segment), and how much of a run the proposed law's |e_y| is the largest of the
three."""

from __future__ import annotations

import numpy as np

from ..engine.result import SimResult
from ..paper import STRATEGIES
from .figbase import window

TRANSIENT = 5.0  # [s] the initial transient: expanded on the time axes, left out of the oscillation windows
WIN = 1.0  # [s] length (and hop) of the windows the oscillation is measured in
AFTER_CORNER = 1.5  # [s] left out after each corner of the reference (the spike and the kick that follows)
F_MIN = 2.0  # [Hz] lowest frequency taken for the oscillation (slower: the trend within a window)


def corners(r: SimResult) -> np.ndarray:
    """The instants [s] where the reference heading steps (the square's corners), the run's end excluded."""
    t, th = r["t"], np.unwrap(r["theta_ref"])  # a heading that wraps at +-pi does not step
    i = np.flatnonzero(np.abs(np.diff(th)) > 1.0) + 1
    return t[i][t[i] < t[-1] - 1e-9]


def _detrended(t, u):
    """u minus its quadratic trend over the window (so that the window's slow drift is not the cycle)."""
    return u - np.polyval(np.polyfit(t - t[0], u, 2), t - t[0])


def dominant_frequency(t, u) -> float:
    """[Hz] the spectral peak of u over the window, above F_MIN (Hann window, parabolic interpolation)."""
    x = _detrended(t, u) * np.hanning(t.size)
    spec = np.abs(np.fft.rfft(x))
    f = np.fft.rfftfreq(t.size, float(np.median(np.diff(t))))
    k = int(np.argmax(np.where(f >= F_MIN, spec, 0)))
    if 0 < k < spec.size - 1:
        a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
        k = k + 0.5 * (a - c) / (a - 2 * b + c)
    return float(k * (f[1] - f[0]))


def slow_left(t, u, f: float) -> tuple[float, float]:
    """(what the quadratic detrend leaves of u's slow part, the cycle's peak-to-peak without it) over the
    window [same unit as u]: the peak-to-peak of u's moving average over one period 1/f minus the quadratic
    trend, and of u minus that moving average; both one period clear of the window's ends."""
    k = max(1, int(round(1 / f / float(np.median(np.diff(t))))))
    mean = np.convolve(u, np.ones(k) / k, mode="same")
    inner = slice(k, u.size - k)
    trend = u - _detrended(t, u)
    return float(np.ptp((mean - trend)[inner])), float(np.ptp((u - mean)[inner]))


def oscillation(r: SimResult, name: str = "u_r") -> dict[str, np.ndarray]:
    """Per window of WIN s after the transient, outside the disturbance window and AFTER_CORNER s clear of
    each corner: mid time [s], frequency [Hz] (the spectral peak about the quadratic trend), peak-to-peak
    ``pp`` [V] of ``name`` about its one-period moving average (the cycle alone: slow_left) and median
    |e_y| [m]; ``pp_detrend``, the peak-to-peak about the quadratic trend, and ``slow``, how much of the
    path's own, slower ``name`` that detrend leaves in the window (slow_left)."""
    t, u = r["t"], r[name]
    w = window(r)
    cs = corners(r)
    out = {"t": [], "f": [], "pp": [], "e_y": [], "slow": [], "pp_detrend": []}
    for t0 in np.arange(TRANSIENT, t[-1] - WIN + 1e-9, WIN):
        t1 = t0 + WIN
        if w and t1 > w[0] and t0 < w[1]:
            continue
        if any(t1 > c and t0 < c + AFTER_CORNER for c in cs):
            continue
        m = (t >= t0) & (t < t1)
        out["t"].append(t0 + WIN / 2)
        out["f"].append(dominant_frequency(t[m], u[m]))
        out["pp_detrend"].append(float(np.ptp(_detrended(t[m], u[m]))))
        out["e_y"].append(float(np.median(np.abs(r["e_y"][m]))))
        slow, cycle = slow_left(t[m], u[m], out["f"][-1])
        out["slow"].append(slow)
        out["pp"].append(cycle)
    return {k: np.asarray(v) for k, v in out.items()}


def paired(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Indices (ia, ib) of the windows two oscillation() results share (same mid time): the same run at
    two steps can leave out a different window next to a corner (the corner found one sample apart)."""
    ia, ib = np.nonzero(np.isclose(a["t"][:, None], b["t"][None, :], rtol=0, atol=1e-6))
    return ia, ib


def crossing_count(r: SimResult, name: str = "u_r", at: float = 0.85) -> float:
    """[Hz] what the former figures read from the 100 Hz record: half the crossings of the mean per second
    over WIN s from ``at`` T."""
    t = r["t"]
    m = (t >= at * t[-1]) & (t < at * t[-1] + WIN)
    d = r[name][m] - r[name][m].mean()
    return np.count_nonzero(np.diff(np.signbit(d))) / 2 / (t[m][-1] - t[m][0])


def corner_spikes(r: SimResult, name: str = "u_r", limit: float = 12.0) -> list[dict]:
    """Per corner tc: the spike's signed peak [V] and its time after tc [s], its width at half the peak
    [s], the time |u| stays above ``limit`` within AFTER_CORNER [s]; the first zero crossing of e_theta
    after tc [s] and the kick of u there (the largest |u - local median| within 50 ms of it) [V, s]."""
    t, u, eth = r["t"], r[name], r["e_theta"]
    dt = float(np.median(np.diff(t)))
    out = []
    for tc in corners(r):
        m = (t >= tc - 0.05) & (t < tc + AFTER_CORNER)
        tt, uu = t[m], u[m]
        i = int(np.argmax(np.abs(uu)))
        half = np.abs(uu) >= 0.5 * abs(uu[i])
        lo, hi = i, i
        while lo > 0 and half[lo - 1]:
            lo -= 1
        while hi < half.size - 1 and half[hi + 1]:
            hi += 1
        after = (t > tc + 0.02) & (t < tc + AFTER_CORNER)
        z = np.flatnonzero(after[1:] & (np.signbit(eth[1:]) != np.signbit(eth[:-1]))) + 1
        kick = {}
        if z.size:
            tz = t[z[0]]
            near = (t >= tz - 0.05) & (t <= tz + 0.05)
            dev = u[near] - np.median(u[(t >= tz - 0.1) & (t <= tz + 0.1)])
            k = int(np.argmax(np.abs(dev)))
            kick = {"t_zero": tz - tc, "kick": float(u[near][k]), "kick_dev": float(dev[k]), "t_kick": t[near][k] - tc}
        out.append(
            {
                "tc": float(tc),
                "peak": float(uu[i]),
                "t_peak": float(tt[i] - tc),
                "width": (hi - lo + 1) * dt,
                "above": float(np.count_nonzero(np.abs(uu) > limit) * dt),
            }
            | kick
        )
    return out


def point_to_path(px: float, py: float, x, y) -> float:
    """[m] the distance of the point (px, py) from the polyline through (x, y): the nearest point of any of
    its segments, not of its samples (a robot passing between two samples is as near as it passed)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size == 1:
        return float(np.hypot(x[0] - px, y[0] - py))
    ax, ay, dx, dy = x[:-1], y[:-1], np.diff(x), np.diff(y)
    L2 = dx * dx + dy * dy
    s = np.clip(np.divide((px - ax) * dx + (py - ay) * dy, L2, out=np.zeros_like(L2), where=L2 > 0), 0.0, 1.0)
    return float(np.hypot(ax + s * dx - px, ay + s * dy - py).min())


def reference_point(runs, v: float, neso: bool, frac: float) -> tuple[float, float]:
    """[m] the reference's position at ``frac`` of the run."""
    ref = runs(STRATEGIES[-1], v, neso)
    i = int(frac * (ref["t"].size - 1))
    return float(ref["x_ref"][i]), float(ref["y_ref"][i])


def distances(runs, v: float, neso: bool, frac: float, around: float = 0.05) -> dict[str, float]:
    """[m] per strategy: how far its path passes from the reference point at ``frac`` of the run (the
    nearest point of its path, between samples too, within ``around`` of the run either side: the
    cross-track distance)."""
    cx, cy = reference_point(runs, v, neso, frac)
    out = {}
    for c in STRATEGIES:
        r = runs(c, v, neso)
        f = r["t"] / r["t"][-1]
        m = (f >= frac - around) & (f <= frac + around)
        out[c] = point_to_path(cx, cy, r["x"][m], r["y"][m])
    return out


def sample_step(runs, v: float, neso: bool, frac: float, around: float = 0.05) -> float:
    """[m] the longest step between consecutive samples of any strategy's path within ``around`` of
    ``frac``: the finest detail the record resolves there."""
    out = 0.0
    for c in STRATEGIES:
        r = runs(c, v, neso)
        f = r["t"] / r["t"][-1]
        m = (f >= frac - around) & (f <= frac + around)
        out = max(out, float(np.hypot(np.diff(r["x"][m]), np.diff(r["y"][m])).max()))
    return out


def largest_share(runs, v: float, neso: bool, name: str = "e_y", who: str = "proposed") -> float:
    """Share of the run after TRANSIENT in which ``who``'s |name| is the largest of the strategies'."""
    rs = {c: runs(c, v, neso) for c in STRATEGIES}
    t = rs[who]["t"]
    m = t >= TRANSIENT
    mine = np.abs(rs[who][name][m])
    others = np.max([np.abs(r[name][m]) for c, r in rs.items() if c != who], axis=0)
    return float(np.mean(mine > others))


def apart(runs, v: float, neso: bool, a: str, b: str, within: float, merge: float = 0.05) -> dict:
    """How far the paths of strategies a and b are apart at the same instant: the share of the run they stay
    within ``within`` [m] of each other, the largest distance [m] and when (fraction of the run), and the
    stretches (fractions of the run; gaps shorter than ``merge`` closed) where they are farther apart."""
    ra, rb = runs(a, v, neso), runs(b, v, neso)
    d = np.hypot(ra["x"] - rb["x"], ra["y"] - rb["y"])
    f = ra["t"] / ra["t"][-1]
    edges = np.flatnonzero(np.diff(np.r_[0, (d >= within).astype(int), 0]))
    stretches: list[list[float]] = []
    for s, e in zip(edges[::2], edges[1::2]):
        lo, hi = float(f[s]), float(f[e - 1])
        if stretches and lo - stretches[-1][1] < merge:
            stretches[-1][1] = hi
        else:
            stretches.append([lo, hi])
    k = int(np.argmax(d))
    return {"share": float(np.mean(d < within)), "max": float(d[k]), "at": float(f[k]), "stretches": stretches}
