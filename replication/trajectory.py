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

import numba as nb
import numpy as np

from .params import CIRCLE, EIGHT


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
