"""The closed loop of Figure 2: the system the integrators of simulation.py advance.

Closed loop, evaluated at every Runge-Kutta stage (a continuous-time controller, as in Simulink):
    reference (trajectory.py) -> pose error (14) -> kinematic law V_c^raw (kinematic.py)
    -> command filter (command_filter.py) -> dynamic law u (sliding_mode.py, with x3^ of the NESO)
    -> optional voltage limit -> full-order plant (plant.py) under the disturbance (disturbance.py).
The NESO (observer.py) always runs; ``neso`` switches only its feedforward -x3^.  A sampled controller
(``digital.sample_time > 0``) runs in digital_update at the samples instead, and the plant sees its held
voltages.

All state lives in the state vector, laid out in state.py (``x[X.theta]``); the recorded signals are the
``Y`` layout.  The system is ``closed_loop(t, x, u, p, dx, out)`` with p the kernel of params.py and
u its exogenous input ``inputs(t, f, p)``: the held disturbance sample (f1, f2) and the reference
(x_ref, y_ref, theta_ref, v_ref, omega_ref) at t.  An RK4 step needs the reference at t, t + h/2 and
t + h only, and t + h is the next step's t, so the loop evaluates it twice per step, not four times.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from ..model.command_filter import filter_accel
from ..model.disturbance import entry
from ..model.kinematic import classical, pose_error, theorem1
from ..model.observer import neso_rhs
from ..model.paths import reference
from ..model.plant import B_m_solve, B_m_times, acceleration, g_m, plant_rhs
from ..model.ptnftsmc_dt import observer_rates, ptnftsmc_dt
from ..model.ptnftsmc_sp import clamp_integrals, eso_rhs, ptnftsmc_sp
from ..model.singular_perturbation import first_order_coefficients
from ..model.sliding_mode import aitsmc, ftnftsmc, ptnftsmc
from ..model.state import CTRL_END, CTRL_FIRST, X, Y
from .params import (
    AITSMC,
    CLASSICAL,
    DVDT_DIFFERENCE,
    DVDT_MEASURED,
    DVDT_NESO,
    FTNFTSMC,
    PTNFTSMC,
    PTNFTSMC_DT,
    PTNFTSMC_SP,
    THEOREM1,
)
from .views import pointer


@njit(nogil=True, inline="always")
def inputs(t, f1, f2, p):
    """The closed loop's exogenous input at t [s]: disturbance sample (f1, f2) and reference(t)."""
    xr, yr, thr, vr, wr = reference(t, p)
    return (f1, f2, xr, yr, thr, vr, wr)


@njit(nogil=True, inline="always")
def control(t, x, px, py, pth, v, w, vdot, wdot, ref, p, dx, out):
    """The controller of Figure 2: kinematic law -> command filter -> dynamic law (+ NESO feedforward).

    Reads the measured pose (px, py, pth) [m, m, rad], velocities (v, w), their derivatives (vdot, wdot)
    and the controller's states in x; writes the controller-state derivatives into dx[CTRL_FIRST:CTRL_END]
    and its signals into out; returns the commanded voltages (u_r, u_l) [V] (after sim.u_max) and the pose
    error (e_x, e_y, e_theta) of eq. (14) at the measured pose.  x, dx and out are data pointers.

    Inlined into rhs and digital_update (a call would pass the 157 numbers of the kernel p: +20-35 % per RK4
    step, measured), but the laws it calls are not: numba copies an inlined function's code once per call
    site, block by block with all its variables each time (time quadratic in its size), and with the laws
    inlined control had 358 blocks, 15 s of copying in a compilation of 68 s; without, 60 blocks, and the
    laws (a handful of numbers each) are compiled once.  Measured: the compilation takes 31 s instead of 68,
    every result bit-identical, the RK4 step 1 % slower for Groups 1 and 2 and 7 % for the proposed law (old
    and new builds run side by side: ptnftsmc is a call LLVM does not inline)."""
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
    out[Y.v_c_raw], out[Y.omega_c_raw], out[Y.e_v], out[Y.e_omega] = vc, wc, ev, ew
    out[Y.de_v], out[Y.de_omega] = dev, dew
    dx[X.ai_v], dx[X.ai_w], dx[X.gamma_v], dx[X.gamma_w] = 0.0, 0.0, 0.0, 0.0
    if p.run.dynamic == PTNFTSMC_SP or p.run.dynamic == PTNFTSMC_DT:
        u_r, u_l, Sv, Sw = first_order(x, v, w, ev, ew, p, dx)
        out[Y.zeta], out[Y.S_v], out[Y.S_w] = zeta, Sv, Sw
        return u_r, u_l, (ex, ey, eth)
    for q in range(X.Ei_v, X.ua_l + 1):  # the first-order variants' states
        dx[q] = 0.0
    gv, gw = g_m(v, w, vdot, wdot, p)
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
    out[Y.zeta], out[Y.S_v], out[Y.S_w] = zeta, Sv, Sw
    return u_r, u_l, (ex, ey, eth)


