"""Reference trajectories: every module of this folder is a path (its parameter block and its reference
function, registered by name: base.py); ``reference(t, p)`` evaluates the run's path, chosen by its code
``p.run.path`` among the registered ones at compile time (an unknown code raises).

A new path is conf/trajectory/<name>.yaml plus <name>.py here (see circle.py): nothing else to edit.
"""

from __future__ import annotations

import numba as nb
from numba.extending import overload

from ...jit import njit
from ...registry import import_all
from .base import PATHS, PathParams, code

__all__ = ["PATHS", "PathParams", "code", "reference"]

import_all(__name__)


def reference(t, p):
    """(x_ref [m], y_ref [m], theta_ref [rad], v_ref [m/s], omega_ref [rad/s]) at time t [s] of the path
    with code p.run.path (compiled code only: the dispatch is built by the overload below)."""
    raise NotImplementedError("reference() runs inside compiled code")


def _chain(functions: tuple, i: int):
    """if p.run.path == i: functions[i](t, p) elif ... else raise, unrolled at compile time."""
    f = functions[i]
    if i == len(functions) - 1:

        def last(t, p):
            if p.run.path == i:
                return f(t, p)
            raise ValueError("unknown path code")

        return last
    rest = nb.njit(_chain(functions, i + 1))

    def step(t, p):
        if p.run.path == i:
            return f(t, p)
        return rest(t, p)

    return step


@overload(reference)
def _reference(t, p):
    return _chain(tuple(fn for _, fn in PATHS.values()), 0)


@njit()
def reference_at(t, p):
    """reference(t, p) callable from Python."""
    return reference(t, p)
