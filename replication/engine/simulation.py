"""The closed loop of Figure 2 and its fixed-step integrator.

Closed loop, evaluated at every Runge-Kutta stage (a continuous-time controller, as in Simulink):
    reference (trajectory.py) -> pose error (14) -> kinematic law V_c^raw (kinematic.py)
    -> command filter (command_filter.py) -> dynamic law u (sliding_mode.py, with x3^ of the NESO)
    -> optional voltage limit -> full-order plant (plant.py) under the disturbance (disturbance.py).
The NESO (observer.py) always runs; ``neso`` switches only its feedforward -x3^.

All state lives in the state vector, laid out in state.py (``x[X.theta]``); the recorded signals are the
``Y`` layout.  The system is ``closed_loop(t, x, u, p, dx, out)`` with p the kernel of params.py and
u its exogenous input ``inputs(t, f, p)``: the held disturbance sample (f1, f2) and the reference
(x_ref, y_ref, theta_ref, v_ref, omega_ref) at t.  An RK4 step needs the reference at t, t + h/2 and
t + h only, and t + h is the next step's t, so the loop evaluates it twice per step, not four times.

Integrator (deviation D-STEP): classical RK4 with a fixed step h (a sampled run may use ETDRK4 instead,
``sim.integrator = exponential``: exponential.py).  Adaptive solvers step over the switching of sat/sign
and crawl near it; a fixed step keeps every run's cost known, matches Simulink's fixed-step solvers, and
its error is measured by ``analysis/convergence.py`` (halving h).  The held noise switches on step
boundaries (sample_time is a whole multiple of h), so RK4 never straddles a jump.
RMS integrals are accumulated at every step (trapezoid rule); signals are recorded every
``record_dt``.  A run whose state leaves [-divergence_limit, divergence_limit] or turns non-finite
stops and raises ``SimulationDiverged`` with the time and state.
"""

from __future__ import annotations

import threading
import time

import numba as nb
import numpy as np

from ..model.command_filter import filter_accel
from ..model.disturbance import entry, noise_sequence
from ..model.kinematic import classical, pose_error, theorem1
from ..model.metrics import rms
from ..model.observer import neso_rhs
from ..model.paths import reference
from ..model.plant import B_m_solve, B_m_times, acceleration, g_m, plant_rhs
from ..model.sliding_mode import aitsmc, ftnftsmc, ptnftsmc
from ..model.state import CTRL_END, CTRL_FIRST, N_OUT, N_STATE, OUT_NAMES, STATE_NAMES, X, Y
from .exponential import E2, E, P, Q, exact_block, held_input, step_table
from .params import AITSMC, CLASSICAL, DVDT_DIFFERENCE, DVDT_MEASURED, DVDT_NESO, FTNFTSMC, PTNFTSMC, THEOREM1
from .watch import NS_PER_STEP, TALLY, _progress, interruptible_compilation  # noqa: F401  (also imported from here)


class SimulationDiverged(RuntimeError):
    """The state became non-finite or exceeded sim.divergence_limit; carries time [s] and state."""

    def __init__(self, t: float, state: dict[str, float], label: str = ""):
        self.t, self.state = t, state
        shown = ", ".join(f"{k}={v:.4g}" for k, v in state.items())
        super().__init__(f"simulation {label} diverged at t = {t:.6g} s; state: {shown}")


@nb.njit(cache=True, nogil=True, inline="always")
def inputs(t, f1, f2, p):
    """The closed loop's exogenous input at t [s]: disturbance sample (f1, f2) and reference(t)."""
    xr, yr, thr, vr, wr = reference(t, p)
    return (f1, f2, xr, yr, thr, vr, wr)


