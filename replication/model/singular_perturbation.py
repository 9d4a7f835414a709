"""The velocity loop with the armature inductance neglected (L_m -> 0): the design model of the first-order
variants of the proposed law (ptnftsmc_sp.py, ptnftsmc_dt.py; beyond the paper, REPORT.md Appendix K).

Why.  The reduced model (7) that Theorem 2 is designed on has relative degree two in the voltage because it
keeps the armature's electrical pole -R_m/L_m = -14,890 1/s, and the laws cancel it through
g_m(V, dV/dt) = A_m dV/dt + C_m V.  A voltage held over a sample period cannot cancel a pole whose time
constant, eps = L_m/R_m = 67 us, is a fifteenth of a 1 ms period.  Singular perturbation (Tikhonov) treats
the current as the fast state instead of cancelling it.

Derivation from (7), d2V/dt2 = B_m u + A_m dV/dt + C_m V + F_m with A_m = -(1/eps) I.  Multiply by eps:
    eps d2V/dt2 = eps B_m u - dV/dt + eps C_m V + eps F_m,
and set eps = 0 (the fast subsystem, the armature current, has the pole -1/eps, stable, so the slow
manifold is attracting):
    dV/dt = B_0 u + A_0 V + F_0,   B_0 = eps B_m = -B_m/A_m,   A_0 = eps C_m = -C_m/A_m,          (SP1)
    B_0 = [[ N k_tau/(m r R_m),  N k_tau/(m r R_m)], [R N k_tau/(r I R_m), -R N k_tau/(r I R_m)]],
    A_0 = diag(-2 N^2 k_e k_tau/(m r^2 R_m), -2 R^2 N^2 k_e k_tau/(r^2 I R_m)),
    F_0 = eps F_m = (-F1/m - eps (dF1/dt)/m, -F2/I - eps (dF2/dt)/I).
The same follows from the motors directly: at eps = 0 the armature is at its quasi-steady current
i = (u - k_e N omega_w)/R_m, and the body equations (4)-(5) give (SP1).  The velocity loop has relative degree
one in the voltage; it needs V, not dV/dt.  The neglected dynamics: the current's boundary layer, which decays
as exp(-t/eps) after each new sample (within 5 eps = 0.34 ms), and the motor driver's lag, which this model
does not contain (the discrete-time variant models it, below).  The recorded F_0 of a run (closed_loop.rhs)
is the residual dV/dt - A_0 V - B_0 u_act of the true robot: the disturbance plus everything (SP1) neglects.

Exact discretisation under the zero-order hold with a first-order driver (time constant tau, output u_a:
tau du_a/dt = u - u_a), one channel (mu = u_r + u_l for v, u_r - u_l for omega; the driver is linear and the
same on both wheels, so it acts on the channels as on the wheels; b0 = the channel's entry of B_0, a0 of
A_0), over one period Ts with mu and F_0 constant:
    V(k+1)   = e^(a0 Ts) V(k) + phi12 mu_a(k) + gam1 mu(k) + gamF F_0(k)                           (SP2)
    mu_a(k+1) = ad mu_a(k) + (1 - ad) mu(k),   ad = exp(-Ts/tau)
    phi12 = b0 (e^(a0 Ts) - ad)/(a0 + 1/tau),  gamF = (e^(a0 Ts) - 1)/a0,
    gam1  = (b0/tau) (gamF - tau (1 - ad))/(a0 + 1/tau)  (the integral of phi12(s)/tau over the period),
and without a driver (tau = 0) phi12 = 0, gam1 = b0 gamF.  a0 + 1/tau is a divided difference's
denominator; at a0 + 1/tau = 0 its limits apply (zoh_channel).  (SP2) neglects only the current's boundary
layer, exp(-Ts/eps) = 3e-7 of a step at 1 kHz.
"""

from __future__ import annotations

import math

from ..jit import njit


@njit(inline="always")
def first_order_coefficients(p):
    """(a0_v, a0_w [1/s], b0_v [m/s^2/V], b0_w [rad/s^2/V]) of (SP1) for the plant block p.plant."""
    pl = p.plant
    return -pl.C_v / pl.A_m, -pl.C_w / pl.A_m, -pl.B_v / pl.A_m, -pl.B_w / pl.A_m


@njit(inline="always")
def B0_solve(a1, a2, b0v, b0w):
    """u = B_0^-1 (a1, a2): the voltages [V] whose (SP1) acceleration is (a1, a2)."""
    s, d = a1 / b0v, a2 / b0w  # u_r + u_l, u_r - u_l
    return 0.5 * (s + d), 0.5 * (s - d)


@njit(inline="always")
def _phi(a, T):
    """(e^(a T) - 1)/a, T at a = 0."""
    z = a * T
    return T if abs(z) < 1e-12 else math.expm1(z) / a


@njit(inline="always")
def zoh_channel(a0, b0, Ts, tau):
    """(e^(a0 Ts), phi12, gam1, gamF, ad) of (SP2) for one channel: period Ts [s], driver lag tau [s] (0: none)."""
    gamF = _phi(a0, Ts)
    e0 = math.exp(a0 * Ts)
    if tau <= 0.0:
        return e0, 0.0, b0 * gamF, gamF, 0.0
    lam = 1.0 / tau
    ad = math.exp(-lam * Ts)
    c = a0 + lam
    if abs(c) * Ts < 1e-9:  # a0 = -1/tau: the limits of the divided differences
        return e0, b0 * Ts * ad, b0 * (1.0 - ad * (1.0 + lam * Ts)) / lam, gamF, ad
    return e0, b0 * (e0 - ad) / c, lam * b0 * (gamF - (1.0 - ad) / lam) / c, gamF, ad
