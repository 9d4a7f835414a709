"""The external disturbance of Section 4.1 and the level at which it enters the robot.

Printed:  f_i (i = 1, 2) = N(mu = 5, sigma^2 = 0.1) if t in [t1, t2], 0 otherwise.

Not given (deviation D-DIST): the window, how often the Gaussian is drawn, and where f enters.
Our reading: f is drawn every ``sample_time`` seconds and held (Simulink's Random Number block), seeded
with ``seed``; the window is [t1, t2] as fractions of the run.  Three entry levels, all exact inside the
full-order plant (none needs df/dt, so the held noise is never differentiated):

    force         F = (f1 [N], f2 [N m]) is the generalised force S^T tau_d of eq. (5)
    wheel_torque  F = (f1 / r, R f2 / r): f are wheel-torque sums/differences, which is what the printed
                  F_m of (7) implies (its f_m1 carries 1/(m r), its f_m2 carries R/(r I))
    lumped        F_m = f enters eq. (7) directly: the motor voltages see u + B_m^-1 f

Lumped disturbance seen by the reduced model, between the jumps of the held noise (dF/dt = 0):
    F_m = (-R_m F1 / (m L_m), -R_m F2 / (I L_m))   for force / wheel_torque;   F_m = f   for lumped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..jit import njit
from ..schema import code, param, require
from .metrics import disturbance_window
from .plant import B_m_solve


@dataclass(frozen=True)
class DisturbanceParams:
    """f_i ~ N(mean, variance) on [t1, t2) (fractions of the run, or seconds), held for ``sample_time`` (D-DIST)."""

    enabled: bool = True
    # force: F = f [N, N m]; wheel_torque: F = (f1 / r, R f2 / r) as F_m of (7); lumped: F_m = f
    entry: Literal["force", "wheel_torque", "lumped"] = "lumped"
    mean: float = param(5.0)
    variance: float = param(0.1, ge=0)
    sample_time: float = param(0.1, gt=0, unit="s")  # zero-order hold (Simulink Random Number block default)
    # the window [t1, t2): fractions of the run (the same part of every run) or seconds (the same times, as a
    # Simulink model with a fixed stop time would have them; a run shorter than t2 sees part of it or none)
    window: Literal["fraction", "seconds"] = "fraction"
    t1: float = param(0.4, ge=0, why="(fraction of the run, or [s] with window=seconds)")  # window start
    t2: float = param(0.6, ge=0, why="(fraction of the run, or [s] with window=seconds)")  # window end

    def check(self, prefix: str) -> None:
        top = "1" if self.window == "fraction" else "inf"
        for key, v in (("t1", self.t1), ("t2", self.t2)):
            require(
                self.window != "fraction" or v <= 1,
                f"{prefix}.{key}",
                v,
                "must satisfy 0 <= value <= 1 (fraction of the run; disturbance.window=seconds for times)",
            )
        require(self.t1 <= self.t2, f"{prefix}.t2", self.t2, f"must satisfy t1 ({self.t1}) <= t2 <= {top}")
        require(
            self.t1 < self.t2 or not self.enabled,
            f"{prefix}.t2",
            self.t2,
            f"must be > t1 ({self.t1}): the window is empty (set disturbance.enabled=false for no disturbance)",
        )


# integer codes of the entry levels (compile-time constants of entry())
ENTRY_FORCE, ENTRY_WHEEL_TORQUE, ENTRY_LUMPED = (
    code(DisturbanceParams, "entry", e) for e in ("force", "wheel_torque", "lumped")
)


def noise_sequence(params, duration: float) -> np.ndarray:
    """Held disturbance samples f[k] = (f1, f2) on [k Ts, (k+1) Ts), zero outside the window.

    Drawn from numpy's PCG64 with ``params.seed``: same config, same seed, same sequence.
    """
    d = params.disturbance
    n = int(np.ceil(duration / d.sample_time + 1e-9)) + 1
    rng = np.random.default_rng(params.seed)
    f = d.mean + np.sqrt(d.variance) * rng.standard_normal((n, 2))
    t = np.arange(n) * d.sample_time
    t1, t2 = disturbance_window(d, duration)
    active = (t >= t1 - 1e-12) & (t < t2 - 1e-12) & d.enabled
    f[~active] = 0.0
    return f


@njit(inline="always")
def entry(f1, f2, p):
    """(F1 [N], F2 [N m], du_r [V], du_l [V]) for disturbance sample (f1, f2) at entry level p.disturbance.entry."""
    if p.disturbance.entry == ENTRY_FORCE:
        return f1, f2, 0.0, 0.0
    if p.disturbance.entry == ENTRY_WHEEL_TORQUE:
        return f1 / p.plant.r, p.plant.R * f2 / p.plant.r, 0.0, 0.0
    if p.disturbance.entry == ENTRY_LUMPED:
        du_r, du_l = B_m_solve(f1, f2, p)
        return 0.0, 0.0, du_r, du_l
    raise ValueError("unknown disturbance entry code")
