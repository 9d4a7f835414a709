"""Nonlinear extended state observer (NESO), eqs (23)-(30).

Extended state (23): x1 = V, x2 = dV/dt, x3 = F_m;  dx1 = x2, dx2 = B_m u + g_m(x1, x2) + x3, dx3 = dF_m.
Observer (24), per channel, with x1~ = x1 - x1^ (V and dV/dt measured):
    dx1^ = x2^ + kappa1 fal(x1~)
    dx2^ = x3^ + kappa2 fal(x1~) + B_m u + g_m(x1, x2)
    dx3^ = kappa3 fal(x1~)
fal as in (25) with the second case |e| <= sigma (D-FAL).  Bandwidth gains (Remark 3, ref. [41]):
kappa1 = 3 w0, kappa2 = 3 w0^2, kappa3 = w0^3, w0 = 150 rad/s (gains.py).

Error system (26)-(27), with fal replaced by its linear part (exact for |x1~| <= sigma when
sigma = 1, our default), state X~ = (x1~, x2~, x3~) in R^6:
    dX~ = A X~ + B dF_m,  A = [[-kappa1 I, I, 0], [-kappa2 I, 0, I], [-kappa3 I, 0, 0]],  B = [0; 0; I].
det(sI - A) = (s^3 + kappa1 s^2 + kappa2 s + kappa3)^2 = (s + w0)^6 (eqs 28-29): Hurwitz, and
A^T P + P A + Q = 0 has P > 0 for any Q > 0 (eq. 30).  (The proof cites Assumption 1 where
Assumption 2, bounded dF_m, is meant; and writes V2-dot for V3-dot.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from ..jit import njit
from ..schema import param
from .gains import bandwidth_gains
from .nonlinearities import fal


@dataclass(frozen=True)
class ObserverParams:
    """NESO (24)-(25) with bandwidth gains (Remark 3, gains.py)."""

    omega0: float = param(150.0, gt=0, unit="rad/s", label="$\\omega_0$")  # bandwidth
    fal_alpha: float = param(0.5, gt=0, le=1)  # exponent of fal (Remark 3: "typically 0.5")
    fal_sigma: float = param(1.0, gt=0)  # linear interval; not given. 1 makes (27) exact for |x1~| <= 1 (D-FAL)

    fal_scale = property(lambda s: s.fal_sigma ** (1.0 - s.fal_alpha), doc="sigma^(1-alpha) of fal's linear part")
    kappa1, kappa2, kappa3 = (property(lambda s, i=i: bandwidth_gains(s.omega0)[i], doc="Remark 3") for i in range(3))


def error_matrix(k1: float, k2: float, k3: float) -> np.ndarray:
    """The 6x6 matrix A of eq. (27) (two decoupled channels)."""
    I2, Z = np.eye(2), np.zeros((2, 2))
    return np.block([[-k1 * I2, I2, Z], [-k2 * I2, Z, I2], [-k3 * I2, Z, Z]])


def lyapunov_P(A: np.ndarray, Q: np.ndarray | None = None) -> np.ndarray:
    """P solving A^T P + P A + Q = 0 (eq. 30); Q = I unless given."""
    Q = np.eye(A.shape[0]) if Q is None else Q
    return solve_continuous_lyapunov(A.T, -Q)


@njit(inline="always")
def neso_rhs(V, xh1, xh2, xh3, bu, g, k):
    """One channel of (24) with block k (params.ObserverParams): (dx1^, dx2^, dx3^) for measured V,
    B_m u (bu) and g_m (g)."""
    f = fal(V - xh1, k.fal_alpha, k.fal_sigma, k.fal_scale)
    return xh2 + k.kappa1 * f, xh3 + k.kappa2 * f + bu + g, k.kappa3 * f
