"""The closed loop of Figure 2 and its fixed-step integrator.

Closed loop, evaluated at every Runge-Kutta stage (a continuous-time controller, as in Simulink):
    reference (trajectory.py) -> pose error (14) -> kinematic law V_c^raw (kinematic.py)
    -> command filter (command_filter.py) -> dynamic law u (sliding_mode.py, with x3^ of the NESO)
    -> optional voltage limit -> full-order plant (plant.py) under the disturbance (disturbance.py).
The NESO (observer.py) always runs; ``neso`` switches only its feedforward -x3^.

State vector (all state lives here; laws are functions of (t, x, params)):
    0-6   plant: x, y, theta, v, omega, i_r, i_l          [m, m, rad, m/s, rad/s, A, A]
    7     z: integral of phi_x in zeta = e_x + z (17)     [m]
    8-11  command filter: V_f (2), dV_f/dt (2)
    12-17 NESO: x1^ (2), x2^ (2), x3^ (2)
    18-19 AITSMC integral of its surface (2)
    20-21 AITSMC adaptive gains g^ (2)

Integrator (deviation D-STEP): classical RK4 with a fixed step h.  Adaptive solvers step over the
switching of sat/sign and crawl near it; a fixed step keeps every run's cost known, matches Simulink's
fixed-step solvers, and its error is measured by ``replication.convergence`` (halving h).  The held
noise switches on step boundaries (sample_time is a whole multiple of h), so RK4 never straddles a jump.
RMS integrals are accumulated at every step (trapezoid rule); signals are recorded every
``record_dt``.  A run whose state leaves [-divergence_limit, divergence_limit] or turns non-finite
stops and raises ``SimulationDiverged`` with the time and state.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .command_filter import filter_accel
from .disturbance import entry, noise_sequence
from .kinematic import classical, pose_error, theorem1
from .metrics import rms
from .observer import neso_rhs
from .plant import B_m_solve, B_m_times, acceleration, g_m, plant_rhs
from .sliding_mode import aitsmc, ftnftsmc, ptnftsmc
from .trajectory import reference

STATE_NAMES = ("x", "y", "theta", "v", "omega", "i_r", "i_l", "z", "v_c", "omega_c", "dv_c", "domega_c",
               "xh1_v", "xh1_w", "xh2_v", "xh2_w", "F_hat_v", "F_hat_w", "ai_v", "ai_w", "gamma_v", "gamma_w")
N_STATE = len(STATE_NAMES)
OUT_NAMES = ("x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref", "e_x", "e_y", "e_theta",
             "v_c_raw", "omega_c_raw", "e_v", "e_omega", "de_v", "de_omega", "u_r", "u_l", "zeta", "S_v", "S_w",
             "F_m_v", "F_m_w", "dv", "domega")
N_OUT = len(OUT_NAMES)
_O = {n: i for i, n in enumerate(OUT_NAMES)}


class SimulationDiverged(RuntimeError):
    """The state became non-finite or exceeded sim.divergence_limit; carries time [s] and state."""

    def __init__(self, t: float, state: dict[str, float], label: str = ""):
        self.t, self.state = t, state
        shown = ", ".join(f"{k}={v:.4g}" for k, v in state.items())
        super().__init__(f"simulation {label} diverged at t = {t:.6g} s; state: {shown}")


@nb.njit(cache=True, nogil=True)
def closed_loop(t, x, f1, f2, p, dx, out):
    """d/dt of the closed-loop state into dx; recorded signals into out."""
    xr, yr, thr, vr, wr = reference(t, p)
    ex, ey, eth = pose_error(x[0], x[1], x[2], xr, yr, thr)
    if p.strategy == 0:
        vc, wc, zeta, dz = theorem1(ex, ey, eth, x[7], vr, wr, p)
    else:
        vc, wc = classical(ex, ey, eth, vr, wr, p)
        zeta, dz = 0.0, 0.0
    dx[7] = dz
    # command filter -> (V_c, dV_c, d2V_c) for the dynamic law
    ddv_c = filter_accel(vc, x[8], x[10], p.wf)
    ddw_c = filter_accel(wc, x[9], x[11], p.wf)
    dx[8], dx[9], dx[10], dx[11] = x[10], x[11], ddv_c, ddw_c

    F1, F2, du_r, du_l = entry(f1, f2, p)
    vdot, wdot = acceleration(x, F1, F2, p)
    ev, ew = x[8] - x[3], x[9] - x[4]
    dev, dew = x[10] - vdot, x[11] - wdot
    gv, gw = g_m(x[3], x[4], vdot, wdot, p)

    dx[18], dx[19], dx[20], dx[21] = 0.0, 0.0, 0.0, 0.0
    if p.strategy == 0:
        wv, Sv = ptnftsmc(ev, dev, p)
        ww, Sw = ptnftsmc(ew, dew, p)
    elif p.strategy == 1:
        wv, Sv = ftnftsmc(ev, dev, p)
        ww, Sw = ftnftsmc(ew, dew, p)
    else:
        wv, Sv, dx[18], dx[20] = aitsmc(ev, dev, x[18], x[20], p)
        ww, Sw, dx[19], dx[21] = aitsmc(ew, dew, x[19], x[21], p)
    bv = ddv_c - gv + wv - p.neso_on * x[16]
    bw = ddw_c - gw + ww - p.neso_on * x[17]
    u_r, u_l = B_m_solve(bv, bw, p)
    u_r = min(max(u_r, -p.u_max), p.u_max)
    u_l = min(max(u_l, -p.u_max), p.u_max)
    bu_v, bu_w = B_m_times(u_r, u_l, p)

    plant_rhs(x, u_r + du_r, u_l + du_l, F1, F2, p, dx)
    dx[12], dx[14], dx[16] = neso_rhs(x[3], x[12], x[14], x[16], bu_v, gv, p)
    dx[13], dx[15], dx[17] = neso_rhs(x[4], x[13], x[15], x[17], bu_w, gw, p)

    # lumped disturbance seen by the reduced model (7): d2V - B_m u - g_m (dF/dt = 0 between noise jumps)
    gain = p.N * p.k_tau / p.r
    vddot = gain * (dx[5] + dx[6]) / p.m_true
    wddot = p.R * gain * (dx[5] - dx[6]) / p.I_true
    out[0], out[1], out[2], out[3], out[4] = xr, yr, thr, vr, wr
    out[5], out[6], out[7] = ex, ey, eth
    out[8], out[9], out[10], out[11], out[12], out[13] = vc, wc, ev, ew, dev, dew
    out[14], out[15], out[16], out[17], out[18] = u_r, u_l, zeta, Sv, Sw
    out[19], out[20] = vddot - bu_v - gv, wddot - bu_w - gw
    out[21], out[22] = vdot, wdot


@nb.njit(cache=True, nogil=True)
def _unsafe(x, limit):
    for v in x:
        if not (abs(v) <= limit):  # also true for NaN
            return True
    return False


@nb.njit(cache=True, nogil=True)
def integrate(x0, p, noise, hold_steps, h, n_steps, rec_every):
    """Fixed-step RK4 of closed_loop.

    Returns (status, n_done, rec_state, rec_out, sq_xy, sq_th, x): status 0 = finished, 1 = diverged
    at step n_done with state x; rec_* hold the samples at steps 0, rec_every, ...; sq_* are
    Int (e_x^2 + e_y^2) dt and Int e_theta^2 dt (trapezoid rule at the integration step).
    """
    n = x0.shape[0]
    n_rec = n_steps // rec_every + 1
    rec_state = np.empty((n_rec, n))
    rec_out = np.empty((n_rec, N_OUT))
    x = x0.copy()
    k1, k2, k3, k4, xs = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    out = np.empty(N_OUT)
    scratch = np.empty(N_OUT)
    sq_xy = 0.0
    sq_th = 0.0
    prev_xy = 0.0
    prev_th = 0.0
    for i in range(n_steps + 1):
        t = i * h
        j = min(i // hold_steps, noise.shape[0] - 1)
        f1, f2 = noise[j, 0], noise[j, 1]
        closed_loop(t, x, f1, f2, p, k1, out)
        cur_xy = out[5] * out[5] + out[6] * out[6]
        cur_th = out[7] * out[7]
        if i > 0:
            sq_xy += 0.5 * h * (prev_xy + cur_xy)
            sq_th += 0.5 * h * (prev_th + cur_th)
        prev_xy, prev_th = cur_xy, cur_th
        if i % rec_every == 0:
            r = i // rec_every
            rec_state[r, :] = x
            rec_out[r, :] = out
        if i == n_steps:
            break
        for q in range(n):
            xs[q] = x[q] + 0.5 * h * k1[q]
        closed_loop(t + 0.5 * h, xs, f1, f2, p, k2, scratch)
        for q in range(n):
            xs[q] = x[q] + 0.5 * h * k2[q]
        closed_loop(t + 0.5 * h, xs, f1, f2, p, k3, scratch)
        for q in range(n):
            xs[q] = x[q] + h * k3[q]
        closed_loop(t + h, xs, f1, f2, p, k4, scratch)
        for q in range(n):
            x[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])
        if _unsafe(x, p.div_limit):
            return 1, i + 1, rec_state, rec_out, sq_xy, sq_th, x
    return 0, n_steps, rec_state, rec_out, sq_xy, sq_th, x


def initial_state(params, kernel) -> np.ndarray:
    """Robot at rest at the trajectory's initial pose; the command filter starts on V_c^raw(0)."""
    x0 = np.zeros(N_STATE)
    x0[0:3] = params.trajectory.initial_pose
    dyn = params.controller.dynamic
    x0[20:22] = getattr(dyn, "gamma0", 0.0)
    dx, out = np.empty(N_STATE), np.empty(N_OUT)
    closed_loop(0.0, x0, 0.0, 0.0, kernel, dx, out)
    x0[8], x0[9] = out[_O["v_c_raw"]], out[_O["omega_c_raw"]]
    return x0


