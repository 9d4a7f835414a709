"""Dynamic (inner-loop) laws, one channel at a time (v and omega are decoupled by B_m^-1).

Common setting.  e_V = V_c - V, de_V = dV_c - dV (eq. 33) and, from (7) with the disturbance kept,
    d2e_V = d2V_c - B_m u - g_m(V, dV) - F_m                                                 (34)
Each law returns w with  B_m u = d2V_c - g_m + w - n x3^  (n = 1 with NESO feedforward), so that
    d2e_V = -w - (F_m - n x3^).

PTNFTSMC, Theorem 2 (eqs 35-40).  Surface (35):
    S = e + (1/alpha) sig(e)^p1 + (1/beta) sig(de)^q1
    dS/dt = a + (q1/beta) |de|^(q1-1) d2e,   a = de (1 + (p1/alpha) |e|^(p1-1))               (36)
  with the predefined-time reaching term (c1..c3 from Lemma 1 with T3, see nonlinearities.py)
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

from .nonlinearities import sig, switch


@nb.njit(cache=True)
def ptnftsmc(e, de, p):
    """Theorem 2, one channel: (w, S)."""
    S = e + sig(e, p.p1) / p.alpha + sig(de, p.q1) / p.beta
    gain = 1.0 + (p.p1 / p.alpha) * abs(e) ** (p.p1 - 1.0)
    rch = (p.c1 * S + p.c2 * sig(S, 1.0 - p.eps3) + p.c3 * sig(S, 1.0 + p.eps3)
           + p.c4 * switch(S, p.s_layer))
    if p.reach_proof > 0.5:
        k = (p.beta / p.q1) * max(abs(de), p.edot_floor) ** (1.0 - p.q1)
        return k * (de * gain + rch), S
    return (p.beta / p.q1) * sig(de, 2.0 - p.q1) * gain + rch, S


@nb.njit(cache=True)
def ftnftsmc(e, de, p):
    """Group 1, one channel: (w, S)."""
    S = e + p.f_l1 * sig(e, p.f_g1) + p.f_l2 * sig(de, p.f_g2)
    eq = (1.0 + p.f_g1 * p.f_l1 * abs(e) ** (p.f_g1 - 1.0)) * sig(de, 2.0 - p.f_g2) / (p.f_l2 * p.f_g2)
    return eq + p.f_Kp * sig(S, p.f_c1) + p.f_Kd * sig(S, p.f_c2), S


@nb.njit(cache=True)
def aitsmc(e, de, zi, gam, p):
    """Group 2, one channel with integral state zi and adaptive gain gam: (w, S, dzi/dt, dgam/dt)."""
    ts = p.a_l2 * sig(e, p.a_m)
    if p.a_damped > 0.5:
        S = de + p.a_l1 * e + zi
        dzi = ts
        w0 = p.a_l1 * de + ts
    else:
        S = de + zi
        dzi = p.a_l1 * e + ts
        w0 = dzi
    sgm = gam * sig(S, p.a_alpha) + p.a_beta * S
    if p.a_leaky > 0.5:
        dgam = (abs(S) - gam) / p.a_k
    else:
        dgam = abs(S) / p.a_k
    return w0 + sgm, S, dzi, dgam
