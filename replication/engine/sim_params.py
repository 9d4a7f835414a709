"""The simulation's own settings (beyond the model and the laws): the integration step, the run's length, the
record, the voltage limit and the divergence test (``sim``), and the digital implementation of the
controllers (``digital``).  Blocks of RunParams (params.py); their fields are the YAML keys of ``sim.*`` and
``digital.*``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from ..schema import param, require


@dataclass(frozen=True)
class DigitalParams:
    """A digital implementation of the controllers (beyond the paper; closed_loop.py explains the scheme).

    sample_time = 0 is the paper's continuous-time controller, evaluated in every RK4 stage; > 0: the
    kinematic law, the command filter, the dynamic law and the NESO run at the sample instants on sampled
    signals (their states advanced by forward Euler over one period, as an embedded loop would) and the
    voltages are held in between.  The sensing options need a sampled controller.
    """

    sample_time: float = param(0.0, ge=0, le=0.05, unit="s")  # controller period Ts; 0: continuous
    # D-VDOT: dV/dt fed to g_m and the NESO: the plant's (measured acceleration), the NESO's x2^, or a
    # first-order-filtered difference of the encoder velocity
    dvdt_source: Literal["measured", "neso", "difference"] = "measured"
    # the filter of the difference: its bandwidth times sample_time (0.2: 2000 rad/s at 10 kHz, 20 rad/s at
    # 100 Hz), a fixed fraction of the sample rate as an embedded filter would be designed; < 1 for a
    # stable forward-Euler filter
    dvdt_filter: float = param(0.2, gt=0, lt=1)
    # wheel encoders, counts per wheel revolution (0: exact angles); the Qbot 2's Kobuki base has 2578.33
    encoder_counts: float = param(0.0, ge=0, unit="counts/rev")
    pose_noise_xy: float = param(0.0, ge=0, unit="m")  # sd of Gaussian noise on the measured x, y
    pose_noise_theta: float = param(0.0, ge=0, unit="rad")  # sd of Gaussian noise on the measured heading
    actuator_lag: float = param(0.0, ge=0, unit="s")  # first-order motor-driver time constant; 0: none

    sampled = property(lambda s: s.sample_time > 0, doc="a sampled-data controller")

    def check(self, prefix: str) -> None:
        if not self.sampled:
            for key, value, ideal in (
                ("dvdt_source", self.dvdt_source, "measured"),
                ("encoder_counts", self.encoder_counts, 0.0),
                ("pose_noise_xy", self.pose_noise_xy, 0.0),
                ("pose_noise_theta", self.pose_noise_theta, 0.0),
            ):
                require(
                    value == ideal, f"{prefix}.{key}", value, f"needs a sampled controller ({prefix}.sample_time > 0)"
                )


@dataclass(frozen=True)
class SimParams:
    # fixed RK4 step, chosen by the convergence study (D-STEP)
    step: float = param(1e-3, gt=0, le=0.01, unit="s", label="step $h$")
    laps: float = param(1.0, gt=0)  # run duration in laps of the reference (D-TSIM)
    # a fixed T_sim instead (a Simulink stop time, the same at every speed); 0: sim.laps laps (D-TSIM)
    stop_time: float = param(0.0, ge=0, unit="s")
    record_dt: float = param(0.01, gt=0, unit="s")  # output sample period of the recorded signals
    # armature-voltage limit; none in the paper
    u_max: float = param(
        math.inf, gt=0, finite=False, unit="V", why="(.inf for no limit)", label="voltage limit $u_{max}$"
    )
    divergence_limit: float = param(1e6, gt=0)  # |state| above this stops the run as diverged
    # rk4: classical RK4 (D-STEP); exponential: the plant's linear part (currents, velocities, heading, wheel
    # angles, driver) solved exactly over each step, RK4 for the rest (engine/exponential.py); for a sampled
    # controller only (its voltages are held between the samples)
    integrator: Literal["rk4", "exponential"] = "rk4"

    def check(self, prefix: str) -> None:
        fixed = f"cannot be set with {prefix}.stop_time = {self.stop_time} s (a fixed T_sim): set one of them"
        require(self.stop_time == 0 or self.laps == 1, f"{prefix}.laps", self.laps, fixed)
        ratio = self.record_dt / self.step
        require(
            abs(ratio - round(ratio)) < 1e-6 and ratio >= 1,
            f"{prefix}.record_dt",
            self.record_dt,
            f"must be a whole multiple (>= 1) of sim.step = {self.step}",
        )