def run_params(params, label: str = ""):
    """Simulate one validated RunParams; returns a SimResult (see result.py)."""
    from .result import SimResult

    kernel = params.kernel()
    h = params.sim.step
    n_steps = round(params.duration / h)
    hold = round(params.disturbance.sample_time / h)
    rec_every = round(params.sim.record_dt / h)
    noise = noise_sequence(params, params.duration)
    x0 = initial_state(params, kernel)
    status, n_done, rec_state, rec_out, sq_xy, sq_th, x_end = integrate(x0, kernel, noise, hold, h, n_steps,
                                                                          rec_every)
    if status != 0:
        raise SimulationDiverged(n_done * h, dict(zip(STATE_NAMES, x_end)), label)
    T = n_steps * h
    t = np.arange(rec_state.shape[0]) * rec_every * h
    signals = {"t": t}
    signals.update({n: rec_state[:, i] for i, n in enumerate(STATE_NAMES)})
    signals.update({n: rec_out[:, i] for i, n in enumerate(OUT_NAMES)})
    metrics = {"RMS_xy": rms(sq_xy, T), "RMS_theta": rms(sq_th, T), "T_sim": T, "steps": n_steps}
    return SimResult(signals=signals, metrics=metrics, config=params.as_dict())


# ----------------------------------------------------------------------------------------------
# Reduced closed loops used to check the theory (tests/), each the object of one proof.

