"""Right angle (Section 4.3).  Square of side 2 traversed counter-clockwise at constant speed s from
``start`` = (2, 0) heading +y (the robot starts at (2, 0, 0), so the first move needs the 90 degree turn
the text describes).  Corners are sharp by default (D-CORNER): theta_ref steps by +pi/2, v_ref = s,
omega_ref = 0 (the Dirac of the ideal corner is dropped); the command filter (model/command_filter.py)
smooths the step that the kinematic laws then produce.  theta_ref is kept unwrapped (pi/2 + k pi/2 on side k).

Rounded corners (``corner_radius`` rho > 0, the other reading of "right-angle turn"): every corner the
reference turns through (k = 1, 2, ...; not the start) is a quarter circle of radius rho tangent to both
sides, so theta_ref turns continuously.  With arc length sigma = s t, the first side runs straight for
side - rho, then each corner k is an arc of length pi rho / 2 followed by side - 2 rho of straight:
    arc:  phi = (sigma - sigma_k) / rho in [0, pi/2],  centre c_k = V_k - rho d_(k-1) + rho d_k,
          position c_k - rho cos(phi) d_k + rho sin(phi) d_(k-1),  theta_ref = k pi/2 + phi,
          v_ref = s,  omega_ref = s / rho
with V_k the square's corner k and d_k the unit direction of side k.  The lap time stays the square's
4 side / s (T_sim and the disturbance window do not change, only the corners), so after one lap the rounded
reference, (8 - 2 pi) rho shorter per lap, is that far up the first side instead of at the start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...jit import njit
from ...schema import param, require
from .base import PathParams, register


@dataclass(frozen=True)
class SquareParams(PathParams):
    """Side ``side`` [m], counter-clockwise from ``start`` heading +y at constant ``speed``; at each corner
    the heading steps by +90 deg and omega_ref = 0 (the Dirac is dropped, D-CORNER)."""

    name: str = "square"
    initial_pose: tuple = param((2.0, 0.0, 0.0), unit="m, m, rad")
    side: float = param(2.0, gt=0, unit="m")
    start: tuple = param((2.0, 0.0), unit="m")
    corner_radius: float = param(0.0, ge=0, unit="m")  # 0: sharp corners; > 0: quarter circles (D-CORNER)

    def check(self, prefix: str) -> None:
        require(
            self.corner_radius <= self.side / 2,
            f"{prefix}.corner_radius",
            self.corner_radius,
            f"must satisfy 0 <= corner_radius <= side / 2 = {self.side / 2:g} m (an arc fits between two corners)",
        )

    def lap_time(self, speed: float) -> float:
        return 4.0 * self.side / speed


@register(SquareParams)
@njit(inline="always")
def square(t, p):
    k, speed = p.square, p.run.speed
    s = speed * t
    if k.corner_radius > 0.0:
        return _rounded(s, k, speed)
    n = int(math.floor(s / k.side + 1e-12))
    along = s - n * k.side
    th = 0.5 * np.pi * (n + 1)
    # Corner j of the counter-clockwise square: start, then rotate the side vector by +90 deg each time.
    cx, cy = k.start[0], k.start[1]
    dxs, dys = 0.0, k.side
    for _ in range(n % 4):
        cx += dxs
        cy += dys
        dxs, dys = -dys, dxs
    ux, uy = dxs / k.side, dys / k.side
    return cx + along * ux, cy + along * uy, th, speed, 0.0


@njit(inline="always")
def _rounded(s, k, speed):
    """The reference at arc length s [m] with corners rounded to radius k.corner_radius (module docstring)."""
    rho = k.corner_radius
    first = k.side - rho
    if s < first:
        return k.start[0], k.start[1] + s, 0.5 * np.pi, speed, 0.0
    unit = 0.5 * np.pi * rho + k.side - 2.0 * rho
    m = int(math.floor((s - first) / unit + 1e-12))
    r = s - first - m * unit
    corner = m + 1
    # corner V_k and the direction d_k of side k: the start, then the side vector rotated by +90 deg each time
    cx, cy = k.start[0], k.start[1]
    dxs, dys = 0.0, k.side
    for _ in range(corner % 4):
        cx += dxs
        cy += dys
        dxs, dys = -dys, dxs
    nx, ny = dxs / k.side, dys / k.side  # d_k
    px, py = ny, -nx  # d_(k-1)
    th = 0.5 * np.pi * corner
    if r < 0.5 * np.pi * rho:
        phi = r / rho
        ox, oy = cx - rho * px + rho * nx, cy - rho * py + rho * ny
        c, sn = np.cos(phi), np.sin(phi)
        return ox - rho * c * nx + rho * sn * px, oy - rho * c * ny + rho * sn * py, th + phi, speed, speed / rho
    along = rho + r - 0.5 * np.pi * rho
    return cx + along * nx, cy + along * ny, th + 0.5 * np.pi, speed, 0.0
