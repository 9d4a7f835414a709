"""NESO (24)-(30): Hurwitz bandwidth gains, a positive definite Lyapunov P, and estimation of a
constant lumped disturbance in closed form time 12/omega0 (to 1 %), integrated by scipy independently."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from replication.model.gains import bandwidth_gains
from replication.model.observer import error_matrix, lyapunov_P, neso_rhs
from replication.model.plant import B_m_times, g_m, reduced_rhs

OMEGA0 = [10.0, 50.0, 150.0, 300.0, 1000.0]


@pytest.mark.parametrize("w0", OMEGA0)
def test_characteristic_polynomial_is_hurwitz(w0):
    k1, k2, k3 = bandwidth_gains(w0)
    roots = np.roots([1.0, k1, k2, k3])
    assert np.all(roots.real < 0), (w0, roots)
    np.testing.assert_allclose(roots, -w0, rtol=1e-4)  # (s + w0)^3
    eig = np.linalg.eigvals(error_matrix(k1, k2, k3))
    assert np.all(eig.real < 0) and eig.size == 6, (w0, eig)


@pytest.mark.parametrize("w0", OMEGA0)
def test_lyapunov_equation_has_positive_definite_solution(w0):
    A = error_matrix(*bandwidth_gains(w0))
    for Q in (np.eye(6), np.diag(np.arange(1.0, 7.0))):
        P = lyapunov_P(A, Q)
        np.testing.assert_allclose(A.T @ P + P @ A + Q, 0, atol=1e-8 * np.abs(P).max() * w0)
        np.testing.assert_allclose(P, P.T, rtol=1e-9, atol=1e-12)
        assert np.linalg.eigvalsh(0.5 * (P + P.T)).min() > 0, (w0, np.linalg.eigvalsh(P))


@pytest.mark.parametrize("w0", [50.0, 150.0, 300.0])
@pytest.mark.parametrize("Fm", [(-500.0, 5.0), (5.0, -500.0), (0.1, 0.1)])
def test_constant_disturbance_estimated(params_of, w0, Fm):
    p = params_of(f"observer.omega0={w0}")
    k = p.kernel()
    u = (2.0, 1.0)  # constant armature voltages [V], open loop
    dx = np.empty(7)

    def f(t, s):
        x, xh = s[:7], s[7:]
        reduced_rhs(x, u[0], u[1], Fm[0], Fm[1], k, dx)
        out = dx.copy()
        bu = B_m_times(u[0], u[1], k)
        g = g_m(x[3], x[4], x[5], x[6], k)
        d = np.empty(6)
        for c in range(2):
            d[c], d[2 + c], d[4 + c] = neso_rhs(x[3 + c], xh[c], xh[2 + c], xh[4 + c], bu[c], g[c], k.observer)
        return np.concatenate([out, d])

    T = 12.0 / w0
    sol = solve_ivp(f, (0, T), np.zeros(13), method="LSODA", rtol=1e-9, atol=1e-10)
    est = sol.y[11:13, -1]
    for c in range(2):
        assert abs(est[c] - Fm[c]) <= 0.01 * max(abs(Fm[c]), 1.0), (
            f"w0={w0} F_m={Fm}: x3^ = {est} at t = 12/w0 = {T:.3f} s"
        )