@nb.njit(cache=True)
def _kinematic_rhs(t, x, p, dx, out):
    """Theorem 1 closed loop with ideal velocity tracking (V = V_c): state (x, y, theta, z)."""
    xr, yr, thr, vr, wr = reference(t, p)
    ex, ey, eth = pose_error(x[0], x[1], x[2], xr, yr, thr)
    vc, wc, zeta, dz = theorem1(ex, ey, eth, x[3], vr, wr, p)
    dx[0] = vc * np.cos(x[2])
    dx[1] = vc * np.sin(x[2])
    dx[2] = wc
    dx[3] = dz
    out[0], out[1], out[2], out[3] = ex, ey, eth, zeta


@nb.njit(cache=True)
def _rk4_record(rhs, x, p, h, n_steps):
    """Fixed-step RK4 of rhs(t, x, p, dx, out) recording rows (t, out[0..3]) at every step."""
    n = x.shape[0]
    rec = np.empty((n_steps + 1, 5))
    k1, k2, k3, k4, xs, out = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(4)
    for i in range(n_steps + 1):
        t = i * h
        rhs(t, x, p, k1, out)
        rec[i, 0] = t
        rec[i, 1:] = out
        if i == n_steps:
            break
        xs[:] = x + 0.5 * h * k1
        rhs(t + 0.5 * h, xs, p, k2, out)
        xs[:] = x + 0.5 * h * k2
        rhs(t + 0.5 * h, xs, p, k3, out)
        xs[:] = x + h * k3
        rhs(t + h, xs, p, k4, out)
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return rec


def kinematic_loop(pose0, p, h: float, n_steps: int) -> np.ndarray:
    """Theorem-1 loop from robot pose (x, y, theta) [m, m, rad]; rows (t, e_x, e_y, e_theta, zeta)."""
    x = np.zeros(4)
    x[0:3] = pose0
    return _rk4_record(_kinematic_rhs, x, p, h, n_steps)


@nb.njit(cache=True)
def _velocity_rhs(t, x, p, dx, out):
    """Dynamic law on the ideal reduced model (7) (F_m = 0, no NESO) tracking
    V_c(t) = (0.5 + 0.1 sin t, 0.2 cos t); state (v, omega, dv, domega)."""
    vc, wc = 0.5 + 0.1 * np.sin(t), 0.2 * np.cos(t)
    dvc, dwc = 0.1 * np.cos(t), -0.2 * np.sin(t)
    ddvc, ddwc = -0.1 * np.sin(t), -0.2 * np.cos(t)
    ev, ew, dev, dew = vc - x[0], wc - x[1], dvc - x[2], dwc - x[3]
    if p.strategy == 0:
        wv, Sv = ptnftsmc(ev, dev, p)
        ww, Sw = ptnftsmc(ew, dew, p)
    else:
        wv, Sv = ftnftsmc(ev, dev, p)
        ww, Sw = ftnftsmc(ew, dew, p)
    gv, gw = g_m(x[0], x[1], x[2], x[3], p)
    u_r, u_l = B_m_solve(ddvc - gv + wv, ddwc - gw + ww, p)
    bv, bw = B_m_times(u_r, u_l, p)
    dx[0], dx[1] = x[2], x[3]
    dx[2], dx[3] = bv + gv, bw + gw
    out[0], out[1], out[2], out[3] = Sv, Sw, ev, ew


def velocity_loop(e0, de0, p, h: float, n_steps: int) -> np.ndarray:
    """Dynamic loop from velocity errors e0, de0 (2 each); rows (t, S_v, S_w, e_v, e_w)."""
    x = np.array([0.5 - e0[0], 0.2 - e0[1], 0.1 - de0[0], 0.0 - de0[1]])  # V_c(0) - e0, dV_c(0) - de0
    return _rk4_record(_velocity_rhs, x, p, h, n_steps)
