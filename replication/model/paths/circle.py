"""Circle (Section 4.1).  Printed x = 2.5 sin(0.2 t), y = 3.5 - 2.5 sin(0.2 t), theta = 0.2 t.  With sin in y
this is a line, not a circle; with cos (D-CIRCLE) it is the circle of radius 2.5 about (0, 3.5) whose
heading is exactly 0.2 t, i.e. 0.5 m/s.  A speed s maps onto w = s / 2.5 (D-SPEED):
    x = R sin(w t), y = y_c - R cos(w t), theta = w t, v_ref = R w, omega_ref = w.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...jit import njit
from ...schema import param
from .base import PathParams, register


@dataclass(frozen=True)
class CircleParams(PathParams):
    """x = radius sin(w t), y = center_y - radius cos(w t), w = speed / radius (D-CIRCLE)."""

    name: str = "circle"
    radius: float = param(2.5, gt=0, unit="m")
    center_y: float = param(3.5, unit="m")

    def rate(self, speed: float) -> float:
        return speed / self.radius


@register(CircleParams)
@njit(inline="always")
def circle(t, p):
    k, w = p.circle, p.run.rate
    return (k.radius * np.sin(w * t), k.center_y - k.radius * np.cos(w * t), w * t, k.radius * w, w)
