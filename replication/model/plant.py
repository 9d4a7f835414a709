"""The wheeled mobile robot with its two geared DC motors: full-order physics and the reduced model (7).

Kinematics (eq. 3), q = (x, y, theta), V = (v, omega):
    dx/dt = v cos(theta),  dy/dt = v sin(theta),  dtheta/dt = omega.

Rigid body (eqs 4-5). M = diag(m, m, I), C = 0, S(q) = [[cos th, 0], [sin th, 0], [0, 1]],
E(q) = (1/r) [[cos th, cos th], [sin th, sin th], [R, -R]], tau = (tau_r, tau_l):
    Mbar = S^T M S = diag(m, I),  Ebar = S^T E = (1/r) [[1, 1], [R, -R]],  F = S^T tau_d,
    dV/dt = Mbar^-1 (Ebar tau - F):
        m dv/dt     = (tau_r + tau_l) / r - F1
        I domega/dt = R (tau_r - tau_l) / r - F2
  R is half of the wheel track ("the distance between the two driving wheels is 2R").

DC motors with gearbox (eq. 6), i in {r, l}:
    L_m di_i/dt = u_i - R_m i_i - k_e omega_mi,   wheel torque tau_i = N k_tau i_i,
    motor speed omega_mi = N omega_wi,  omega_wr = (v + R omega) / r,  omega_wl = (v - R omega) / r.

State of the full-order plant: (x, y, theta, v, omega, i_r, i_l).  It is integrated as is; no reduced
form is used for the truth.

Reduced design model (7), derived by differentiating the body equations and substituting di/dt, with the
currents eliminated through  N k_tau (i_r + i_l) / r = m dv/dt + F1  (and the omega analogue):
    d2V/dt2 = B_m u + g_m(V, dV/dt) + F_m,   g_m = A_m dV/dt + C_m V,
    A_m = diag(-R_m/L_m, -R_m/L_m)
    B_m = [[ N k_tau/(m r L_m),    N k_tau/(m r L_m)],
           [ R N k_tau/(r I L_m), -R N k_tau/(r I L_m)]]
    C_m = diag(-2 N^2 k_e k_tau/(m r^2 L_m), -2 R^2 N^2 k_e k_tau/(r^2 I L_m))
    F_m = (-(dF1/dt)/m - R_m F1/(m L_m),  -(dF2/dt)/I - R_m F2/(I L_m)).
  This reproduces the printed A_m, B_m, C_m with their lost minus signs restored.  The printed F_m is
  this formula with F1 = f1/r and F2 = R f2/r, i.e. a disturbance entering as wheel torques
  (disturbance.py, entry "wheel_torque").

Model mismatch (beyond the paper, ``mismatch`` config): the physics uses m_true = m * m_factor and
I_true = I * I_factor, every controller and the NESO keep the Table-1 m and I.  Because the laws cancel
A_m dV/dt with the model's B_m, a mass error leaves (1 - m/m_true) A_m dV/dt uncancelled: for m_true < m
this is an unstable electrical mode of rate 0.25 R_m/L_m = 3700 1/s at m_factor = 0.8 (positive current
feedback through the acceleration measurement), not a numerical artefact.

The velocity derivative dV/dt is treated as measured (it is the x2 of the NESO (23) and the controllers
use g_m(V, dV/dt)); in the full-order plant it is the body acceleration computed from the currents and
the disturbance force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..jit import njit
from ..schema import param
from .state import X


@dataclass(frozen=True)
class PlantParams:
    """Table 1 (Qbot 2 with geared DC motors)."""

    R: float = param(0.115, gt=0, unit="m")  # half of the wheel track (the paper's 2R is the wheel distance)
    r: float = param(0.035, gt=0, unit="m")  # wheel radius; Table 1 prints "0.0.35" (D-R)
    R_m: float = param(5.39, gt=0, unit="ohm")  # armature resistance
    L_m: float = param(0.000362, gt=0, unit="H")  # armature inductance
    I: float = param(2.5, gt=0, unit="kg m^2")  # yaw inertia, as printed (D-KE)
    m: float = param(3.82, gt=0, unit="kg")  # mass
    N: float = param(30.0, gt=0, unit="-")  # gear ratio
    k_e: float = param(0.00114286, gt=0, unit="V s/rad")  # back-EMF constant as printed (D-KE)
    k_tau: float = param(0.1091348, gt=0, unit="N m/A")  # torque constant

    # the reduced model (7) and the motor equations in these parameters (derivation above)
    A_m = property(lambda s: -s.R_m / s.L_m, doc="diagonal of A_m [1/s]")
    B_v = property(lambda s: s.N * s.k_tau / (s.m * s.r * s.L_m), doc="B_m row 1 [m/s^3/V]")
    B_w = property(lambda s: s.R * s.N * s.k_tau / (s.r * s.I * s.L_m), doc="B_m row 2 [rad/s^3/V]")
    C_v = property(lambda s: -2.0 * s.N**2 * s.k_e * s.k_tau / (s.m * s.r**2 * s.L_m), doc="C_m[0, 0] [1/s^2]")
    C_w = property(lambda s: -2.0 * s.R**2 * s.N**2 * s.k_e * s.k_tau / (s.r**2 * s.I * s.L_m), doc="C_m[1, 1] [1/s^2]")
    torque_gain = property(lambda s: s.N * s.k_tau / s.r, doc="wheel force per armature current N k_tau / r [N/A]")
    emf_gain = property(lambda s: s.k_e * s.N / s.r, doc="back-EMF per body speed k_e N / r [V s/m]")


def reduced_matrices(p) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_m, B_m, C_m) of eq. (7) for the plant block ``p.plant`` of kernel ``p`` (its derived entries are
    PlantParams' properties A_m, B_v, B_w, C_v, C_w)."""
    pl = p.plant
    A = np.diag([pl.A_m, pl.A_m])
    B = np.array([[pl.B_v, pl.B_v], [pl.B_w, -pl.B_w]])
    C = np.diag([pl.C_v, pl.C_w])
    return A, B, C