@nb.njit(cache=True, nogil=True, inline="always")
def control(t, x, px, py, pth, v, w, vdot, wdot, ref, p, dx, out):
    """The controller of Figure 2: kinematic law -> command filter -> dynamic law (+ NESO feedforward).

    Reads the measured pose (px, py, pth) [m, m, rad], velocities (v, w), their derivatives (vdot, wdot)
    and the controller's states in x; writes the controller-state derivatives into dx[CTRL_FIRST:CTRL_END]
    and its signals into out; returns the commanded voltages (u_r, u_l) [V] (after sim.u_max)."""
    xr, yr, thr, vr, wr = ref
    ex, ey, eth = pose_error(px, py, pth, xr, yr, thr)
    if p.run.kinematic == THEOREM1:
        vc, wc, zeta, dz = theorem1(ex, ey, eth, x[X.z], vr, wr, p.theorem1)
    elif p.run.kinematic == CLASSICAL:
        vc, wc = classical(ex, ey, eth, vr, wr, p.classical)
        zeta, dz = 0.0, 0.0
    else:
        raise ValueError("unknown kinematic law code")
    dx[X.z] = dz
    # command filter -> (V_c, dV_c, d2V_c) for the dynamic law
    wf = p.command_filter.omega
    ddv_c = filter_accel(vc, x[X.v_c], x[X.dv_c], wf)
    ddw_c = filter_accel(wc, x[X.omega_c], x[X.domega_c], wf)
    dx[X.v_c], dx[X.omega_c], dx[X.dv_c], dx[X.domega_c] = x[X.dv_c], x[X.domega_c], ddv_c, ddw_c

    ev, ew = x[X.v_c] - v, x[X.omega_c] - w
    dev, dew = x[X.dv_c] - vdot, x[X.domega_c] - wdot
    gv, gw = g_m(v, w, vdot, wdot, p)

    dx[X.ai_v], dx[X.ai_w], dx[X.gamma_v], dx[X.gamma_w] = 0.0, 0.0, 0.0, 0.0
    if p.run.dynamic == PTNFTSMC:
        wv, Sv = ptnftsmc(ev, dev, p.ptnftsmc)
        ww, Sw = ptnftsmc(ew, dew, p.ptnftsmc)
    elif p.run.dynamic == FTNFTSMC:
        wv, Sv = ftnftsmc(ev, dev, p.ftnftsmc)
        ww, Sw = ftnftsmc(ew, dew, p.ftnftsmc)
    elif p.run.dynamic == AITSMC:
        wv, Sv, dx[X.ai_v], dx[X.gamma_v] = aitsmc(ev, dev, x[X.ai_v], x[X.gamma_v], p.aitsmc)
        ww, Sw, dx[X.ai_w], dx[X.gamma_w] = aitsmc(ew, dew, x[X.ai_w], x[X.gamma_w], p.aitsmc)
    else:
        raise ValueError("unknown dynamic law code")
    bv = ddv_c - gv + wv
    bw = ddw_c - gw + ww
    if p.run.neso:
        bv -= x[X.F_hat_v]
        bw -= x[X.F_hat_w]
    u_r, u_l = B_m_solve(bv, bw, p)
    u_max = p.sim.u_max
    u_r = min(max(u_r, -u_max), u_max)
    u_l = min(max(u_l, -u_max), u_max)
    bu_v, bu_w = B_m_times(u_r, u_l, p)
    dx[X.xh1_v], dx[X.xh2_v], dx[X.F_hat_v] = neso_rhs(v, x[X.xh1_v], x[X.xh2_v], x[X.F_hat_v], bu_v, gv, p.observer)
    dx[X.xh1_w], dx[X.xh2_w], dx[X.F_hat_w] = neso_rhs(w, x[X.xh1_w], x[X.xh2_w], x[X.F_hat_w], bu_w, gw, p.observer)
    out[Y.v_c_raw], out[Y.omega_c_raw], out[Y.e_v], out[Y.e_omega] = vc, wc, ev, ew
    out[Y.de_v], out[Y.de_omega] = dev, dew
    out[Y.zeta], out[Y.S_v], out[Y.S_w] = zeta, Sv, Sw
    return u_r, u_l


