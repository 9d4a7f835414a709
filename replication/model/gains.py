"""Derived gains: Lemma 1's predefined-time gains (b1..b6 of Theorem 1, c1..c3 of Theorem 2) and the
NESO's bandwidth gains (Remark 3).  Pure Python: the parameter blocks compute their kernel values here.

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

NESO bandwidth gains (Remark 3, ref. [41]): kappa1 = 3 w0, kappa2 = 3 w0^2, kappa3 = w0^3, so that the
observer's error polynomial is s^3 + kappa1 s^2 + kappa2 s + kappa3 = (s + w0)^3 (observer.py).
"""

from __future__ import annotations

LEMMA1 = "(Lemma 1)"  # why eps is bounded: the lemma needs 0 < eps < 1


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


def bandwidth_gains(omega0: float) -> tuple[float, float, float]:
    """(kappa1 [1/s], kappa2 [1/s^2], kappa3 [1/s^3]) of Remark 3 for bandwidth omega0 [rad/s]."""
    return 3.0 * omega0, 3.0 * omega0**2, omega0**3


def lemma1_gain(T: str, i: int, doc: str) -> property:
    """Property of a parameter block: Lemma-1 gain number i (0, 1, 2) for the block's eps and its
    predefined time field ``T``."""
    return property(lambda s: predefined_time_gains(s.eps, getattr(s, T))[i], doc=doc)
