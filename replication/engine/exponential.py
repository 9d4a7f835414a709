"""The exponential integrator of the sampled runs (``sim.integrator = exponential``): the plant's linear
part solved exactly over each step, the rest by classical RK4 over those exact values.

Why.  A continuous controller cancels the motors' electrical pole inside every RK4 stage (the laws act
through B_m on d2V/dt2).  A sampled one holds its voltages between the samples, and then the armature
    L_m di/dt = u - R_m i - k_e omega_m
has its own pole -R_m/L_m = -14,890 1/s.  Explicit RK4 is stable only for |z| < 2.79, z = -R_m h / L_m,
so h < 0.19 ms; its amplification 1 + z + z^2/2 + z^3/6 + z^4/24 is 1.2e3 at h = 1 ms.

Split.  Between two samples the heading, velocities, currents and wheel angles are linear with an input
constant over the step: the armatures L_m di/dt = u - R_m i - k_e N (v +- R omega)/r, with u the held
voltage u_hold or, with a driver lag, its output (lag du_act/dt = u_hold - u_act); the body
m dv/dt = (N k_tau/r)(i_r + i_l) - F1, I domega/dt = R (N k_tau/r)(i_r - i_l) - F2; dtheta/dt = omega,
dphi/dt = (v +- R omega)/r.  So on the block S = (theta, v, omega, i_r, i_l, phi_r, phi_l[, u_act_r, u_act_l])
(block(), linear_part()) f = A y_S + n with n constant over a step: the held voltages and the disturbance
(held on step boundaries; tests/test_exponential.py checks that f - A y_S does not depend on the state).
Off the block: the position (dx/dt = v cos(theta), dy/dt = v sin(theta)) and the states that stand still
between samples (the controller's, the held voltages, the encoder's).

Exactness.  Variation of constants, with n constant:
    y_S(t + s) = e^(sA) y_S(t) + s phi1(sA) n,   phi1(Z) = Z^-1 (e^Z - 1) = sum_j Z^j / (j + 1)!,
the exact solution for any s, A and h: the currents' transient e^(-R_m s/L_m) after a new sample, their
steady value (u - k_e omega_m)/R_m, the body's response, the heading, the wheel angles.  e^Z and phi1(Z)
come from one matrix exponential, expm([[Z, I], [0, 0]]) = [[e^Z, phi1(Z)], [0, I]] (scipy), at Z = hA and
hA/2, once per run.

The step.  RK4's stages and update on every state, except that the block takes its exact values:
    k1 = f(t, y);  n = k1_S - A y_S
    a = y + (h/2) k1,  a_S = e^(hA/2) y_S + (h/2) phi1(hA/2) n;   k2 = f(t + h/2, a)
    b = y + (h/2) k2,  b_S = a_S;                                k3 = f(t + h/2, b)
    c = y + h k3,      c_S = e^(hA) y_S + h phi1(hA) n;           k4 = f(t + h, c)
    y+ = y + h (k1 + 2 k2 + 2 k3 + k4)/6 off the block,  y+_S = c_S.
This is ETDRK4 (Cox and Matthews 2002) with the block's n constant: all four of its stage values of n are
equal there, and its stages and weights reduce to the above (its weights b1 + 2 b2 + b4 sum to phi1); so
it costs three small matrix products per step instead of ETDRK4's ten.  Off the block it is classical RK4
(order 4), here the quadrature of Int v cos(theta) dt, Int v sin(theta) dt over exact stage values of v
and theta; its error comes from v's second derivative carrying the currents' transient, about
(h/6 - L_m/R_m) L_m/R_m times the acceleration's jump per step, 7e-9 m per step and m/s^2 at h = 1 ms.
A nonlinear term added to a block row would make n vary over the step; the check above then fails.

Not the integrating-factor (Lawson) RK4.  Lawson applies RK4 to e^(-tA) y: exact for the homogeneous
part, but for a constant n it gives y+ = e^z y + (h/6) (e^z + 4 e^(z/2) + 1) n on a current, whose fixed
point at z = -14.9 (h = 1 ms) is h n/6, 2.5 times the true steady current n L_m/R_m: under a held voltage
the current would settle 2.5 times too high.  Nor the diagonal -R_m/L_m alone: v would integrate the
current's fast transient by RK4's Simpson weights, 10 % of the velocity increment off after a voltage
step at h = 1 ms (measured: a 21 % RMS change on an AITSMC run at 1 kHz; 2 % with the block; the wheel
angles off the block moved the encoder counts, 7e-4 against 9e-7 with them in it).
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from ..model.state import X

E, E2, Q, P = range(4)  # the coefficient table's layers: e^(hA), e^(hA/2), (h/2) phi1(hA/2), h phi1(hA)


def block(params) -> np.ndarray:
    """The states integrated exactly, in linear_part's order: heading, velocities, currents, and the
    driver's outputs when digital.actuator_lag > 0."""
    lag = (X.u_act_r, X.u_act_l) if params.digital.actuator_lag > 0 else ()
    return np.array([X.theta, X.v, X.omega, X.i_r, X.i_l, X.phi_r, X.phi_l, *lag])