@nb.njit(cache=True, nogil=True)
def closed_loop(t, x, u, p, dx, out):
    """d/dt of the closed-loop state into dx; recorded signals into out; u = inputs(t, f1, f2, p).

    Continuous controller (digital.sample_time = 0): control() on the true state in every call.  Sampled:
    the plant runs on the held voltages x[u_hold] and the controller's states stand still between the
    samples (digital_update advances them); out keeps the controller signals of the last sample."""
    xr, yr, thr, vr, wr = u[2], u[3], u[4], u[5], u[6]
    F1, F2, du_r, du_l = entry(u[0], u[1], p)
    vdot, wdot = acceleration(x, F1, F2, p)
    if p.digital.sample_time > 0.0:
        for q in range(CTRL_FIRST, CTRL_END):
            dx[q] = 0.0
        u_r, u_l = x[X.u_hold_r], x[X.u_hold_l]
    else:
        u_r, u_l = control(
            t, x, x[X.x], x[X.y], x[X.theta], x[X.v], x[X.omega], vdot, wdot, (xr, yr, thr, vr, wr), p, dx, out
        )
    # motor driver: the plant receives u_act, a first-order lag of the command (or the command itself)
    lag = p.digital.actuator_lag
    if lag > 0.0:
        dx[X.u_act_r], dx[X.u_act_l] = (u_r - x[X.u_act_r]) / lag, (u_l - x[X.u_act_l]) / lag
        u_pr, u_pl = x[X.u_act_r], x[X.u_act_l]
    else:
        dx[X.u_act_r], dx[X.u_act_l] = 0.0, 0.0
        u_pr, u_pl = u_r, u_l
    bu_v, bu_w = B_m_times(u_pr, u_pl, p)
    plant_rhs(x, u_pr + du_r, u_pl + du_l, F1, F2, p, dx)
    r, R = p.plant.r, p.plant.R
    dx[X.phi_r], dx[X.phi_l] = (x[X.v] + R * x[X.omega]) / r, (x[X.v] - R * x[X.omega]) / r
    for q in (X.u_hold_r, X.u_hold_l, X.enc_r, X.enc_l, X.v_meas, X.w_meas, X.dv_f, X.dw_f):
        dx[q] = 0.0  # discrete states: they change only at the samples

    # lumped disturbance seen by the reduced model (7): d2V - B_m u - g_m (dF/dt = 0 between noise jumps)
    gv, gw = g_m(x[X.v], x[X.omega], vdot, wdot, p)
    gain = p.plant.torque_gain
    vddot = gain * (dx[X.i_r] + dx[X.i_l]) / p.run.m_true
    wddot = p.plant.R * gain * (dx[X.i_r] - dx[X.i_l]) / p.run.I_true
    out[Y.x_ref], out[Y.y_ref], out[Y.theta_ref], out[Y.v_ref], out[Y.omega_ref] = xr, yr, thr, vr, wr
    out[Y.e_x], out[Y.e_y], out[Y.e_theta] = pose_error(x[X.x], x[X.y], x[X.theta], xr, yr, thr)
    out[Y.u_r], out[Y.u_l] = u_pr, u_pl
    out[Y.F_m_v], out[Y.F_m_w] = vddot - bu_v - gv, wddot - bu_w - gw
    out[Y.dv], out[Y.domega] = vdot, wdot


@nb.njit(cache=True, nogil=True)
def digital_update(t, x, u, noise, p, dxc, out):
    """One sample of the digital controller at t [s], in place on x: measure, run control(), advance the
    controller's states by forward Euler over the period, hold the voltages.  noise = 3 standard-normal
    draws for the pose measurement."""
    d = p.digital
    Ts = d.sample_time
    F1, F2, _, _ = entry(u[0], u[1], p)
    vdot, wdot = acceleration(x, F1, F2, p)
    px = x[X.x] + d.pose_noise_xy * noise[0]
    py = x[X.y] + d.pose_noise_xy * noise[1]
    pth = x[X.theta] + d.pose_noise_theta * noise[2]
    if d.encoder_counts > 0.0:  # velocities from the difference of the quantised wheel angles
        q = 2.0 * np.pi / d.encoder_counts
        enc_r, enc_l = np.floor(x[X.phi_r] / q) * q, np.floor(x[X.phi_l] / q) * q
        wr_ = (enc_r - x[X.enc_r]) / Ts
        wl_ = (enc_l - x[X.enc_l]) / Ts
        r, R = p.plant.r, p.plant.R
        v, w = r * (wr_ + wl_) / 2.0, r * (wr_ - wl_) / (2.0 * R)
        x[X.enc_r], x[X.enc_l] = enc_r, enc_l
    else:
        v, w = x[X.v], x[X.omega]
    if d.dvdt_source == DVDT_NESO:
        vdot, wdot = x[X.xh2_v], x[X.xh2_w]
    elif d.dvdt_source == DVDT_DIFFERENCE:
        a = d.dvdt_filter  # bandwidth x Ts
        x[X.dv_f] += a * ((v - x[X.v_meas]) / Ts - x[X.dv_f])
        x[X.dw_f] += a * ((w - x[X.w_meas]) / Ts - x[X.dw_f])
        vdot, wdot = x[X.dv_f], x[X.dw_f]
    elif d.dvdt_source != DVDT_MEASURED:  # measured: the plant's acceleration computed above
        raise ValueError("unknown dV/dt source code")
    x[X.v_meas], x[X.w_meas] = v, w
    u_r, u_l = control(t, x, px, py, pth, v, w, vdot, wdot, (u[2], u[3], u[4], u[5], u[6]), p, dxc, out)
    for q in range(CTRL_FIRST, CTRL_END):
        x[q] += Ts * dxc[q]
    x[X.u_hold_r], x[X.u_hold_l] = u_r, u_l


