"""Every registered path (model/paths/) is what the paper defines it to be: its v_ref and omega_ref are
the derivatives of its pose, v_ref = |d(x, y)/dt| and omega_ref = d theta_ref/dt, and theta_ref is the
direction of travel, checked by central differences of the reference itself at several speeds.  A wrong
coefficient in any derivative (say the eight's ddy) fails here."""

from __future__ import annotations

import numpy as np
import pytest

from replication import layout
from replication.engine.params import RunParams
from replication.model.paths import PATHS, reference_at

DT = 1e-4  # [s] central-difference step (errors O(DT^2) on the smooth paths)


def _cases():
    for name in PATHS:
        levels = layout.speeds(name) if name in layout.paths() else (0.5,)
        for v in (*levels, 2.0 * max(levels)):
            yield name, v


@pytest.mark.parametrize("path,speed", list(_cases()), ids=lambda x: str(x))
def test_reference_velocities_are_the_derivatives_of_the_pose(path, speed):
    cls = PATHS[path][0]
    p = RunParams(trajectory=cls(), speed=speed)
    k = p.kernel()
    T = p.lap_time
    ts = np.linspace(0.013 * T, 0.987 * T, 157)  # inside one lap, not on the start
    bad = []
    for t in ts:
        x0, y0, th0, v, w = reference_at(t, k)
        xm, ym, thm, _, _ = reference_at(t - DT, k)
        xp, yp, thp, _, _ = reference_at(t + DT, k)
        if abs(thp - thm) > 0.1:  # a corner of the square between t - DT and t + DT: the Dirac is dropped
            continue
        dx, dy = (xp - xm) / (2 * DT), (yp - ym) / (2 * DT)
        speed_fd = np.hypot(dx, dy)
        w_fd = (thp - thm) / (2 * DT)
        heading = np.arctan2(np.sin(th0 - np.arctan2(dy, dx)), np.cos(th0 - np.arctan2(dy, dx)))
        tol = 1e-5 * max(1.0, speed)
        if abs(speed_fd - v) > tol or abs(w_fd - w) > 1e-4 * max(1.0, abs(w)) or abs(heading) > 1e-6:
            bad.append((round(float(t), 3), v, speed_fd, w, w_fd, heading))
    assert not bad, f"{path} at {speed} m/s: (t, v_ref, |dq/dt|, omega_ref, dtheta/dt, heading error): {bad[:3]}"


@pytest.mark.parametrize("path", list(PATHS))
def test_speed_is_the_papers_meaning(path):
    """The mean of v_ref over a lap is the run's speed (the circle and square: at every instant; the eight:
    its lap mean, D-SPEED), and a lap closes the path."""
    cls = PATHS[path][0]
    p = RunParams(trajectory=cls(), speed=0.5)
    k = p.kernel()
    T = p.lap_time
    ts = np.linspace(0.0, T, 4001)
    ref = np.array([reference_at(t, k) for t in ts])
    assert abs(np.trapezoid(ref[:, 3], ts) / T - 0.5) < 1e-3, (path, np.trapezoid(ref[:, 3], ts) / T)
    assert np.hypot(ref[-1, 0] - ref[0, 0], ref[-1, 1] - ref[0, 1]) < 1e-6 * max(1.0, T), path