def linear_part(params) -> np.ndarray:
    """A on block(params): the derivative of every block state is A @ y[block] plus a term constant between
    two samples (the held voltages, the disturbance); the same parameters as plant.plant_rhs and
    closed_loop.closed_loop."""
    pl, lag, blk = params.plant, params.digital.actuator_lag, block(params)
    at = {q: n for n, q in enumerate(blk)}
    A = np.zeros((len(blk), len(blk)))

    def add(row, col, value):
        A[at[row], at[col]] += value

    g, emf = pl.torque_gain, pl.emf_gain
    m_true, I_true = pl.m * params.mismatch.m_factor, pl.I * params.mismatch.I_factor
    add(X.theta, X.omega, 1.0)
    for i, u_act, s in ((X.i_r, X.u_act_r, 1.0), (X.i_l, X.u_act_l, -1.0)):
        add(X.v, i, g / m_true)
        add(X.omega, i, s * pl.R * g / I_true)
        add(i, i, -pl.R_m / pl.L_m)
        add(i, X.v, -emf / pl.L_m)
        add(i, X.omega, -s * emf * pl.R / pl.L_m)
        if lag > 0:  # the driver's output drives the armature; its input, the held voltage, is in N
            add(i, u_act, 1.0 / pl.L_m)
            add(u_act, u_act, -1.0 / lag)
    for phi, s in ((X.phi_r, 1.0), (X.phi_l, -1.0)):
        add(phi, X.v, 1.0 / pl.r)
        add(phi, X.omega, s * pl.R / pl.r)
    return A


def coefficients(A: np.ndarray, h: float) -> np.ndarray:
    """The step's table on the block: e^(hA), e^(hA/2), (h/2) phi1(hA/2), h phi1(hA), from
    expm([[Z, I], [0, 0]]) = [[e^Z, phi1(Z)], [0, I]]."""
    from scipy.linalg import expm

    n = A.shape[0]

    def e_phi1(Z):
        M = np.zeros((2 * n, 2 * n))
        M[:n, :n], M[:n, n:] = Z, np.eye(n)
        top = expm(M)[:n]
        return top[:, :n], top[:, n:]

    e, p1 = e_phi1(h * A)
    e2, q1 = e_phi1(h * A / 2)
    return np.array([e, e2, h / 2 * q1, h * p1])


def step_table(params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(block, A, coefficients(A, sim.step)): integrate_exponential's last three arguments for ``params``."""
    A = linear_part(params)
    return block(params), A, coefficients(A, params.sim.step)


@njit(nogil=True, inline="always")
def held_input(k, blk, A, x, n):
    """n = k_S - A x_S: the block's input, constant over the step (k = f(t, x))."""
    m = blk.shape[0]
    for a in range(m):
        s = k[blk[a]]
        for b in range(m):
            s -= A[a, b] * x[blk[b]]
        n[a] = s


@njit(nogil=True, inline="always")
def exact_block(co, le, lp, x, blk, n, xs):
    """xs_S = co[le] x_S + co[lp] n: the block's exact value (le, lp = E, P: at t + h; E2, Q: at t + h/2)."""
    m = blk.shape[0]
    for a in range(m):
        s = 0.0
        for b in range(m):
            s += co[le, a, b] * x[blk[b]] + co[lp, a, b] * n[b]
        xs[blk[a]] = s
