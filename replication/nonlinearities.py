"""Scalar nonlinearities shared by every law.

sig (eq. 13)
    sig(x)^a = sgn(x) |x|^a, a > 0.

sat (Remark 5)
    sat(x / phi) replaces sgn(x) in the discontinuous terms (b7 sgn(zeta), c4 sign(S)); phi is the
    boundary-layer width, which the paper never gives (deviation D-SAT). phi = 0 means the true sign.

fal (eq. 25, with the second case read as |e| <= sigma, deviation D-FAL)
    fal(e, a, sigma) = |e|^a sgn(e)        if |e| > sigma
                     = e / sigma^(1 - a)   if |e| <= sigma

The predefined-time gains of Lemma 1 that multiply these terms are derived in gains.py.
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