@njit(inline="always")
def acceleration(x, F1, F2, p):
    """Measured body acceleration dV/dt = Mbar^-1 (Ebar N k_tau i - F) [m/s^2, rad/s^2] of the true
    robot (mass p.run.m_true, inertia p.run.I_true; the model's m, I unless mismatch is configured)."""
    g = p.plant.torque_gain
    vdot = (g * (x[X.i_r] + x[X.i_l]) - F1) / p.run.m_true
    wdot = (p.plant.R * g * (x[X.i_r] - x[X.i_l]) - F2) / p.run.I_true
    return vdot, wdot


@njit(inline="always")
def plant_rhs(x, u_r, u_l, F1, F2, p, dx):
    """d/dt of the full-order state (x, y, th, v, w, i_r, i_l) into dx[:N_PLANT].

    u_r, u_l: armature voltages [V];  F1 [N], F2 [N m]: generalised disturbance F = S^T tau_d of (5).
    """
    pl = p.plant
    th, v, w = x[X.theta], x[X.v], x[X.omega]
    dx[X.x] = v * np.cos(th)
    dx[X.y] = v * np.sin(th)
    dx[X.theta] = w
    dx[X.v], dx[X.omega] = acceleration(x, F1, F2, p)
    emf = pl.emf_gain
    dx[X.i_r] = (u_r - pl.R_m * x[X.i_r] - emf * (v + pl.R * w)) / pl.L_m
    dx[X.i_l] = (u_l - pl.R_m * x[X.i_l] - emf * (v - pl.R * w)) / pl.L_m


@njit(inline="always")
def g_m(v, w, vdot, wdot, p):
    """g_m(V, dV/dt) = A_m dV/dt + C_m V of eq. (7) [m/s^3, rad/s^3]."""
    pl = p.plant
    return pl.A_m * vdot + pl.C_v * v, pl.A_m * wdot + pl.C_w * w


@njit(inline="always")
def B_m_times(u_r, u_l, p):
    """B_m u of eq. (7)."""
    return p.plant.B_v * (u_r + u_l), p.plant.B_w * (u_r - u_l)


@njit(inline="always")
def B_m_solve(a1, a2, p):
    """u = B_m^-1 (a1, a2): the voltages [V] that produce d2V/dt2 contribution (a1, a2)."""
    s, d = a1 / p.plant.B_v, a2 / p.plant.B_w  # u_r + u_l, u_r - u_l
    return 0.5 * (s + d), 0.5 * (s - d)


@njit(inline="always")
def reduced_rhs(x, u_r, u_l, Fm1, Fm2, p, dx):
    """d/dt of the reduced state (x, y, th, v, w, dv/dt, dw/dt) under eq. (7) into dx[0:7]."""
    th, v, w = x[2], x[3], x[4]
    dx[0] = v * np.cos(th)
    dx[1] = v * np.sin(th)
    dx[2] = w
    dx[3] = x[5]
    dx[4] = x[6]
    gv, gw = g_m(v, w, x[5], x[6], p)
    bv, bw = B_m_times(u_r, u_l, p)
    dx[5] = bv + gv + Fm1
    dx[6] = bw + gw + Fm2


def currents_from_acceleration(vdot: float, wdot: float, F1: float, F2: float, p) -> tuple[float, float]:
    """Armature currents [A] that give body acceleration (vdot, wdot) under force F (inverse of acceleration)."""
    pl = p.plant
    g = pl.torque_gain
    s = (p.run.m_true * vdot + F1) / g  # i_r + i_l
    d = (p.run.I_true * wdot + F2) / (pl.R * g)  # i_r - i_l
    return 0.5 * (s + d), 0.5 * (s - d)
