"""Variant (c) of the proposed law (beyond the paper; REPORT.md Appendix K.2): a discrete-time design of
Theorem 2's surface on the singularly perturbed model sampled exactly under the zero-order hold, with the
motor driver's lag in the model, a discrete predefined-time reaching law and the NESO discretised at the
sample period.  Controller ``proposed_dt``; it needs a sampled controller (digital.sample_time = Ts > 0).

Design model (SP2) of singular_perturbation.py, one channel (V, the driver's output mu_a; mu the held
channel voltage):  V(k+1) = e0 V(k) + phi12 mu_a(k) + gam1 mu(k) + gamF F_0(k),
mu_a(k+1) = ad mu_a(k) + (1 - ad) mu(k).  Relative degree one: gam1 != 0.
Error e(k) = V_c(k) - V(k) and its sum E(k+1) = E(k) + Ts e(k) (E(0) = 0), surface (35) on (E, e), as
variant (a)'s (L2):
    S(k) = E(k) + (1/alpha) sig(E(k))^p1 + (1/beta) sig(e(k))^q1                                 (L7)
Discrete predefined-time reaching law: the forward-Euler step of Lemma 1's system, stopped at 0,
    S*(k+1) = sgn(S(k)) max(0, |S(k)| - Ts Rch(|S(k)|)),                                         (L8)
    Rch(s) = c1 s + c2 s^(1-eps) + c3 s^(1+eps) + c4 sat(s/phi)  (c1..c3 from Lemma 1 with T3).
Why (L8) keeps T3: g(s) = max(0, s - Ts Rch(s)) is nondecreasing wherever Ts Rch'(s) <= 1 past its zero
s* = Ts Rch(s*), which holds for |S| below a bound far outside any run (Appendix K.2: s^eps < 1/(Ts c3 (1+eps))
and Ts c2 (1-eps) s*^-eps < 1 at s*); the continuous solution s(t) of ds/dt = -Rch(s) decreases, so
s(t_(k+1)) >= s(t_k) - Ts Rch(s(t_k)), and by induction |S(k)| <= s(k Ts): S = 0 at every sample from T3 on.
The law makes S(k+1) = S*(k+1): E(k+1) is known at sample k, so (L7) at k+1 fixes the error the next sample
must have,
    e*(k+1) = sig(beta (S*(k+1) - E(k+1) - sig(E(k+1))^p1/alpha))^(1/q1),                        (L9)
and (SP2) the voltage that gives it, with V_c(k+1) = V_c(k) + Ts dV_c(k) (the sampled command filter):
    mu(k) = (V_c(k+1) - e*(k+1) - e0 V(k) - phi12 mu_a^(k) - n gamF F0^(k)) / gam1.              (L10)
(L9) inverts sig(.)^q1, which is defined everywhere: unlike (39) the law has no |de|^(1-q1) factor, so no
singularity at e = 0 and no floor.  mu_a^ is the law's own model of the driver, run on the voltages it sent
(after the limit); the driver's time constant ``driver_lag`` is a design parameter (conf: the profile's).

What replaces T3 with a disturbance-estimate error: (L10) lands V(k+1) off its target by
delta(k) = gamF (F_0 - n F0^) plus what (SP2) neglects, so S(k+1) = S*(k+1) + Delta with
|Delta| <= (q1/beta) (|e*| + |delta|)^(q1-1) |delta| (mean value theorem; q1 > 1).  Then
|S(k+1)| <= g(|S(k)|) + Delta_max, and since g is nondecreasing the band |S| <= b = max(Delta_max, s_bar),
Ts Rch(s_bar) = Delta_max, is invariant (if b = s_bar, g(b) + Delta_max = b; if b = Delta_max, then
Ts Rch(b) >= b, so g(b) = 0) and attracts every S outside it (each step decreases |S| by at least
Ts Rch(|S|) - Delta_max > 0).  tests/test_deployed_theory.py measures both.

Observer: the NESO (23)-(24) for (SP2) with the extended state F_0, in predictor form on the measured V:
    eta = V(k) - V^(k),
    V^(k+1) = e0 V^(k) + phi12 mu_a^(k) + gam1 mu(k) + gamF F0^(k) + l1 eta,   F0^(k+1) = F0^(k) + l2 eta,
its error matrix [[e0 - l1, gamF], [-l2, 1]] has the double eigenvalue z0 = exp(-w0 Ts), the exact image under
the sample period of the continuous observer's (s + w0)^2 (Remark 3's bandwidth rule, the observer block's w0):
    l1 = e0 + 1 - 2 z0,   l2 = (1 - z0)^2 / gamF.                                                (L11)
It is fal's linear part (exact for |eta| <= sigma = 1, as the paper's error analysis (26)-(27) is).
The controller's states advance at the samples by their recursions; closed_loop.digital_update adds Ts
times the rate it is given, so each state's rate is written as (next - now)/Ts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from ..jit import njit
from ..schema import param
from .gains import LEMMA1, lemma1_gain
from .nonlinearities import power, sig, sig_pair, switch
from .singular_perturbation import first_order_coefficients, zoh_channel
from .sliding_mode import PTNFTSMCParams as _T2  # the paper's law: the defaults of every shared gain
from .state import X


@dataclass(frozen=True)
class PTNFTSMCDTParams:
    """(L7)-(L11); the surface, reaching gains and exponents default to Table 2's (the paper's law)."""

    law: str = field(default="ptnftsmc_dt", init=False)  # its name in conf/controller/*.yaml
    eps: float = param(_T2.eps, gt=0, lt=1, why=LEMMA1, label="$\\varepsilon$")
    T3: float = param(_T2.T3, gt=0, unit="s")
    alpha: float = param(_T2.alpha, gt=0)
    beta: float = param(_T2.beta, gt=0)
    p1: float = param(_T2.p1, gt=1, why="(fast term of the surface (35))")
    q1: float = param(_T2.q1, gt=0, lt=2)
    c4: float = param(_T2.c4, ge=0)
    sat_layer: float = param(_T2.sat_layer, ge=0, why="(0 = sign)", label="sat() layer $\\phi$")
    driver_lag: float = param(0.0, ge=0, unit="s")  # the design model's driver time constant tau; 0: none
    # clamp: E stands still while a wheel's voltage is at the limit and e would grow |E| (ptnftsmc_sp.py)
    anti_windup: Literal["clamp", "none"] = "clamp"

    c1, c2, c3 = (lemma1_gain("T3", i, "Lemma-1 gain for T3") for i in range(3))
    inv_q1 = property(lambda s: 1.0 / s.q1, doc="1/q1, the exponent of (L9)")


@njit(inline="always")
def reach_step(S, Ts, k):
    """S*(k+1) of (L8) from S(k), period Ts [s], block k."""
    a = abs(S)
    if a == 0.0:
        return 0.0
    lo, hi = sig_pair(a, k.eps)
    nxt = a - Ts * (k.c1 * a + k.c2 * lo + k.c3 * hi + k.c4 * switch(a, k.sat_layer))
    if nxt <= 0.0:
        return 0.0
    return nxt if S > 0.0 else -nxt


@njit(inline="always")
def channel(E, e, vc_next, V, mua, fh, a0, b0, Ts, neso, k):
    """(L7)-(L10) for one channel: (mu [V] before the voltage limit, S)."""
    S = E + E * power(abs(E), k.p1 - 1.0) / k.alpha + sig(e, k.q1) / k.beta
    E1 = E + Ts * e
    target = reach_step(S, Ts, k) - E1 - E1 * power(abs(E1), k.p1 - 1.0) / k.alpha
    e1 = sig(k.beta * target, k.inv_q1)
    e0, phi12, gam1, gamF, _ = zoh_channel(a0, b0, Ts, k.driver_lag)
    mu = vc_next - e1 - e0 * V - phi12 * mua
    if neso:
        mu -= gamF * fh
    return mu / gam1, S


@njit(inline="always")
def ptnftsmc_dt(x, v, w, ev, ew, dvc, dwc, p, dx):
    """(L10) on both channels, block p.ptnftsmc_dt, at one sample: (u_r, u_l [V] before the voltage limit,
    S_v, S_w); E's rate e into dx."""
    k, Ts = p.ptnftsmc_dt, p.digital.sample_time
    a0v, a0w, b0v, b0w = first_order_coefficients(p)
    ua_r, ua_l = x[X.ua_r], x[X.ua_l]
    mv, Sv = channel(x[X.Ei_v], ev, x[X.v_c] + Ts * dvc, v, ua_r + ua_l, x[X.F0_hat_v], a0v, b0v, Ts, p.run.neso, k)
    mw, Sw = channel(x[X.Ei_w], ew, x[X.omega_c] + Ts * dwc, w, ua_r - ua_l, x[X.F0_hat_w], a0w, b0w, Ts, p.run.neso, k)
    dx[X.Ei_v], dx[X.Ei_w] = ev, ew
    return 0.5 * (mv + mw), 0.5 * (mv - mw), Sv, Sw


