"""Figure eight (Section 4.2).  x = 2 sin(a t), y = sin(2 a t); printed a = 0.15 1/s, whose mean speed over
a lap is 0.291 m/s.  A speed s maps onto the a whose lap-mean speed is s (D-SPEED); the speed then varies
along the lap as 2 a sqrt(cos^2(a t) + cos^2(2 a t)), between 0.68 s and 1.46 s.
    dx = A a cos(a t), dy = 2 B a cos(2 a t), ddx = -A a^2 sin(a t), ddy = -4 B a^2 sin(2 a t),
    theta_ref = atan2(dy, dx).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ...jit import njit
from ...schema import param
from .base import PathParams, register


def eight_speed_per_rate(amp_x: float, amp_y: float, which: str = "mean") -> float:
    """Lap-mean (or peak) speed [m/s] of x = amp_x sin(a t), y = amp_y sin(2 a t) per unit rate a [1/s].

    Speed = a sqrt(amp_x^2 cos^2(u) + 4 amp_y^2 cos^2(2u)), u = a t.
    """
    from scipy.integrate import quad

    speed = lambda u: np.sqrt(amp_x**2 * np.cos(u) ** 2 + 4 * amp_y**2 * np.cos(2 * u) ** 2)  # noqa: E731
    if which == "peak":
        return float(speed(np.linspace(0.0, 2 * np.pi, 20001)).max())
    val, _ = quad(speed, 0, 2 * np.pi, limit=200)
    return val / (2 * np.pi)


@dataclass(frozen=True)
class EightParams(PathParams):
    """x = amp_x sin(a t), y = amp_y sin(2 a t), a chosen so that the mean speed over a lap equals ``speed``
    (the printed a = 0.15 1/s is a mean speed of 0.291 m/s)."""

    name: str = "eight"
    initial_pose: tuple = param((0.5, 0.0, 0.0), unit="m, m, rad")  # printed; the sign may be lost (D-EIGHT0)
    amp_x: float = param(2.0, gt=0, unit="m")
    amp_y: float = param(1.0, gt=0, unit="m")
    eight_speed: Literal["mean", "peak"] = "mean"  # what "speed" means on the eight: lap mean or peak (D-SPEED)

    def rate(self, speed: float) -> float:
        return speed / eight_speed_per_rate(self.amp_x, self.amp_y, self.eight_speed)


@register(EightParams)
@njit(inline="always")
def eight(t, p):
    k, a = p.eight, p.run.rate
    c1, s1 = np.cos(a * t), np.sin(a * t)
    c2, s2 = np.cos(2.0 * a * t), np.sin(2.0 * a * t)
    dx = k.amp_x * a * c1
    dy = 2.0 * k.amp_y * a * c2
    ddx = -k.amp_x * a * a * s1
    ddy = -4.0 * k.amp_y * a * a * s2
    v2 = dx * dx + dy * dy
    return (k.amp_x * s1, k.amp_y * s2, np.arctan2(dy, dx), np.sqrt(v2), (dx * ddy - dy * ddx) / v2)
