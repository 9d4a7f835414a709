"""Kinematic (outer-loop) laws: Theorem 1 of the paper and the classical law of Groups 1 and 2.

Pose error (eq. 14) with the standard rotation (deviation D-R14; the printed R has lost its layout):
    [e_x, e_y, e_th]^T = [[cos th, sin th, 0], [-sin th, cos th, 0], [0, 0, 1]] (q_ref - q),
e_th wrapped to (-pi, pi].  Its dynamics (eq. 15), for robot velocities (v, omega):
    de_x  = e_y omega + v_ref cos e_th - v
    de_y  = -e_x omega + v_ref sin e_th
    de_th = omega_ref - omega
(the controllers' V_c stands where the robot's V is when velocity tracking is ideal).

Theorem 1 (eqs 16-17), minus signs and fraction bars restored (b1..b6 from Lemma 1, gains.py):
    omega_c = omega_ref + k2 atan(e_y) + b1 e_th + b2 sig(e_th)^(1-eps) + b3 sig(e_th)^(1+eps)
    phi_x   = (k1 + b1) e_x - k2 atan(e_y) + b2 sig(e_x)^(1-eps) + b3 sig(e_x)^(1+eps)
    zeta    = e_x + z,  dz/dt = phi_x                                                       (17)
    v_c     = v_ff + phi_x + b4 zeta + b5 sig(zeta)^(1-eps) + b6 sig(zeta)^(1+eps) + b7 sgn(zeta)
  with  v_ff = v_ref cos e_th + omega_c e_y   (vc_form = exact: the cancellation that (18) claims)
   or   v_ff = v_ref + omega_ref e_y          (vc_form = printed: eq. (16) as printed, D-VC).
  Then  dzeta/dt = de_x + phi_x = -(b4 zeta + b5 sig^(1-eps) + b6 sig^(1+eps) + b7 sgn zeta)  exactly
  for the exact form, so by Lemma 1 zeta = 0 before T2 (eqs 18-19).  (16) prints sig(xi) for sig(zeta).

  On zeta = 0:  de_x = -phi_x  and  de_th = -(k2 atan(e_y) + b1 e_th + b2 sig^(1-eps) + b3 sig^(1+eps)).
  Each is the Lemma-1 law with time T1 plus the input +-k2 atan(e_y); the proof of Theorem 1 drops
  these cross terms (D-PROOF1).  What does hold: e_x and e_th are input-to-state stable with respect to
  k2 atan(e_y), settle before 2 T1 into |e| <= rho(2 k2 |atan e_y|) (rho the inverse of the Lemma-1
  rate), and e_y itself decays only asymptotically via de_y = -e_x omega_c + v_ref sin e_th.
  tests/test_kinematic_theory.py measures all three.

Classical law of Groups 1 and 2 (Section 4, Kanayama):
    v_c = v_r cos e_th + kx e_x,   omega_c = omega_r + v_r ky e_y + v_r k_theta sin e_th.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..jit import njit
from ..schema import code, param
from .gains import LEMMA1, lemma1_gain
from .nonlinearities import sig_pair, switch


@dataclass(frozen=True)
class Theorem1Params:
    """Predefined-time kinematic law, eqs (16)-(17), Table 2; b1..b6 from Lemma 1 (gains.py)."""

    law: str = field(default="theorem1", init=False)  # its name in conf/controller/*.yaml
    eps: float = param(0.5, gt=0, lt=1, why=LEMMA1, label="$\\varepsilon$")
    T1: float = param(2.0, gt=0, unit="s")
    T2: float = param(2.0, gt=0, unit="s")
    k1: float = param(4.0, gt=0)
    k2: float = param(8.0, ge=0)  # 0: omega_c without the y-error term (the laws the abstract improves on)
    b7: float = param(0.01, ge=0, unit="m/s")
    # exact: v_ref cos(e_theta) + omega_c e_y (needed by (18)); printed: v_ref + omega_ref e_y (D-VC)
    vc_form: Literal["exact", "printed"] = "exact"
    sign_layer: float = param(
        0.0, ge=0, unit="m"
    )  # sat() layer replacing sgn(zeta); 0 = sgn as printed in (16) (D-SAT)

    b1, b2, b3 = (lemma1_gain("T1", i, "Lemma-1 gain for T1") for i in range(3))
    b4, b5, b6 = (lemma1_gain("T2", i, "Lemma-1 gain for T2") for i in range(3))


@dataclass(frozen=True)
class ClassicalKinematicParams:
    """Kanayama-type law of Groups 1 and 2 (Section 4): v_c = v_r cos e_th + kx e_x,
    omega_c = omega_r + v_r ky e_y + v_r k_theta sin e_th."""

    law: str = field(default="classical", init=False)  # its name in conf/controller/*.yaml
    kx: float = param(10.0, gt=0)
    ky: float = param(10.0, gt=0)
    ktheta: float = param(7.0, gt=0)


# integer codes of the choice theorem1() branches on (compile-time constants)
VC_EXACT, VC_PRINTED = (code(Theorem1Params, "vc_form", f) for f in ("exact", "printed"))


@njit(inline="always")
def pose_error(x, y, th, xr, yr, thr):
    """(e_x, e_y, e_th) of eq. (14) in the robot frame [m, m, rad]; e_th wrapped to (-pi, pi]."""
    dx, dy = xr - x, yr - y
    c, s = np.cos(th), np.sin(th)
    d = thr - th
    if d > np.pi or d <= -np.pi:  # wrap to (-pi, pi] (the heading error is rarely outside)
        d = np.arctan2(np.sin(d), np.cos(d))
    return c * dx + s * dy, -s * dx + c * dy, d


@njit()  # not inlined: engine/closed_loop.py control() says why
def theorem1(ex, ey, eth, z, vr, wr, k):
    """Theorem 1 with block k (params.Theorem1Params): (v_c [m/s], omega_c [rad/s], zeta [m], dz/dt [m/s])
    for integral state z [m]."""
    ay = k.k2 * np.arctan(ey)
    th_lo, th_hi = sig_pair(eth, k.eps)  # sig(e_th)^(1-eps), sig(e_th)^(1+eps)
    x_lo, x_hi = sig_pair(ex, k.eps)
    w_c = wr + ay + k.b1 * eth + k.b2 * th_lo + k.b3 * th_hi
    phi_x = (k.k1 + k.b1) * ex - ay + k.b2 * x_lo + k.b3 * x_hi
    zeta = ex + z
    z_lo, z_hi = sig_pair(zeta, k.eps)
    reach = k.b4 * zeta + k.b5 * z_lo + k.b6 * z_hi + k.b7 * switch(zeta, k.sign_layer)
    if k.vc_form == VC_EXACT:
        v_ff = vr * np.cos(eth) + w_c * ey
    elif k.vc_form == VC_PRINTED:
        v_ff = vr + wr * ey
    else:
        raise ValueError("unknown vc_form code")
    return v_ff + phi_x + reach, w_c, zeta, phi_x


@njit(inline="always")
def classical(ex, ey, eth, vr, wr, k):
    """Groups 1 and 2 with block k (params.ClassicalKinematicParams): (v_c [m/s], omega_c [rad/s])."""
    return vr * np.cos(eth) + k.kx * ex, wr + vr * k.ky * ey + vr * k.ktheta * np.sin(eth)
