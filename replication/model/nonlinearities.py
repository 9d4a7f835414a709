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

Cost.  pow() is most of the closed loop's time, so the laws call it as rarely as the algebra allows:
``power`` uses sqrt for the exponents 1/2 and 3/2 (Table 2's eps, several baseline exponents), and
``sig_pair`` gives the pair sig(x)^(1-a), sig(x)^(1+a) of every predefined-time law from one power,
as x / |x|^a and x |x|^a.  Both equal the textbook forms up to round-off (tests/test_nonlinearities.py).
"""

from __future__ import annotations

import math

from ..jit import njit


@njit(inline="always")
def power(ax, a):
    """ax^a for ax >= 0 (sqrt instead of pow for a = 1/2 and 3/2)."""
    if a == 0.5:
        return math.sqrt(ax)
    if a == 1.5:
        return ax * math.sqrt(ax)
    return ax**a


@njit(inline="always")
def sig(x, a):
    """sgn(x) |x|^a (eq. 13); 0 at x = 0 for every a > 0."""
    if x > 0.0:
        return power(x, a)
    if x < 0.0:
        return -power(-x, a)
    return 0.0


@njit(inline="always")
def sig_pair(x, a):
    """(sig(x)^(1-a), sig(x)^(1+a)) for 0 < a < 1 from one power |x|^a; (0, 0) at x = 0."""
    if x == 0.0:
        return 0.0, 0.0
    r = power(abs(x), a)
    return x / r, x * r


@njit(inline="always")
def switch(x, phi):
    """sgn(x) when phi == 0, else sat(x / phi) (Remark 5)."""
    if phi <= 0.0:
        return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)
    y = x / phi
    return 1.0 if y > 1.0 else (-1.0 if y < -1.0 else y)


@njit(inline="always")
def fal(e, a, sigma, scale):
    """fal(e, a, sigma) of eq. (25): power law outside |e| <= sigma, linear inside, continuous;
    scale = sigma^(1 - a) (ObserverParams.fal_scale, computed once per run)."""
    if abs(e) > sigma:
        return sig(e, a)
    return e / scale
