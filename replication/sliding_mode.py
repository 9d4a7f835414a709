"""Dynamic (inner-loop) laws, one channel at a time (v and omega are decoupled by B_m^-1).

Common setting.  e_V = V_c - V, de_V = dV_c - dV (eq. 33) and, from (7) with the disturbance kept,
    d2e_V = d2V_c - B_m u - g_m(V, dV) - F_m                                                 (34)
Each law returns w with  B_m u = d2V_c - g_m + w - n x3^  (n = 1 with NESO feedforward), so that
    d2e_V = -w - (F_m - n x3^).

PTNFTSMC, Theorem 2 (eqs 35-40).  Surface (35):
    S = e + (1/alpha) sig(e)^p1 + (1/beta) sig(de)^q1
    dS/dt = a + (q1/beta) |de|^(q1-1) d2e,   a = de (1 + (p1/alpha) |e|^(p1-1))               (36)
  with the predefined-time reaching term (c1..c3 from Lemma 1 with T3, see gains.py)
    Rch = c1 S + c2 sig(S)^(1-eps) + c3 sig(S)^(1+eps) + c4 sat(S / phi)          (Remark 5)
  and the equivalent control (39) = the a-term below.  Two placements of Rch (deviation D-REACH):
    proof:        w = (beta/q1) |de|^(1-q1) (a + Rch)  ->  dS/dt = -Rch + ..., the V4 of (43) exactly,
                  so S reaches the layer before T3; singular at de = 0 when q1 > 1, so |de| is floored
                  at ``edot_floor`` inside |de|^(1-q1).
    nonsingular:  w = (beta/q1) sig(de)^(2-q1) (1 + (p1/alpha)|e|^(p1-1)) + Rch
                  ->  dS/dt = -(q1/beta) |de|^(q1-1) Rch: bounded control, no T3 guarantee.
  Exponents (D-PQ): Table 2's q1 = 7/5, p1 = 5/3 make the surface nonsingular (2 - q1 > 0) and, on
  S = 0, de = -sig(beta (e + sig(e)^p1 / alpha))^(1/q1) with 1/q1 < 1: finite-time.  The text's
  0 < q1 < 1 (and Remark 4's q1 = 0.5) gives only asymptotic convergence on S = 0.

FTNFTSMC, Group 1 (ref. [36] as printed in Section 4):
    S = e + lambda1 sig(e)^gamma1 + lambda2 sig(de)^gamma2
    w = (1/(lambda2 gamma2)) (1 + gamma1 lambda1 |e|^(gamma1-1)) sig(de)^(2-gamma2)
        + Kp sig(S)^c1 + Kd sig(S)^c2
    -> dS/dt = -lambda2 gamma2 |de|^(gamma2-1) (Kp sig(S)^c1 + Kd sig(S)^c2).

AITSMC, Group 2 (ref. [17] as printed in Section 4; D-AITSMC, D-ADAPT):
    printed: S = de + Int(lambda1 e + lambda2 sig(e)^(m1/m2)),  w = lambda1 e + lambda2 sig(e)^(m1/m2) + sgm
             (the printed u is exactly this; on S = 0, d2e = -lambda1 e - lambda2 sig(e)^m: undamped)
    damped:  S = de + lambda1 e + lambda2 Int sig(e)^(m1/m2),  w = lambda1 de + lambda2 sig(e)^m + sgm
    sgm = g^ sig(S)^alpha + beta S;  adaptive gain  k dg^/dt = |S| - g^ (leaky)  or  dg^/dt = |S| / k.
    Either way dS/dt = -sgm + (x3^ - F_m).
"""

from __future__ import annotations

import numba as nb

from .nonlinearities import power, sig, sig_pair, switch
from .params import ADAPT_LEAKY, AITSMC_DAMPED, REACH_PROOF


@nb.njit(cache=True, inline="always")
def ptnftsmc(e, de, k):
    """Theorem 2, one channel, block k (params.PTNFTSMCParams): (w, S).

    Two powers per call: pe = |e|^(p1-1) gives sig(e)^p1 = e pe, and pd = |de|^q1 gives sig(de)^q1,
    |de|^(1-q1) = |de| / pd and sig(de)^(2-q1) = de |de| / pd."""
    ade = abs(de)
    pe = power(abs(e), k.p1 - 1.0)
    pd = power(ade, k.q1)
    S = e + e * pe / k.alpha + (pd if de > 0.0 else -pd) / k.beta
    gain = 1.0 + (k.p1 / k.alpha) * pe
    s_lo, s_hi = sig_pair(S, k.eps)
    rch = k.c1 * S + k.c2 * s_lo + k.c3 * s_hi + k.c4 * switch(S, k.sat_layer)
    if k.reaching == REACH_PROOF:  # (beta/q1) max(|de|, floor)^(1-q1) (...)
        g = (k.beta / k.q1) * (ade / pd if ade >= k.edot_floor else k.edot_floor_power)
        return g * (de * gain + rch), S
    return (k.beta / k.q1) * (de * ade / pd if ade > 0.0 else 0.0) * gain + rch, S


@nb.njit(cache=True, inline="always")
def ftnftsmc(e, de, k):
    """Group 1, one channel, block k (params.FTNFTSMCParams): (w, S).

    pe = |e|^(gamma1-1) gives sig(e)^gamma1 = e pe; pd = |de|^(gamma2-1) gives sig(de)^gamma2 = de pd and
    sig(de)^(2-gamma2) = de / pd."""
    pe = power(abs(e), k.gamma1 - 1.0)
    pd = power(abs(de), k.gamma2 - 1.0)
    S = e + k.lambda1 * e * pe + k.lambda2 * de * pd
    eq = (1.0 + k.gamma1 * k.lambda1 * pe) * (de / pd if de != 0.0 else 0.0) / (k.lambda2 * k.gamma2)
    return eq + k.Kp * sig(S, k.c1) + k.Kd * sig(S, k.c2), S


@nb.njit(cache=True, inline="always")
def aitsmc(e, de, zi, gam, k):
    """Group 2, one channel, block k (params.AITSMCParams), with integral state zi and adaptive gain gam:
    (w, S, dzi/dt, dgam/dt)."""
    ts = k.lambda2 * sig(e, k.m_ratio)
    if k.surface == AITSMC_DAMPED:
        S = de + k.lambda1 * e + zi
        dzi = ts
        w0 = k.lambda1 * de + ts
    else:
        S = de + zi
        dzi = k.lambda1 * e + ts
        w0 = dzi
    sgm = gam * sig(S, k.alpha) + k.beta * S
    if k.adaptive_law == ADAPT_LEAKY:
        dgam = (abs(S) - gam) / k.k
    else:
        dgam = abs(S) / k.k
    return w0 + sgm, S, dzi, dgam
