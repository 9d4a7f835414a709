"""Reference trajectories of Sections 4.1-4.3: pose q_ref and the velocities (v_ref, omega_ref).

For every path, v_ref = sqrt(dx^2 + dy^2) and omega_ref = (dx ddy - dy ddx) / v_ref^2 (Section 4.1).

Circle (4.1). Printed x = 2.5 sin(0.2 t), y = 3.5 - 2.5 sin(0.2 t), theta = 0.2 t.  With sin in y this
is a line, not a circle; with cos (D-CIRCLE) it is the circle of radius 2.5 about (0, 3.5) whose heading
is exactly 0.2 t, i.e. 0.5 m/s.  A speed s maps onto w = s / 2.5 (D-SPEED):
    x = R sin(w t), y = y_c - R cos(w t), theta = w t, v_ref = R w, omega_ref = w.

Figure eight (4.2). x = 2 sin(a t), y = sin(2 a t); printed a = 0.15 1/s, whose mean speed over a lap
is 0.291 m/s.  A speed s maps onto the a whose lap-mean speed is s (D-SPEED); the speed then varies
along the lap as 2 a sqrt(cos^2(a t) + cos^2(2 a t)), between 0.68 s and 1.46 s.
    dx = A a cos(a t), dy = 2 B a cos(2 a t), ddx = -A a^2 sin(a t), ddy = -4 B a^2 sin(2 a t),
    theta_ref = atan2(dy, dx).

Right angle (4.3). Square of side 2 traversed counter-clockwise at constant speed s from ``start``
= (2, 0) heading +y (the robot starts at (2, 0, 0), so the first move needs the 90 degree turn the text
describes).  Corners are sharp (D-CORNER): theta_ref steps by +pi/2, v_ref = s, omega_ref = 0 (the
Dirac of the ideal corner is dropped); the command filter (command_filter.py) smooths the step that
the kinematic laws then produce.  theta_ref is kept unwrapped (pi/2 + k pi/2 on side k).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numba as nb
import numpy as np

from ..paper import PATHS
from ..schema import param


@dataclass(frozen=True)
class TrajectoryParams:
    """Reference path of Sections 4.1-4.3; ``speed`` (top level) rescales time only (D-SPEED).

    circle  x = radius sin(w t),  y = center_y - radius cos(w t),  w = speed / radius      (D-CIRCLE)
    eight   x = amp_x sin(a t),   y = amp_y sin(2 a t), a chosen so that the mean speed over a lap
            equals ``speed`` (the printed a = 0.15 1/s is a mean speed of 0.291 m/s)
    square  side ``side`` [m], counter-clockwise from ``start`` heading +y at constant ``speed``;
            at each corner the heading steps by +90 deg and omega_ref = 0 (the Dirac is dropped, D-CORNER)
    """

    name: Literal[PATHS] = "circle"
    initial_pose: tuple = param((0.0, 0.0, 0.0), unit="m, m, rad")  # robot's (x, y, theta) at t = 0
    radius: float = param(2.5, gt=0, unit="m")
    center_y: float = param(3.5, unit="m")
    amp_x: float = param(2.0, gt=0, unit="m")
    amp_y: float = param(1.0, gt=0, unit="m")
    side: float = param(2.0, gt=0, unit="m")
    start: tuple = param((2.0, 0.0), unit="m")
    speeds: tuple = param((0.25, 0.5, 1.0), gt=0, unit="m/s")  # the paper's three speeds (speed_level 0, 1, 2)
    eight_speed: Literal["mean", "peak"] = "mean"  # what "speed" means on the eight: lap mean or peak (D-SPEED)

    def rate(self, speed: float) -> float:
        """Angular rate [1/s] of the reference parameter at ``speed`` [m/s] (circle w, eight a; square 0)."""
        if self.name == "circle":
            return speed / self.radius
        if self.name == "eight":
            return speed / eight_speed_per_rate(self.amp_x, self.amp_y, self.eight_speed)
        return 0.0

    def lap_time(self, speed: float) -> float:
        """Duration [s] of one lap of the reference at ``speed`` [m/s]."""
        if self.name == "square":
            return 4.0 * self.side / speed
        return 2.0 * math.pi / self.rate(speed)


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


# integer codes of the paths (compile-time constants of reference())
CIRCLE, EIGHT, SQUARE = (PATHS.index(p) for p in ("circle", "eight", "square"))


@nb.njit(cache=True, inline="always")
def reference(t, p):
    """(x_ref [m], y_ref [m], theta_ref [rad], v_ref [m/s], omega_ref [rad/s]) at time t [s] for the path
    block p.trajectory at speed p.run.speed (reference rate p.run.rate)."""
    tr = p.trajectory
    if tr.name == CIRCLE:
        w = p.run.rate
        return (tr.radius * np.sin(w * t), tr.center_y - tr.radius * np.cos(w * t), w * t, tr.radius * w, w)
    if tr.name == EIGHT:
        a = p.run.rate
        c1, s1 = np.cos(a * t), np.sin(a * t)
        c2, s2 = np.cos(2.0 * a * t), np.sin(2.0 * a * t)
        dx = tr.amp_x * a * c1
        dy = 2.0 * tr.amp_y * a * c2
        ddx = -tr.amp_x * a * a * s1
        ddy = -4.0 * tr.amp_y * a * a * s2
        v2 = dx * dx + dy * dy
        return (
            tr.amp_x * s1,
            tr.amp_y * s2,
            np.arctan2(dy, dx),
            np.sqrt(v2),
            (dx * ddy - dy * ddx) / v2,
        )
    speed = p.run.speed
    s = speed * t
    k = int(math.floor(s / tr.side + 1e-12))
    along = s - k * tr.side
    th = 0.5 * np.pi * (k + 1)
    # Corner j of the counter-clockwise square: start, then rotate the side vector by +90 deg each time.
    cx, cy = tr.start[0], tr.start[1]
    dxs, dys = 0.0, tr.side
    for _ in range(k % 4):
        cx += dxs
        cy += dys
        dxs, dys = -dys, dxs
    ux, uy = dxs / tr.side, dys / tr.side
    return cx + along * ux, cy + along * uy, th, speed, 0.0
