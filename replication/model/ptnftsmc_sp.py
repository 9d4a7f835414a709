"""Variant (a) of the proposed law (beyond the paper; REPORT.md Appendix K.1): Theorem 2's predefined-time
nonsingular fast terminal surface designed on the singularly perturbed model (singular_perturbation.py),
where the velocity loop has relative degree one in the voltage.  Controller ``proposed_sp``.

Design model (SP1), one channel: dV/dt = b0 mu + a0 V + F_0 (mu = u_r + u_l for v, u_r - u_l for omega).
Error e = V_c - V, and its integral E (a controller state, E(0) = 0):
    dE/dt = e,   de/dt = dV_c/dt - b0 mu - a0 V - F_0.                                          (L1)
(L1) is the double integrator of (34) one order down: (E, e) stand where Theorem 2 has (e_V, de_V), and the
voltage enters de/dt where (34) has it in d2e_V/dt2.  So the surface (35) and everything after it carry over
with (e_V, de_V) -> (E, e):
    S = E + (1/alpha) sig(E)^p1 + (1/beta) sig(e)^q1                                            (L2)
    dS/dt = e (1 + (p1/alpha) |E|^(p1-1)) + (q1/beta) |e|^(q1-1) de/dt                            (L3)
    b0 mu = dV_c/dt - a0 V + w - n F0^,   w = sliding_mode.ptnftsmc(E, e)                          (L4)
      (reaching = proof: w = (beta/q1) max(|e|, floor)^(1-q1) (e (1 + (p1/alpha)|E|^(p1-1)) + Rch))
    => de/dt = -w - (F_0 - n F0^),   dS/dt = -Rch - (q1/beta) |e|^(q1-1) (F_0 - n F0^)            (L5)
with Rch = c1 S + c2 sig(S)^(1-eps) + c3 sig(S)^(1+eps) + c4 sat(S/phi), c1..c3 from Lemma 1 with T3, the
same gains, exponents and floor rule as the paper's law (Table 2, D-PQ, D-REACH).  With F_0 = n F0^ and
|e| >= floor, (L5) is Lemma 1's system, so S reaches 0 (with c4 sat(S/phi): its layer) before T3 (T3 carries
over), and on S = 0, e = -sig(beta (E + sig(E)^p1/alpha))^(1/q1) (1/q1 < 1) takes E, and then e, to 0 in
finite time.  It needs V and the command's dV_c/dt only: no dV/dt, no d2V_c/dt2.  The integral E is what a
relative-degree-one loop gains by keeping the paper's second-order surface: integral action on the velocity
error (a constant F_0 leaves no steady error even without the observer).

Where the proof fails on the robot (measured in tests/test_deployed_theory.py): (SP1) neglects the current's
boundary layer and the motor driver's lag, so (L5) holds up to their residual in F_0; the law is sampled
(its states advanced by forward Euler, the voltage held), so the continuous T3 becomes an ultimate band of
S around the layer whose width grows with the sample period; and at the +-12 V limit (L4) is not applied,
E winds up and (L5) does not hold while the limit is active.

Observer: the NESO (23)-(24) one order down, on (SP1) with the extended state x2 = F_0:
    dV^/dt = F0^ + kappa1 fal(V - V^) + a0 V + b0 mu,   dF0^/dt = kappa2 fal(V - V^)                (L6)
with Remark 3's bandwidth rule for two states, kappa1 = 2 w0, kappa2 = w0^2 (linear error polynomial
(s + w0)^2; the observer block's w0, fal exponent and interval).  n = 1 with ``neso`` (feedforward -F0^).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from ..jit import njit
from ..schema import code, param
from .nonlinearities import fal
from .singular_perturbation import B0_solve, first_order_coefficients
from .sliding_mode import PTNFTSMCParams, ptnftsmc
from .state import X


@dataclass(frozen=True)
class PTNFTSMCSPParams(PTNFTSMCParams):
    """Theorem 2's surface and reaching law on (E, e) of (L1); every gain and exponent as Table 2."""

    law: str = field(default="ptnftsmc_sp", init=False)  # its name in conf/controller/*.yaml
    # floor of |e_V| = |dE/dt| in |e_V|^(1-q1) for reaching = proof: the role |de_V| has in the paper's law
    edot_floor: float = param(1e-3, gt=0, unit="m/s")
    # clamp: E stands still while a wheel's voltage is at the limit and e would grow |E| (L4 is not applied
    # there, and an integral that keeps running winds up); none: E integrates e whatever the limit does
    anti_windup: Literal["clamp", "none"] = "clamp"

    # the derived gains are the paper law's (a kernel block lists the properties its own class defines)
    c1, c2, c3, edot_floor_power = (
        PTNFTSMCParams.c1,
        PTNFTSMCParams.c2,
        PTNFTSMCParams.c3,
        PTNFTSMCParams.edot_floor_power,
    )


WINDUP_CLAMP, WINDUP_NONE = (code(PTNFTSMCSPParams, "anti_windup", a) for a in ("clamp", "none"))


@njit(inline="always")
def clamp_integrals(x, ev, ew, clipped, mode, dx):
    """Anti-windup of E (both variants): with ``clipped`` (a wheel's voltage was limited) and mode clamp, dE/dt = 0
    in each channel whose e would grow |E|."""
    if clipped and mode == WINDUP_CLAMP:
        if ev * x[X.Ei_v] > 0.0:
            dx[X.Ei_v] = 0.0
        if ew * x[X.Ei_w] > 0.0:
            dx[X.Ei_w] = 0.0
    elif mode != WINDUP_CLAMP and mode != WINDUP_NONE:
        raise ValueError("unknown anti-windup code")


@njit(inline="always")
def ptnftsmc_sp(x, v, w, ev, ew, dvc, dwc, p, dx):
    """(L4) on both channels with block p.ptnftsmc_sp, measured (v, w) and errors (ev, ew), command
    derivatives (dvc, dwc): (u_r, u_l [V] before the voltage limit, S_v, S_w); dE/dt = e into dx."""
    k = p.ptnftsmc_sp
    a0v, a0w, b0v, b0w = first_order_coefficients(p)
    wv, Sv = ptnftsmc(x[X.Ei_v], ev, k)
    ww, Sw = ptnftsmc(x[X.Ei_w], ew, k)
    mv, mw = dvc - a0v * v + wv, dwc - a0w * w + ww
    if p.run.neso:
        mv -= x[X.F0_hat_v]
        mw -= x[X.F0_hat_w]
    dx[X.Ei_v], dx[X.Ei_w] = ev, ew
    u_r, u_l = B0_solve(mv, mw, b0v, b0w)
    return u_r, u_l, Sv, Sw


@njit(inline="always")
def eso_rhs(V, vh, fh, bu, aV, k):
    """(L6), one channel, observer block k: (dV^/dt, dF0^/dt) for measured V, b0 mu (bu) and a0 V (aV)."""
    f = fal(V - vh, k.fal_alpha, k.fal_sigma, k.fal_scale)
    return fh + 2.0 * k.omega0 * f + aV + bu, k.omega0 * k.omega0 * f
