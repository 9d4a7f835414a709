"""Right angle (Section 4.3).  Square of side 2 traversed counter-clockwise at constant speed s from
``start`` = (2, 0) heading +y (the robot starts at (2, 0, 0), so the first move needs the 90 degree turn
the text describes).  Corners are sharp (D-CORNER): theta_ref steps by +pi/2, v_ref = s, omega_ref = 0
(the Dirac of the ideal corner is dropped); the command filter (model/command_filter.py) smooths the step
that the kinematic laws then produce.  theta_ref is kept unwrapped (pi/2 + k pi/2 on side k).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...jit import njit
from ...schema import param
from .base import PathParams, register


@dataclass(frozen=True)
class SquareParams(PathParams):
    """Side ``side`` [m], counter-clockwise from ``start`` heading +y at constant ``speed``; at each corner
    the heading steps by +90 deg and omega_ref = 0 (the Dirac is dropped, D-CORNER)."""

    name: str = "square"
    initial_pose: tuple = param((2.0, 0.0, 0.0), unit="m, m, rad")
    side: float = param(2.0, gt=0, unit="m")
    start: tuple = param((2.0, 0.0), unit="m")

    def lap_time(self, speed: float) -> float:
        return 4.0 * self.side / speed


@register(SquareParams)
@njit(inline="always")
def square(t, p):
    k, speed = p.square, p.run.speed
    s = speed * t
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