@njit(inline="always")
def eso_step(V, vh, fh, mu, mua, a0, b0, Ts, z0, tau):
    """(L11), one channel: (V^(k+1), F0^(k+1)) for measured V, the sent channel voltage mu and the driver
    model's mu_a^; z0 = exp(-w0 Ts)."""
    e0, phi12, gam1, gamF, _ = zoh_channel(a0, b0, Ts, tau)
    eta = V - vh
    l1, l2 = e0 + 1.0 - 2.0 * z0, (1.0 - z0) ** 2 / gamF
    return e0 * vh + phi12 * mua + gam1 * mu + gamF * fh + l1 * eta, fh + l2 * eta


@njit(inline="always")
def observer_rates(x, v, w, u_r, u_l, p, dx):
    """(L11) and the driver model for the voltages sent (u_r, u_l [V], after the limit): each state's
    (next - now)/Ts into dx."""
    k, Ts = p.ptnftsmc_dt, p.digital.sample_time
    a0v, a0w, b0v, b0w = first_order_coefficients(p)
    z0 = math.exp(-p.observer.omega0 * Ts)
    ua_r, ua_l = x[X.ua_r], x[X.ua_l]
    vh, fh = eso_step(v, x[X.vh_v], x[X.F0_hat_v], u_r + u_l, ua_r + ua_l, a0v, b0v, Ts, z0, k.driver_lag)
    dx[X.vh_v], dx[X.F0_hat_v] = (vh - x[X.vh_v]) / Ts, (fh - x[X.F0_hat_v]) / Ts
    vh, fh = eso_step(w, x[X.vh_w], x[X.F0_hat_w], u_r - u_l, ua_r - ua_l, a0w, b0w, Ts, z0, k.driver_lag)
    dx[X.vh_w], dx[X.F0_hat_w] = (vh - x[X.vh_w]) / Ts, (fh - x[X.F0_hat_w]) / Ts
    ad = math.exp(-Ts / k.driver_lag) if k.driver_lag > 0.0 else 0.0
    dx[X.ua_r] = (ad * ua_r + (1.0 - ad) * u_r - ua_r) / Ts
    dx[X.ua_l] = (ad * ua_l + (1.0 - ad) * u_l - ua_l) / Ts
