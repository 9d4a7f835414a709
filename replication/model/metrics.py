"""Evaluation metrics of Section 4 (eq. 44), with the square root the extraction dropped:

    RMS_xy    = sqrt( (1/T_sim) Int_0^T_sim (x_e^2 + y_e^2) dt )
    RMS_theta = sqrt( (1/T_sim) Int_0^T_sim theta_e^2 dt )

x_e^2 + y_e^2 is the same in the world and the robot frame (R of (14) is a rotation), so e_x^2 + e_y^2 is
used; theta_e is the wrapped heading error.  The integrals are accumulated by the simulation at every
integration step (trapezoid rule); ``rms_of_signal`` recomputes them from recorded samples.

The extraction lost the square roots and bars of (44), and the paper says neither how it evaluated it nor
over which time (D-RMS), so the definition is a block of the run, ``rms`` (RMSParams), whose defaults are the
formula above; ``rms_metrics`` evaluates the others from the recorded signals:
    source    integral: Int_start^T e^2 dt / (T - start) (the step-level integral where it is recorded, the
              trapezoid over the record otherwise); record: the mean of e^2 over the recorded samples (rms()
              of a logged signal)
    start     the RMS over [start, T] [s] instead of [0, T] (after a start-up interval)
    position  norm: sqrt(mean(e_x^2 + e_y^2)); sum: RMS(e_x) + RMS(e_y), robot frame (14); sum_world:
              RMS(x_ref - x) + RMS(y_ref - y); mean_norm: mean(sqrt(e_x^2 + e_y^2)) (the root inside the integral)
    heading   wrapped: theta_e of (14), wrapped to (-pi, pi] (what the laws see); unwrapped: theta_ref - theta
              with theta_ref made continuous (both equal while |theta_ref - theta| <= pi)

The disturbance window of a run and the RMS over parts of it (from the recorded running integrals).

Settling time (one definition for the theory checks, the claims and the studies): the first recorded time
after which |y| <= tol holds to the end of the record; 0 if it always holds, ``inf`` ("never") if the last
sample is still outside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..schema import param


def rms(integral_of_square: float, T: float) -> float:
    """sqrt(Int e^2 dt / T)."""
    return math.sqrt(integral_of_square / T)


def rms_of_signal(t: np.ndarray, *components: np.ndarray) -> float:
    """RMS over [t0, t_end] of the Euclidean norm of the given error components (trapezoid rule)."""
    sq = sum(np.asarray(c, float) ** 2 for c in components)
    return rms(float(np.trapezoid(sq, t)), float(t[-1] - t[0]))


@dataclass(frozen=True)
class RMSParams:
    """The definition of RMS_xy [m] and RMS_theta [rad] (eq. 44, D-RMS; the module docstring lists the options)."""

    source: Literal["integral", "record"] = "integral"
    start: float = param(0.0, ge=0, unit="s")  # the RMS over [start, T_sim]
    position: Literal["norm", "sum", "sum_world", "mean_norm"] = "norm"
    heading: Literal["wrapped", "unwrapped"] = "wrapped"


def rms_metrics(s: dict, T: float, sq_xy: float, sq_th: float, d: RMSParams) -> tuple[float, float]:
    """(RMS_xy [m], RMS_theta [rad]) of a run of T_sim = T [s] with recorded signals ``s`` (every record_dt) and
    step-level integrals sq_xy = Int_0^T (e_x^2 + e_y^2) dt, sq_th = Int_0^T e_theta^2 dt, by definition ``d``."""
    if d == RMSParams():
        return rms(sq_xy, T), rms(sq_th, T)
    t = s["t"]

    def mean(q, running=None, total=0.0):
        if d.source == "record":
            return float(np.mean(q[t >= d.start]))
        if running is not None:  # the step-level integral, recorded as it runs
            return (total - float(np.interp(d.start, t, running))) / (T - d.start)
        keep = t > d.start
        ts, qs = np.r_[d.start, t[keep]], np.r_[np.interp(d.start, t, q), q[keep]]
        return float(np.trapezoid(qs, ts)) / (ts[-1] - ts[0])

    if d.position == "norm":
        xy = math.sqrt(mean(s["e_x"] ** 2 + s["e_y"] ** 2, s["int_e_xy2"], sq_xy))
    elif d.position == "mean_norm":
        xy = mean(np.hypot(s["e_x"], s["e_y"]))
    else:
        ex, ey = (s["e_x"], s["e_y"]) if d.position == "sum" else (s["x_ref"] - s["x"], s["y_ref"] - s["y"])
        xy = math.sqrt(mean(ex**2)) + math.sqrt(mean(ey**2))
    th2 = mean(s["e_theta"] ** 2, s["int_e_th2"], sq_th)
    if d.heading == "unwrapped":  # the difference to the wrapped square, over the record: 0 where they agree
        th2 += mean((np.unwrap(s["theta_ref"]) - s["theta"]) ** 2 - s["e_theta"] ** 2)
    return xy, math.sqrt(max(th2, 0.0))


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
