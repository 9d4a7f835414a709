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

from dataclasses import dataclass, field
from typing import Literal

from ..jit import njit
from ..schema import code, param, require
from .gains import LEMMA1, lemma1_gain
from .nonlinearities import power, sig, sig_pair, switch


@dataclass(frozen=True)
class PTNFTSMCParams:
    """Theorem 2, eqs (35)-(40), Table 2; c1..c3 from Lemma 1 with T3 (gains.py)."""

    law: str = field(default="ptnftsmc", init=False)  # its name in conf/controller/*.yaml
    eps: float = param(0.5, gt=0, lt=1, why=LEMMA1, label="$\\varepsilon$")
    T3: float = param(0.5, gt=0, unit="s")
    alpha: float = param(30.0, gt=0)
    beta: float = param(10.0, gt=0)
    p1: float = param(5.0 / 3.0, gt=1, why="(fast term of the surface (35))")  # Table 2 (D-PQ)
    q1: float = param(
        7.0 / 5.0, gt=0, lt=2, why="(the equivalent control (39) needs |de_V|^(2-q1), nonsingular only for q1 < 2)"
    )  # Table 2 (D-PQ)
    c4: float = param(0.01, ge=0)
    # Remark 5 boundary layer for sign(S); not given (D-SAT)
    sat_layer: float = param(0.05, ge=0, why="(0 = sign)", label="sat() layer $\\phi$")
    # proof: reaching terms inside (beta/q1)|de|^(1-q1)(...) as (43) needs; nonsingular: outside (D-REACH)
    reaching: Literal["proof", "nonsingular"] = "proof"
    edot_floor: float = param(1e-3, gt=0, unit="m/s^2")  # |de_V| floor in |de_V|^(1-q1) for reaching=proof (D-REACH)

    c1, c2, c3 = (lemma1_gain("T3", i, "Lemma-1 gain for T3") for i in range(3))
    edot_floor_power = property(lambda s: s.edot_floor ** (1.0 - s.q1), doc="floor^(1-q1), the gain below the floor")


@dataclass(frozen=True)
class FTNFTSMCParams:
    """Group 1 dynamic law (ref. [36] as printed in Section 4)."""

    law: str = field(default="ftnftsmc", init=False)  # its name in conf/controller/*.yaml
    lambda1: float = param(0.5, gt=0)
    lambda2: float = param(0.5, gt=0)
    gamma1: float = param(2.5, gt=0)
    gamma2: float = param(5.0 / 3.0, gt=1, lt=2, why="(nonsingular, finite time on S = 0)")
    Kp: float = param(20.0, gt=0)
    Kd: float = param(20.0, gt=0)
    c1: float = param(0.5, gt=0, lt=1, why="(fixed-time reaching)")
    c2: float = param(1.5, gt=1, why="(fixed-time reaching)")

    def check(self, prefix: str) -> None:
        require(self.gamma1 > self.gamma2, f"{prefix}.gamma1", self.gamma1, "must satisfy gamma1 > gamma2")


@dataclass(frozen=True)
class AITSMCParams:
    """Group 2 dynamic law (ref. [17] as printed in Section 4)."""

    law: str = field(default="aitsmc", init=False)  # its name in conf/controller/*.yaml
    lambda1: float = param(4.0, gt=0)
    lambda2: float = param(4.0, gt=0)
    m_ratio: float = param(5.0 / 7.0, gt=0, lt=1, symbol="m1/m2")
    alpha: float = param(0.55, gt=0, lt=1)
    beta: float = param(4.0, gt=0)
    k: float = param(0.05, gt=0)  # k1 = k2
    gamma0: float = param(0.0, ge=0)  # initial adaptive gain (not given)
    # printed: S = de + Int(l1 e + l2 sig(e)^m); damped: S = de + l1 e + l2 Int sig(e)^m (D-AITSMC)
    surface: Literal["printed", "damped"] = "damped"
    # leaky: k dg/dt = |S| - g ; integral: dg/dt = |S| / k (D-ADAPT)
    adaptive_law: Literal["leaky", "integral"] = "leaky"


# integer codes of the choices the laws branch on (compile-time constants)
REACH_PROOF, REACH_NONSINGULAR = (code(PTNFTSMCParams, "reaching", r) for r in ("proof", "nonsingular"))
AITSMC_DAMPED, AITSMC_PRINTED = (code(AITSMCParams, "surface", s) for s in ("damped", "printed"))
ADAPT_LEAKY, ADAPT_INTEGRAL = (code(AITSMCParams, "adaptive_law", a) for a in ("leaky", "integral"))


@njit()  # not inlined: engine/closed_loop.py control() says why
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
    if k.reaching == REACH_NONSINGULAR:
        return (k.beta / k.q1) * (de * ade / pd if ade > 0.0 else 0.0) * gain + rch, S
    raise ValueError("unknown reaching code")


@njit()  # not inlined: engine/closed_loop.py control() says why
def ftnftsmc(e, de, k):
    """Group 1, one channel, block k (params.FTNFTSMCParams): (w, S).

    pe = |e|^(gamma1-1) gives sig(e)^gamma1 = e pe; pd = |de|^(gamma2-1) gives sig(de)^gamma2 = de pd and
    sig(de)^(2-gamma2) = de / pd."""
    pe = power(abs(e), k.gamma1 - 1.0)
    pd = power(abs(de), k.gamma2 - 1.0)
    S = e + k.lambda1 * e * pe + k.lambda2 * de * pd
    eq = (1.0 + k.gamma1 * k.lambda1 * pe) * (de / pd if de != 0.0 else 0.0) / (k.lambda2 * k.gamma2)
    return eq + k.Kp * sig(S, k.c1) + k.Kd * sig(S, k.c2), S


@njit()  # not inlined: engine/closed_loop.py control() says why
def aitsmc(e, de, zi, gam, k):
    """Group 2, one channel, block k (params.AITSMCParams), with integral state zi and adaptive gain gam:
    (w, S, dzi/dt, dgam/dt)."""
    ts = k.lambda2 * sig(e, k.m_ratio)
    if k.surface == AITSMC_DAMPED:
        S = de + k.lambda1 * e + zi
        dzi = ts
        w0 = k.lambda1 * de + ts
    elif k.surface == AITSMC_PRINTED:
        S = de + zi
        dzi = k.lambda1 * e + ts
        w0 = dzi
    else:
        raise ValueError("unknown AITSMC surface code")
    sgm = gam * sig(S, k.alpha) + k.beta * S
    if k.adaptive_law == ADAPT_LEAKY:
        dgam = (abs(S) - gam) / k.k
    elif k.adaptive_law == ADAPT_INTEGRAL:
        dgam = abs(S) / k.k
    else:
        raise ValueError("unknown adaptive law code")
    return w0 + sgm, S, dzi, dgam
