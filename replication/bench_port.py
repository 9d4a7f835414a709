"""The benchmark's baseline (``make bench``): a plain numba port of the closed loop, written the obvious way.

The same equations as engine/closed_loop.py for the continuous controller of the default reading on the
circle (lumped disturbance, no voltage limit, no mismatch): Theorem 1 or the classical kinematic law, the
command filter, PTNFTSMC / FTNFTSMC / AITSMC, the NESO and the full-order plant, classical RK4 at a fixed
step and the trapezoid RMS integrals.  It is what a competent person would write without tuning: one
right-hand side that returns a new array, RK4 with array expressions, sig(x)^a = sign(x) |x|^a as printed
(eq. 13), one branch per law code in the right-hand side, parameters in one named tuple of floats.
It exists only to be timed against the package's kernel on the same run (bench.py); its RMS agrees with
the package's to round-off (tests/test_bench_port.py).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numba as nb
import numpy as np

FIELDS = (
    "kin dyn neso radius cy rate m I R r Rm Lm kt ke N wf k1 k2 b1 b2 b3 b4 b5 b6 b7 eps_k kx ky kth "
    "alpha beta p1 q1 eps_d c1 c2 c3 c4 phi floor l1 l2 g1 g2 Kp Kd fc1 fc2 al1 al2 am aalpha abeta ak "
    "kap1 kap2 kap3 fal_a fal_s"
)
Port = namedtuple("Port", FIELDS)
N = 22  # x y th v w i_r i_l z v_c w_c dv_c dw_c xh1_v xh1_w xh2_v xh2_w xh3_v xh3_w ai_v ai_w g_v g_w


def port_params(params) -> Port:
    """The port's parameters from a RunParams of the default reading on the circle (else ValueError)."""
    c, k = params.controller, params.kernel()
    ok = (
        params.trajectory.name == "circle"
        and params.disturbance.entry == "lumped"
        and not params.digital.sampled
        and math.isinf(params.sim.u_max)
        and params.mismatch.m_factor == params.mismatch.I_factor == 1.0
        and getattr(c.kinematic, "vc_form", "exact") == "exact"
        and getattr(c.kinematic, "sign_layer", 0.0) == 0.0
        and getattr(c.dynamic, "reaching", "proof") == "proof"
        and getattr(c.dynamic, "surface", "damped") == "damped"
        and getattr(c.dynamic, "adaptive_law", "leaky") == "leaky"
    )
    if not ok:
        raise ValueError("the plain port covers the continuous default reading on the circle only")
    pl, t1, pt, ft, ai, ob, cl = k.plant, k.theorem1, k.ptnftsmc, k.ftnftsmc, k.aitsmc, k.observer, k.classical
    return Port(
        *(k.run.kinematic, k.run.dynamic, float(params.neso), k.circle.radius, k.circle.center_y, k.run.rate),
        *(pl.m, pl.I, pl.R, pl.r, pl.R_m, pl.L_m, pl.k_tau, pl.k_e, pl.N, k.command_filter.omega),
        *(t1.k1, t1.k2, t1.b1, t1.b2, t1.b3, t1.b4, t1.b5, t1.b6, t1.b7, t1.eps, cl.kx, cl.ky, cl.ktheta),
        *(pt.alpha, pt.beta, pt.p1, pt.q1, pt.eps, pt.c1, pt.c2, pt.c3, pt.c4, pt.sat_layer, pt.edot_floor),
        *(ft.lambda1, ft.lambda2, ft.gamma1, ft.gamma2, ft.Kp, ft.Kd, ft.c1, ft.c2),
        *(ai.lambda1, ai.lambda2, ai.m_ratio, ai.alpha, ai.beta, ai.k),
        *(ob.kappa1, ob.kappa2, ob.kappa3, ob.fal_alpha, ob.fal_sigma),
    )


@nb.njit(cache=True)
def sig(x, a):
    return np.sign(x) * np.abs(x) ** a


@nb.njit(cache=True)
def errors(t, x, P):
    """Reference of the circle and the pose error (14) at t."""
    w = P.rate
    xr, yr, thr = P.radius * np.sin(w * t), P.cy - P.radius * np.cos(w * t), w * t
    dx, dy = xr - x[0], yr - x[1]
    eth = thr - x[2]
    if eth > np.pi or eth <= -np.pi:
        eth = np.arctan2(np.sin(eth), np.cos(eth))
    ex = np.cos(x[2]) * dx + np.sin(x[2]) * dy
    ey = -np.sin(x[2]) * dx + np.cos(x[2]) * dy
    return ex, ey, eth, P.radius * w, w


@nb.njit(cache=True)
def dynamic_law(e, de, ai, gam, P):
    """(w, d ai/dt, d gamma/dt) of the dynamic law P.dyn for one channel."""
    if P.dyn == 0:  # PTNFTSMC, reaching inside (beta/q1) |de|^(1-q1) (...)
        S = e + sig(e, P.p1) / P.alpha + sig(de, P.q1) / P.beta
        rch = P.c1 * S + P.c2 * sig(S, 1 - P.eps_d) + P.c3 * sig(S, 1 + P.eps_d) + P.c4 * min(max(S / P.phi, -1), 1)
        a = de * (1 + P.p1 / P.alpha * np.abs(e) ** (P.p1 - 1))
        return P.beta / P.q1 * max(np.abs(de), P.floor) ** (1 - P.q1) * (a + rch), 0.0, 0.0
    if P.dyn == 1:  # FTNFTSMC
        S = e + P.l1 * sig(e, P.g1) + P.l2 * sig(de, P.g2)
        eq = (1 + P.g1 * P.l1 * np.abs(e) ** (P.g1 - 1)) * sig(de, 2 - P.g2) / (P.l2 * P.g2)
        return eq + P.Kp * sig(S, P.fc1) + P.Kd * sig(S, P.fc2), 0.0, 0.0
    ts = P.al2 * sig(e, P.am)  # AITSMC, damped surface, leaky adaptive gain
    S = de + P.al1 * e + ai
    return P.al1 * de + ts + gam * sig(S, P.aalpha) + P.abeta * S, ts, (np.abs(S) - gam) / P.ak


