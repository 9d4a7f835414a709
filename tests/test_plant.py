"""The full-order physics (pose, body velocities, armature currents) and the reduced design model (7)
agree, integrated independently by scipy; (7)'s matrices equal the Jacobians of the physics."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from replication.model.plant import acceleration, currents_from_acceleration, plant_rhs, reduced_matrices, reduced_rhs


def voltages(t):
    return 3.0 + np.sin(5 * t), 2.0 + np.cos(3 * t)


@pytest.mark.parametrize("F", [(0.0, 0.0), (0.5, 0.1), (-2.0, 1.5)])
def test_full_order_and_reduced_model_agree(params_of, F):
    k = params_of().kernel()
    F1, F2 = F
    pl = k.plant
    Fm = (-pl.R_m * F1 / (pl.m * pl.L_m), -pl.R_m * F2 / (pl.I * pl.L_m))  # (7) with dF/dt = 0
    dx = np.empty(7)

    def full(t, x):
        plant_rhs(x, *voltages(t), F1, F2, k, dx)
        return dx.copy()

    def red(t, x):
        reduced_rhs(x, *voltages(t), Fm[0], Fm[1], k, dx)
        return dx.copy()

    x0 = np.array([0.1, -0.2, 0.3, 0.05, 0.1, 0.2, -0.1])
    vdot0, wdot0 = acceleration(x0, F1, F2, k)
    r0 = np.concatenate([x0[:5], [vdot0, wdot0]])
    T = 2.0
    opts = dict(method="LSODA", rtol=1e-10, atol=1e-12, dense_output=True)
    a, b = solve_ivp(full, (0, T), x0, **opts), solve_ivp(red, (0, T), r0, **opts)
    t = np.linspace(0, T, 401)
    xa, xb = a.sol(t), b.sol(t)
    scale = np.abs(xa[:5]).max(axis=1) + 1e-3
    err = np.abs(xa[:5] - xb[:5]).max(axis=1) / scale
    assert err.max() < 1e-6, f"F={F}: relative pose/velocity mismatch {err}"
    # and the reduced model's dV/dt is the physics' acceleration
    acc = np.array([acceleration(xi, F1, F2, k) for xi in xa.T]).T
    np.testing.assert_allclose(xb[5:], acc, rtol=1e-6, atol=1e-6 * np.abs(acc).max())


def test_reduced_matrices_are_jacobians_of_the_physics(params_of):
    """d2V/dt2 of the physics, by finite differences in u, V and dV/dt, gives B_m, C_m and A_m."""
    k = params_of().kernel()
    A, B, C = reduced_matrices(k)
    pl = k.plant
    g = pl.N * pl.k_tau / pl.r
    M = np.diag([pl.m, pl.I])
    Ebar = np.array([[1.0, 1.0], [pl.R, -pl.R]])

    def vddot(u, V, Vdot):
        i_r, i_l = currents_from_acceleration(Vdot[0], Vdot[1], 0.0, 0.0, k)
        x = np.array([0, 0, 0, V[0], V[1], i_r, i_l])
        dx = np.empty(7)
        plant_rhs(x, u[0], u[1], 0.0, 0.0, k, dx)
        return np.linalg.solve(M, g * Ebar @ dx[5:7])

    u0, V0, D0 = np.array([1.0, 0.5]), np.array([0.3, 0.2]), np.array([0.1, -0.2])
    J = lambda fn: np.column_stack([(fn(d) - fn(-d)) / 2e-3 for d in np.eye(2) * 1e-3])  # noqa: E731
    for name, jac, want in (
        ("B_m", J(lambda d: vddot(u0 + d, V0, D0)), B),
        ("C_m", J(lambda d: vddot(u0, V0 + d, D0)), C),
        ("A_m", J(lambda d: vddot(u0, V0, D0 + d)), A),
    ):
        np.testing.assert_allclose(jac, want, rtol=1e-7, atol=1e-9 * np.abs(want).max(), err_msg=name)
    assert A[0, 0] < 0 and C[0, 0] < 0 and C[1, 1] < 0 and B[1, 1] < 0 < B[1, 0]
