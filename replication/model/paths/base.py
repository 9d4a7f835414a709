"""What every reference path has, and the registry of paths by name.

A path is a frozen parameter dataclass (a subclass of ``PathParams``: its fields are the keys of
conf/trajectory/<name>.yaml besides ``label`` and ``speeds``, its ``rate`` and ``lap_time`` give the time
scale at a speed) and a reference function ``f(t, p) -> (x_ref, y_ref, theta_ref, v_ref, omega_ref)`` of
time t [s] and the kernel p (the path's own block is ``p.<name>``, the speed ``p.run.speed``, the rate
``p.run.rate``), registered together by ``@register(Params)``.  The contract, which tests/test_paths.py
checks for every registered path:

- v_ref = sqrt(dx^2 + dy^2) and omega_ref = (dx ddy - dy ddx) / v_ref^2 (Section 4.1), the derivatives of
  the pose, and theta_ref the direction of travel;
- the mean of v_ref over a lap (``lap_time(speed)``) is ``speed`` (D-SPEED: the paper's speed levels are
  lap means), and a lap ends where it began.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...schema import param


@dataclass(frozen=True)
class PathParams:
    """The keys every path has; ``speed`` (top level) rescales time only (D-SPEED)."""

    name: str = ""
    initial_pose: tuple = param((0.0, 0.0, 0.0), unit="m, m, rad")  # the robot's (x, y, theta) at t = 0

    def rate(self, speed: float) -> float:
        """Angular rate [1/s] of the reference parameter at ``speed`` [m/s] (0 if the path has none)."""
        return 0.0

    def lap_time(self, speed: float) -> float:
        """Duration [s] of one lap of the reference at ``speed`` [m/s]: one turn of its parameter, 2 pi / rate
        (a path without a rate defines its own)."""
        rate = self.rate(speed)
        if rate <= 0.0:
            raise NotImplementedError(f"{type(self).__name__} has no rate: it must define lap_time")
        return 2.0 * math.pi / rate


PATHS: dict[str, tuple[type, object]] = {}  # name -> (parameter class, reference function); order = codes


def register(cls):
    """Register the decorated reference function as path ``cls.name`` with parameter block ``cls``."""

    def deco(fn):
        name = cls.name
        if not name or name in PATHS:
            raise ValueError(f"path {cls.__name__}: its name {name!r} is empty or taken")
        PATHS[name] = (cls, fn)
        return fn

    return deco


def code(name: str) -> int:
    """A path's integer code (its position in the registry; p.run.path)."""
    return list(PATHS).index(name)