# Classical RK4 (one definition for the whole package; the theory loops of theory.py use it too):
#   k1 = f(t, x), k_i = f(t + c_i h, x + c_i h k_(i-1)) for i = 2, 3, 4, x+ = x + h (k1 + 2 k2 + 2 k3 + k4) / 6.
# The stage sequence is written out in each loop (numba cannot cache a step that takes the right-hand
# side as an argument); the nodes and weights live here once.  tests/test_simulation.py measures order 4.
RK4_C2, RK4_C3, RK4_C4 = 0.5, 0.5, 1.0  # integrate() relies on c3 = c2 and c4 = 1 (shared inputs)


@nb.njit(cache=True, nogil=True, inline="always")
def rk4_stage(x, k, c, h, xs):
    """xs = x + c h k: the state at which the next RK4 stage is evaluated."""
    for q in range(x.shape[0]):
        xs[q] = x[q] + c * h * k[q]


@nb.njit(cache=True, nogil=True, inline="always")
def rk4_update(x, k1, k2, k3, k4, h):
    """x += h (k1 + 2 k2 + 2 k3 + k4) / 6, in place."""
    for q in range(x.shape[0]):
        x[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])


@nb.njit(cache=True, nogil=True)
def _unsafe(x, limit):
    for v in x:
        if not (abs(v) <= limit):  # also true for NaN
            return True
    return False


