"""Scalar nonlinearities shared by every law, and the predefined-time gains of Lemma 1.

sig (eq. 13)
    sig(x)^a = sgn(x) |x|^a, a > 0.

sat (Remark 5)
    sat(x / phi) replaces sgn(x) in the discontinuous terms (b7 sgn(zeta), c4 sign(S)); phi is the
    boundary-layer width, which the paper never gives (deviation D-SAT). phi = 0 means the true sign.

fal (eq. 25, with the second case read as |e| <= sigma, deviation D-FAL)
    fal(e, a, sigma) = |e|^a sgn(e)        if |e| > sigma
                     = e / sigma^(1 - a)   if |e| <= sigma

Lemma 1, re-derived (the extraction lost the fraction bars)
    If  dV/dt <= -(2 / (a Tc)) (2 V + V^(1 - a/2) + V^(1 + a/2)),  0 < a < 1,  then V reaches 0 before
    Tc.  Proof: with z = V^(a/2), dV / V^(1 - a/2) = (2/a) dz, and
        T = (a Tc / 2) Int_0^inf dV / (V^(1-a/2) (1 + V^(a/2))^2) = Tc Int_0^inf dz / (1 + z)^2 = Tc.
    The bound is reached only as V(0) -> inf, so it is tight.

    For a scalar error x with V = x^2 / 2 the law  dx/dt = -(g1 x + g2 sig(x)^(1-a) + g3 sig(x)^(1+a))
    gives dV/dt = -(g1 x^2 + g2 |x|^(2-a) + g3 |x|^(2+a)), which equals the right-hand side above iff
        g1 = 2 / (a Tc),  g2 = (2 / (a Tc)) (1/2)^(1 - a/2),  g3 = (2 / (a Tc)) (1/2)^(1 + a/2).
    These are b1..b3 (Tc = T1), b4..b6 (Tc = T2) and c1..c3 (Tc = T3).  The printed c2, c3
    (exponents 1 -/+ 1/eps) do not follow this pattern; we use the pattern (deviation D-C23).
"""
from __future__ import annotations

import numba as nb


@nb.njit(cache=True, inline="always")
def sig(x, a):
    """sgn(x) |x|^a (eq. 13); 0 at x = 0 for every a > 0."""
    if x > 0.0:
        return x**a
    if x < 0.0:
        return -((-x) ** a)
    return 0.0


@nb.njit(cache=True, inline="always")
def switch(x, phi):
    """sgn(x) when phi == 0, else sat(x / phi) (Remark 5)."""
    if phi <= 0.0:
        return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)
    y = x / phi
    return 1.0 if y > 1.0 else (-1.0 if y < -1.0 else y)


@nb.njit(cache=True, inline="always")
def fal(e, a, sigma):
    """fal(e, a, sigma) of eq. (25): power law outside |e| <= sigma, linear inside, continuous."""
    if abs(e) > sigma:
        return sig(e, a)
    return e / sigma ** (1.0 - a)


def predefined_time_gains(eps: float, Tc: float) -> tuple[float, float, float]:
    """(g1, g2, g3) such that dx/dt = -(g1 x + g2 sig^(1-eps) + g3 sig^(1+eps)) settles before Tc [s]."""
    g1 = 2.0 / (eps * Tc)
    return g1, g1 * 0.5 ** (1.0 - eps / 2.0), g1 * 0.5 ** (1.0 + eps / 2.0)


def lemma1_settling_time(x0: float, eps: float, Tc: float) -> float:
    """Exact settling time [s] of the scalar Lemma-1 system from |x(0)| = x0 (equality case).

    T(x0) = Tc z0 / (1 + z0),  z0 = V0^(eps/2),  V0 = x0^2 / 2  (from the integral in the docstring).
    """
    z0 = (0.5 * x0 * x0) ** (eps / 2.0)
    return Tc * z0 / (1.0 + z0)