@njit(nogil=True)
def first_order(x, v, w, ev, ew, p, dx):
    """The dynamic side of the first-order variants (ptnftsmc_sp.py, ptnftsmc_dt.py): their law on the
    measured (v, w) and the errors (ev, ew), the voltage limit, their observer (the continuous ESO (L6), or
    the discrete one (L11) with the driver model); (u_r, u_l, S_v, S_w).  The paper's NESO, which needs
    dV/dt, does not run (its states stay at their initial values).  Not inlined (control() is, into rhs and
    digital_update, which both pass it data pointers: one signature), so compiled once; only the variants'
    runs pay for the call (a few per cent per step; the paper's laws' runs are unchanged)."""
    dvc, dwc = x[X.dv_c], x[X.domega_c]
    sp = p.run.dynamic == PTNFTSMC_SP
    if sp:
        u_r, u_l, Sv, Sw = ptnftsmc_sp(x, v, w, ev, ew, dvc, dwc, p, dx)
    elif p.run.dynamic == PTNFTSMC_DT and p.digital.sample_time > 0.0:
        u_r, u_l, Sv, Sw = ptnftsmc_dt(x, v, w, ev, ew, dvc, dwc, p, dx)
    elif p.run.dynamic == PTNFTSMC_DT:  # only simulation.initial_state, for the kinematic command at t = 0
        return 0.0, 0.0, 0.0, 0.0
    else:
        raise ValueError("not a first-order law")
    u_max = p.sim.u_max
    clipped = abs(u_r) > u_max or abs(u_l) > u_max
    u_r = min(max(u_r, -u_max), u_max)
    u_l = min(max(u_l, -u_max), u_max)
    clamp_integrals(x, ev, ew, clipped, p.ptnftsmc_sp.anti_windup if sp else p.ptnftsmc_dt.anti_windup, dx)
    if sp:
        a0v, a0w, b0v, b0w = first_order_coefficients(p)
        dx[X.vh_v], dx[X.F0_hat_v] = eso_rhs(v, x[X.vh_v], x[X.F0_hat_v], b0v * (u_r + u_l), a0v * v, p.observer)
        dx[X.vh_w], dx[X.F0_hat_w] = eso_rhs(w, x[X.vh_w], x[X.F0_hat_w], b0w * (u_r - u_l), a0w * w, p.observer)
        dx[X.ua_r], dx[X.ua_l] = 0.0, 0.0
    else:
        observer_rates(x, v, w, u_r, u_l, p, dx)
    for q in (X.xh1_v, X.xh1_w, X.xh2_v, X.xh2_w, X.F_hat_v, X.F_hat_w):
        dx[q] = 0.0
    return u_r, u_l, Sv, Sw


@njit(nogil=True)
def closed_loop(t, x, u, p, dx, out):
    """rhs() on arrays x, dx, out (N_STATE, N_STATE, N_OUT): what Python calls; the loops call rhs()."""
    rhs(t, pointer(x), u, p, pointer(dx), pointer(out))


@njit(nogil=True)
def rhs(t, x, u, p, dx, out):
    """d/dt of the closed-loop state into dx; recorded signals into out; u = inputs(t, f1, f2, p); x, dx and
    out are data pointers (views.pointer) of the state, its derivative and the signals.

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
        err = pose_error(x[X.x], x[X.y], x[X.theta], xr, yr, thr)
    else:  # the controller measures the true pose: its pose error is the one recorded
        u_r, u_l, err = control(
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
    out[Y.e_x], out[Y.e_y], out[Y.e_theta] = err
    out[Y.u_r], out[Y.u_l] = u_pr, u_pl
    out[Y.F_m_v], out[Y.F_m_w] = vddot - bu_v - gv, wddot - bu_w - gw
    a0v, a0w, b0v, b0w = first_order_coefficients(p)
    out[Y.F0_v] = vdot - a0v * x[X.v] - b0v * (u_pr + u_pl)
    out[Y.F0_w] = wdot - a0w * x[X.omega] - b0w * (u_pr - u_pl)
    out[Y.dv], out[Y.domega] = vdot, wdot


@njit(nogil=True)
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
    u_r, u_l, _ = control(
        t, pointer(x), px, py, pth, v, w, vdot, wdot, (u[2], u[3], u[4], u[5], u[6]), p, pointer(dxc), pointer(out)
    )
    for q in range(CTRL_FIRST, CTRL_END):
        x[q] += Ts * dxc[q]
    x[X.u_hold_r], x[X.u_hold_l] = u_r, u_l