@nb.njit(cache=True, nogil=True, inline="always")
def step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc):
    """The start of step i, shared by both integrators: the held disturbance draw, the controller sample
    (sampled runs, every sample_steps steps; k4 is its scratch), closed_loop at (t, x) into k1 and out, the
    trapezoid of the squared errors and the record.  rec = (rec_every, rec_state, rec_out); acc = (Int e_xy^2,
    Int e_th^2, e_xy^2 and e_th^2 at the step's start).  Returns (f1, f2, acc)."""
    sq_xy, sq_th, prev_xy, prev_th = acc
    rec_every, rec_state, rec_out = rec
    t = i * h
    j = min(i // hold_steps, noise.shape[0] - 1)
    f1, f2 = noise[j, 0], noise[j, 1]
    u = (f1, f2, ref[0], ref[1], ref[2], ref[3], ref[4])
    if sample_steps > 0 and i % sample_steps == 0:
        digital_update(t, x, u, meas_noise[min(i // sample_steps, meas_noise.shape[0] - 1)], p, k4, out)
    closed_loop(t, x, u, p, k1, out)
    cur_xy = out[Y.e_x] * out[Y.e_x] + out[Y.e_y] * out[Y.e_y]
    cur_th = out[Y.e_theta] * out[Y.e_theta]
    if i > 0:
        sq_xy += 0.5 * h * (prev_xy + cur_xy)
        sq_th += 0.5 * h * (prev_th + cur_th)
    if i % rec_every == 0:
        r = i // rec_every
        rec_state[r, :] = x
        rec_out[r, :] = out
        rec_out[r, Y.int_e_xy2], rec_out[r, Y.int_e_th2] = sq_xy, sq_th
    return f1, f2, (sq_xy, sq_th, cur_xy, cur_th)


@nb.njit(cache=True, nogil=True)
def integrate(x0, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps):
    """Fixed-step RK4 of closed_loop; with sample_steps > 0 a digital_update every sample_steps steps
    (at the start of the step, so the held voltages stay constant over whole RK4 steps), meas_noise
    holding one row of pose-noise draws per sample.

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
    out = np.zeros(N_OUT)  # a sampled run leaves the controller entries to digital_update: never read unset
    scratch = np.zeros(N_OUT)
    rec, acc = (rec_every, rec_state, rec_out), (0.0, 0.0, 0.0, 0.0)
    ref = reference(0.0, p)
    for i in range(n_steps + 1):
        t = i * h
        f1, f2, acc = step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc)
        if i == n_steps:
            break
        um = inputs(t + RK4_C2 * h, f1, f2, p)  # RK4_C3 == RK4_C2: one reference for both
        rk4_stage(x, k1, RK4_C2, h, xs)
        closed_loop(t + RK4_C2 * h, xs, um, p, k2, scratch)
        rk4_stage(x, k2, RK4_C3, h, xs)
        closed_loop(t + RK4_C3 * h, xs, um, p, k3, scratch)
        t1 = (i + 1) * h  # RK4_C4 == 1: the end of the step is the next step's start
        u1 = inputs(t1, f1, f2, p)
        rk4_stage(x, k3, RK4_C4, h, xs)
        closed_loop(t1, xs, u1, p, k4, scratch)
        rk4_update(x, k1, k2, k3, k4, h)
        ref = (u1[2], u1[3], u1[4], u1[5], u1[6])
        if _unsafe(x, p.sim.divergence_limit):
            return 1, i + 1, rec_state, rec_out, acc[0], acc[1], x
    return 0, n_steps, rec_state, rec_out, acc[0], acc[1], x


@nb.njit(cache=True, nogil=True)
def integrate_exponential(x0, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps, blk, A, co):
    """integrate() of a sampled run (same arguments, records, returns) with the linear part A on the states blk
    solved exactly over each step, the rest by RK4 (exponential.py); (blk, A, co) = step_table(params)."""
    n, n_rec = x0.shape[0], n_steps // rec_every + 1
    rec_state, rec_out, x = np.empty((n_rec, n)), np.empty((n_rec, N_OUT)), x0.copy()
    k1, k2, k3, k4 = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    xa, xb, xc, nh = np.empty(n), np.empty(n), np.empty(n), np.empty(blk.shape[0])
    out, scratch = np.zeros(N_OUT), np.zeros(N_OUT)
    rec, acc = (rec_every, rec_state, rec_out), (0.0, 0.0, 0.0, 0.0)
    ref = reference(0.0, p)
    for i in range(n_steps + 1):
        t = i * h
        f1, f2, acc = step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc)
        if i == n_steps:
            break
        held_input(k1, blk, A, x, nh)
        um = inputs(t + 0.5 * h, f1, f2, p)
        rk4_stage(x, k1, RK4_C2, h, xa)
        exact_block(co, E2, Q, x, blk, nh, xa)
        closed_loop(t + 0.5 * h, xa, um, p, k2, scratch)
        rk4_stage(x, k2, RK4_C3, h, xb)
        for q in blk:
            xb[q] = xa[q]
        closed_loop(t + 0.5 * h, xb, um, p, k3, scratch)
        rk4_stage(x, k3, RK4_C4, h, xc)
        exact_block(co, E, P, x, blk, nh, xc)
        u1 = inputs((i + 1) * h, f1, f2, p)
        closed_loop((i + 1) * h, xc, u1, p, k4, scratch)
        rk4_update(x, k1, k2, k3, k4, h)
        for q in blk:
            x[q] = xc[q]
        ref = (u1[2], u1[3], u1[4], u1[5], u1[6])
        if _unsafe(x, p.sim.divergence_limit):
            return 1, i + 1, rec_state, rec_out, acc[0], acc[1], x
    return 0, n_steps, rec_state, rec_out, acc[0], acc[1], x


def measurement_noise(params) -> np.ndarray:
    """Standard-normal pose-noise draws, one row (x, y, theta) per controller sample, from numpy's PCG64
    seeded with (seed, 1): a stream of its own, so the disturbance draws do not change with it."""
    d = params.digital
    if not d.sampled or (d.pose_noise_xy == 0.0 and d.pose_noise_theta == 0.0):
        return np.zeros((1, 3))
    n = int(np.ceil(params.duration / d.sample_time + 1e-9)) + 1
    return np.random.default_rng([params.seed, 1]).standard_normal((n, 3))


def initial_state(params, kernel) -> np.ndarray:
    """Robot at rest at the trajectory's initial pose; the command filter starts on V_c^raw(0)
    (``command_filter.start = command``) or at rest (``rest``), D-INIT."""
    x0 = np.zeros(N_STATE)
    x0[X.x : X.theta + 1] = params.trajectory.initial_pose
    x0[X.gamma_v] = x0[X.gamma_w] = kernel.aitsmc.gamma0
    if params.command_filter.start == "command":
        # V_c^raw(0) of the law on the true state: evaluated as a continuous controller whatever
        # digital.sample_time is (a sampled closed_loop does not run the law, and out would stay unset)
        continuous = kernel._replace(digital=kernel.digital._replace(sample_time=0.0))
        dx, out = np.zeros(N_STATE), np.zeros(N_OUT)
        closed_loop(0.0, x0, inputs(0.0, 0.0, 0.0, continuous), continuous, dx, out)
        x0[X.v_c], x0[X.omega_c] = out[Y.v_c_raw], out[Y.omega_c_raw]
    return x0


def compile_loop(params) -> None:
    """Compile (or load from the cache) the closed loop and its integrators for ``params``' kernel type
    (RK4 always, the exponential one if ``params`` use it); interruptible (see interruptible_compilation).
    Call it in the main thread before running threads.  Every kernel has the same type, so once an
    integrator has a signature there is nothing to do for it."""
    loops = [integrate] + ([integrate_exponential] if params.sim.integrator == "exponential" else [])
    if all(f.signatures for f in loops):
        return
    with interruptible_compilation(*loops):
        args = (initial_state(params, params.kernel()), params.kernel(), np.zeros((1, 2)), 1, params.sim.step, 0, 1)
        integrate(*args, np.zeros((1, 3)), 0)
        if len(loops) > 1:
            integrate_exponential(*args, np.zeros((1, 3)), 1, *step_table(params))


def run_params(params, label: str = "", progress: bool = False):
    """Simulate one validated RunParams; returns a SimResult (see result.py).  With ``progress`` a run
    estimated at over 5 s shows its elapsed time on stderr."""
    from .result import SimResult

    compile_loop(params)
    kernel = params.kernel()
    h = params.sim.step
    n_steps = round(params.duration / h)
    hold = round(params.disturbance.sample_time / h)
    rec_every = round(params.sim.record_dt / h)
    noise = noise_sequence(params, params.duration)
    meas_noise, sample_steps = measurement_noise(params), round(params.digital.sample_time / h)
    x0 = initial_state(params, kernel)
    done = threading.Event()
    if progress and n_steps * NS_PER_STEP * 1e-9 > 5.0:
        threading.Thread(target=_progress, args=(n_steps, done), daemon=True).start()
    loop, table = (
        (integrate_exponential, step_table(params)) if params.sim.integrator == "exponential" else (integrate, ())
    )
    t0 = time.perf_counter()
    try:
        status, n_done, rec_state, rec_out, sq_xy, sq_th, x_end = loop(
            x0, kernel, noise, hold, h, n_steps, rec_every, meas_noise, sample_steps, *table
        )
    finally:
        done.set()
    TALLY.add(n_done, time.perf_counter() - t0)
    if status != 0:
        raise SimulationDiverged(n_done * h, dict(zip(STATE_NAMES, x_end)), label)
    T = n_steps * h
    t = np.arange(rec_state.shape[0]) * rec_every * h
    signals = {"t": t}
    signals.update({n: rec_state[:, i] for i, n in enumerate(STATE_NAMES)})
    signals.update({n: rec_out[:, i] for i, n in enumerate(OUT_NAMES)})
    metrics = {"RMS_xy": rms(sq_xy, T), "RMS_theta": rms(sq_th, T), "T_sim": T, "steps": n_steps}
    return SimResult(signals=signals, metrics=metrics, config=params.as_dict())
