"""Evaluation metrics of Section 4 (eq. 44), with the square root the extraction dropped:

    RMS_xy    = sqrt( (1/T_sim) Int_0^T_sim (x_e^2 + y_e^2) dt )
    RMS_theta = sqrt( (1/T_sim) Int_0^T_sim theta_e^2 dt )

x_e^2 + y_e^2 is the same in the world and the robot frame (R of (14) is a rotation), so e_x^2 + e_y^2 is
used; theta_e is the wrapped heading error.  The integrals are accumulated by the simulation at every
integration step (trapezoid rule); ``rms_of_signal`` recomputes them from recorded samples.

The disturbance window of a run and the RMS over parts of it (from the recorded running integrals).

Settling time (one definition for the theory checks, the claims and the studies): the first recorded time
after which |y| <= tol holds to the end of the record; 0 if it always holds, ``inf`` ("never") if the last
sample is still outside.
"""

from __future__ import annotations

import math

import numpy as np


def rms(integral_of_square: float, T: float) -> float:
    """sqrt(Int e^2 dt / T)."""
    return math.sqrt(integral_of_square / T)


def rms_of_signal(t: np.ndarray, *components: np.ndarray) -> float:
    """RMS over [t0, t_end] of the Euclidean norm of the given error components (trapezoid rule)."""
    sq = sum(np.asarray(c, float) ** 2 for c in components)
    return rms(float(np.trapezoid(sq, t)), float(t[-1] - t[0]))


def settle_time(t: np.ndarray, y: np.ndarray, tol: float) -> float:
    """Time [s] after which |y| <= tol to the end of the record (0 if always, inf if never)."""
    above = np.nonzero(np.abs(y) > tol)[0]
    if above.size == 0:
        return 0.0
    return math.inf if above[-1] == y.size - 1 else float(t[above[-1] + 1])


def disturbance_window(d, duration: float, when_off: bool = False) -> tuple[float, float]:
    """[t1, t2) [s] of the disturbance block ``d`` (DisturbanceParams or its config mapping) in a run of
    ``duration`` [s]: t1, t2 are fractions of the run (window = "fraction") or seconds (window = "seconds"),
    clipped to the run; (0, 0) when the disturbance is off, unless ``when_off`` (where it would be)."""
    get = d.get if hasattr(d, "get") else lambda k, default=None: getattr(d, k, default)
    if not (get("enabled", True) or when_off):
        return 0.0, 0.0
    scale = duration if get("window", "fraction") == "fraction" else 1.0
    return min(get("t1") * scale, duration), min(get("t2") * scale, duration)


def interval_rms(t: np.ndarray, integral: np.ndarray, intervals) -> float:
    """RMS over the union of disjoint intervals [a, b) from a recorded running integral Int e^2 dt sampled at
    t (the integrator's int_e_*2 signals: exact between records, linear between samples); nan if empty."""
    total = length = 0.0
    for a, b in intervals:
        a, b = max(a, t[0]), min(b, t[-1])
        if b > a:
            total += float(np.interp(b, t, integral) - np.interp(a, t, integral))
            length += b - a
    return math.sqrt(max(total, 0.0) / length) if length > 0 else math.nan


def excursion(s: dict) -> dict:
    """How far a run strayed (``s``: its recorded signals): the largest and the final position error [m],
    the largest |v| [m/s], and the path's half extent R [m] (half the larger side of the reference's bounding
    box: the circle's radius).  A run whose error ever exceeds R has left the path; its RMS then measures the
    excursion, not tracking."""
    e = np.hypot(s["e_x"], s["e_y"])
    half = 0.5 * max(np.ptp(s["x_ref"]), np.ptp(s["y_ref"]))
    return {"e_max": float(e.max()), "e_end": float(e[-1]), "v_peak": float(np.abs(s["v"]).max()), "path_R": half}