@nb.njit(cache=True)
def rhs(t, x, f, P):
    dx = np.zeros(N)
    ex, ey, eth, vr, wr = errors(t, x, P)
    if P.kin == 0:  # Theorem 1, exact v_c form
        wc = wr + P.k2 * np.arctan(ey) + P.b1 * eth + P.b2 * sig(eth, 1 - P.eps_k) + P.b3 * sig(eth, 1 + P.eps_k)
        phx = (P.k1 + P.b1) * ex - P.k2 * np.arctan(ey) + P.b2 * sig(ex, 1 - P.eps_k) + P.b3 * sig(ex, 1 + P.eps_k)
        zeta = ex + x[7]
        reach = P.b4 * zeta + P.b5 * sig(zeta, 1 - P.eps_k) + P.b6 * sig(zeta, 1 + P.eps_k) + P.b7 * np.sign(zeta)
        vc = vr * np.cos(eth) + wc * ey + phx + reach
        dx[7] = phx
    else:  # classical
        vc = vr * np.cos(eth) + P.kx * ex
        wc = wr + vr * P.ky * ey + vr * P.kth * np.sin(eth)
    dx[8], dx[9], dx[10], dx[11] = x[10], x[11], P.wf**2 * (vc - x[8]) - 2 * P.wf * x[10], 0.0
    dx[11] = P.wf**2 * (wc - x[9]) - 2 * P.wf * x[11]
    # body acceleration from the currents, and the reduced model (7)
    v, w = x[3], x[4]
    vdot = P.N * P.kt / P.r * (x[5] + x[6]) / P.m
    wdot = P.R * P.N * P.kt / P.r * (x[5] - x[6]) / P.I
    Bv, Bw = P.N * P.kt / (P.m * P.r * P.Lm), P.R * P.N * P.kt / (P.r * P.I * P.Lm)
    gv = -P.Rm / P.Lm * vdot - 2 * P.N**2 * P.ke * P.kt / (P.m * P.r**2 * P.Lm) * v
    gw = -P.Rm / P.Lm * wdot - 2 * P.R**2 * P.N**2 * P.ke * P.kt / (P.r**2 * P.I * P.Lm) * w
    wv, dx[18], dx[20] = dynamic_law(x[8] - v, x[10] - vdot, x[18], x[20], P)
    ww, dx[19], dx[21] = dynamic_law(x[9] - w, x[11] - wdot, x[19], x[21], P)
    bv = dx[10] - gv + wv - P.neso * x[16]
    bw = dx[11] - gw + ww - P.neso * x[17]
    ur, ul = 0.5 * (bv / Bv + bw / Bw), 0.5 * (bv / Bv - bw / Bw)
    for c, V, bu, g in ((0, v, Bv * (ur + ul), gv), (1, w, Bw * (ur - ul), gw)):  # NESO (24), fal (25)
        e = V - x[12 + c]
        fal = sig(e, P.fal_a) if np.abs(e) > P.fal_s else e / P.fal_s ** (1 - P.fal_a)
        dx[12 + c] = x[14 + c] + P.kap1 * fal
        dx[14 + c] = x[16 + c] + P.kap2 * fal + bu + g
        dx[16 + c] = P.kap3 * fal
    dur, dul = 0.5 * (f[0] / Bv + f[1] / Bw), 0.5 * (f[0] / Bv - f[1] / Bw)  # lumped entry: u + B_m^-1 f
    emf = P.ke * P.N / P.r
    dx[0], dx[1], dx[2], dx[3], dx[4] = v * np.cos(x[2]), v * np.sin(x[2]), w, vdot, wdot
    dx[5] = (ur + dur - P.Rm * x[5] - emf * (v + P.R * w)) / P.Lm
    dx[6] = (ul + dul - P.Rm * x[6] - emf * (v - P.R * w)) / P.Lm
    return dx


@nb.njit(cache=True)
def simulate(x0, P, noise, hold, h, n):
    """RK4 over n steps of h [s]; returns (Int (e_x^2 + e_y^2) dt, Int e_theta^2 dt, final state)."""
    x = x0.copy()
    sq_xy = sq_th = 0.0
    ex, ey, eth, _, _ = errors(0.0, x, P)
    for i in range(n):
        t = i * h
        f = noise[min(i // hold, noise.shape[0] - 1)]
        k1 = rhs(t, x, f, P)
        k2 = rhs(t + h / 2, x + h / 2 * k1, f, P)
        k3 = rhs(t + h / 2, x + h / 2 * k2, f, P)
        k4 = rhs(t + h, x + h * k3, f, P)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ex1, ey1, eth1, _, _ = errors(t + h, x, P)
        sq_xy += h / 2 * (ex**2 + ey**2 + ex1**2 + ey1**2)
        sq_th += h / 2 * (eth**2 + eth1**2)
        ex, ey, eth = ex1, ey1, eth1
    return sq_xy, sq_th, x


def port_state(x0: np.ndarray) -> np.ndarray:
    """The port's 22 states from the package's initial state (state.py layout: the first 22 agree)."""
    return np.ascontiguousarray(x0[:N])
