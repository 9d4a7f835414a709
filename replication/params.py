"""Frozen parameter dataclasses: the field names are the YAML keys, each field states its range once,
each block owns its derived gains (properties), and ``RunParams.kernel()`` hands them to the compiled loop.

Every choice the paper leaves open is a field here with a default in ``conf/`` and an entry in
REPORT.md's deviations list; the ``D-...`` tags in the comments point to those entries.  How a field is
declared and checked is in schema.py; the cross-field checks are the ``check`` methods below.
"""

from __future__ import annotations

import dataclasses
import math
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from .catalog import PATHS, STRATEGIES
from .gains import bandwidth_gains, predefined_time_gains
from .schema import ConfigError, block, build, code, kernel_block, kernel_type, param, require, to_dict
from .state import OUT_NAMES, STATE_NAMES

__all__ = ["ConfigError", "RunParams"]


def _gains(T: str, i: int, doc: str) -> property:
    """Lemma-1 gain number i (0, 1, 2) for the block's eps and predefined time ``T`` (gains.py)."""
    return property(lambda s: predefined_time_gains(s.eps, getattr(s, T))[i], doc=doc)


# --------------------------------------------------------------------------------------------- plant
@dataclass(frozen=True)
class PlantParams:
    """Table 1 (Qbot 2 with geared DC motors)."""

    R: float = param(0.115, gt=0, unit="m")  # half of the wheel track (the paper's 2R is the wheel distance)
    r: float = param(0.035, gt=0, unit="m")  # wheel radius; Table 1 prints "0.0.35" (D-R)
    R_m: float = param(5.39, gt=0, unit="ohm")  # armature resistance
    L_m: float = param(0.000362, gt=0, unit="H")  # armature inductance
    I: float = param(2.5, gt=0, unit="kg m^2")  # yaw inertia, as printed (D-KE)
    m: float = param(3.82, gt=0, unit="kg")  # mass
    N: float = param(30.0, gt=0, unit="-")  # gear ratio
    k_e: float = param(0.00114286, gt=0, unit="V s/rad")  # back-EMF constant as printed (D-KE)
    k_tau: float = param(0.1091348, gt=0, unit="N m/A")  # torque constant

    # the reduced model (7) and the motor equations in these parameters (derivation in plant.py)
    A_m = property(lambda s: -s.R_m / s.L_m, doc="diagonal of A_m [1/s]")
    B_v = property(lambda s: s.N * s.k_tau / (s.m * s.r * s.L_m), doc="B_m row 1 [m/s^3/V]")
    B_w = property(lambda s: s.R * s.N * s.k_tau / (s.r * s.I * s.L_m), doc="B_m row 2 [rad/s^3/V]")
    C_v = property(lambda s: -2.0 * s.N**2 * s.k_e * s.k_tau / (s.m * s.r**2 * s.L_m), doc="C_m[0, 0] [1/s^2]")
    C_w = property(lambda s: -2.0 * s.R**2 * s.N**2 * s.k_e * s.k_tau / (s.r**2 * s.I * s.L_m), doc="C_m[1, 1] [1/s^2]")
    torque_gain = property(lambda s: s.N * s.k_tau / s.r, doc="wheel force per armature current N k_tau / r [N/A]")
    emf_gain = property(lambda s: s.k_e * s.N / s.r, doc="back-EMF per body speed k_e N / r [V s/m]")


@dataclass(frozen=True)
class MismatchParams:
    """The true robot against the controllers' model (beyond the paper): m_true = m * m_factor, I likewise.

    ``plant`` is the model every controller and the NESO use; the simulated physics uses the scaled
    values, so the difference enters the lumped disturbance F_m seen by the reduced model.
    """

    m_factor: float = param(1.0, ge=0.1, le=10.0, symbol="factor")
    I_factor: float = param(1.0, ge=0.1, le=10.0, symbol="factor")


# ---------------------------------------------------------------------------------------- trajectory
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


RECORD_LIMIT = 2e9  # [bytes] of recorded signals one run may allocate


def _resolve(cfg) -> dict:
    """A DictConfig resolved to plain containers; an interpolation that fails names its key.  speed_level
    (an index into trajectory.speeds) is checked first, so its message says what it must be."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    if "speed_level" in cfg and "trajectory" in cfg and "speeds" in cfg.trajectory:
        lvl, n = cfg._get_node("speed_level")._value(), len(cfg.trajectory.speeds)
        require(
            isinstance(lvl, int) and not isinstance(lvl, bool) and 0 <= lvl < n,
            "speed_level",
            lvl,
            f"must be an integer 0..{n - 1} (an index into trajectory.speeds = {list(cfg.trajectory.speeds)})",
        )
    try:
        return OmegaConf.to_container(cfg, resolve=True)
    except OmegaConfBaseException as exc:
        key = getattr(exc, "full_key", None) or "?"
        raise ConfigError(f"config key '{key}' could not be resolved: {str(exc).splitlines()[0]}") from None


def eight_speed_per_rate(amp_x: float, amp_y: float, which: str = "mean") -> float:
    """Lap-mean (or peak) speed [m/s] of x = amp_x sin(a t), y = amp_y sin(2 a t) per unit rate a [1/s].

    Speed = a sqrt(amp_x^2 cos^2(u) + 4 amp_y^2 cos^2(2u)), u = a t.
    """
    import numpy as np
    from scipy.integrate import quad

    speed = lambda u: np.sqrt(amp_x**2 * np.cos(u) ** 2 + 4 * amp_y**2 * np.cos(2 * u) ** 2)  # noqa: E731
    if which == "peak":
        return float(speed(np.linspace(0.0, 2 * np.pi, 20001)).max())
    val, _ = quad(speed, 0, 2 * np.pi, limit=200)
    return val / (2 * np.pi)


# -------------------------------------------------------------------------------------- controllers
LEMMA1 = "(Lemma 1)"


@dataclass(frozen=True)
class Theorem1Params:
    """Predefined-time kinematic law, eqs (16)-(17), Table 2; b1..b6 from Lemma 1 (gains.py)."""

    eps: float = param(0.5, gt=0, lt=1, why=LEMMA1)
    T1: float = param(2.0, gt=0, unit="s")
    T2: float = param(2.0, gt=0, unit="s")
    k1: float = param(4.0, gt=0)
    k2: float = param(8.0, ge=0)  # 0: omega_c without the y-error term (the laws the abstract improves on)
    b7: float = param(0.01, ge=0, unit="m/s")
    # exact: v_ref cos(e_theta) + omega_c e_y (needed by (18)); printed: v_ref + omega_ref e_y (D-VC)
    vc_form: Literal["exact", "printed"] = "exact"
    sign_layer: float = param(
        0.0, ge=0, unit="m"
    )  # sat() layer replacing sgn(zeta); 0 = sgn as printed in (16) (D-SAT)

    b1, b2, b3 = (_gains("T1", i, "Lemma-1 gain for T1") for i in range(3))
    b4, b5, b6 = (_gains("T2", i, "Lemma-1 gain for T2") for i in range(3))


@dataclass(frozen=True)
class ClassicalKinematicParams:
    """Kanayama-type law of Groups 1 and 2 (Section 4): v_c = v_r cos e_th + kx e_x,
    omega_c = omega_r + v_r ky e_y + v_r k_theta sin e_th."""

    kx: float = param(10.0, gt=0)
    ky: float = param(10.0, gt=0)
    ktheta: float = param(7.0, gt=0)


@dataclass(frozen=True)
class PTNFTSMCParams:
    """Theorem 2, eqs (35)-(40), Table 2; c1..c3 from Lemma 1 with T3 (gains.py)."""

    eps: float = param(0.5, gt=0, lt=1, why=LEMMA1)
    T3: float = param(0.5, gt=0, unit="s")
    alpha: float = param(30.0, gt=0)
    beta: float = param(10.0, gt=0)
    p1: float = param(5.0 / 3.0, gt=1, why="(fast term of the surface (35))")  # Table 2 (D-PQ)
    q1: float = param(
        7.0 / 5.0, gt=0, lt=2, why="(the equivalent control (39) needs |de_V|^(2-q1), nonsingular only for q1 < 2)"
    )  # Table 2 (D-PQ)
    c4: float = param(0.01, ge=0)
    sat_layer: float = param(0.05, ge=0, why="(0 = sign)")  # Remark 5 boundary layer for sign(S); not given (D-SAT)
    # proof: reaching terms inside (beta/q1)|de|^(1-q1)(...) as (43) needs; nonsingular: outside (D-REACH)
    reaching: Literal["proof", "nonsingular"] = "proof"
    edot_floor: float = param(1e-3, gt=0, unit="m/s^2")  # |de_V| floor in |de_V|^(1-q1) for reaching=proof (D-REACH)

    c1, c2, c3 = (_gains("T3", i, "Lemma-1 gain for T3") for i in range(3))
    edot_floor_power = property(lambda s: s.edot_floor ** (1.0 - s.q1), doc="floor^(1-q1), the gain below the floor")


@dataclass(frozen=True)
class FTNFTSMCParams:
    """Group 1 dynamic law (ref. [36] as printed in Section 4)."""

    lambda1: float = param(0.5, gt=0)
    lambda2: float = param(0.5, gt=0)
    gamma1: float = param(2.5, gt=0)
    gamma2: float = param(5.0 / 3.0, gt=1, lt=2, why="(nonsingular, finite time on S = 0)")
    Kp: float = param(20.0, gt=0)
    Kd: float = param(20.0, gt=0)
    c1: float = param(0.5, gt=0, lt=1, why="(fixed-time reaching)")
    c2: float = param(1.5, gt=1, why="(fixed-time reaching)")

    def check(self, prefix: str) -> None:
        require(self.gamma1 > self.gamma2, f"{prefix}.gamma1", self.gamma1, "must satisfy gamma1 > gamma2")


@dataclass(frozen=True)
class AITSMCParams:
    """Group 2 dynamic law (ref. [17] as printed in Section 4)."""

    lambda1: float = param(4.0, gt=0)
    lambda2: float = param(4.0, gt=0)
    m_ratio: float = param(5.0 / 7.0, gt=0, lt=1, symbol="m1/m2")
    alpha: float = param(0.55, gt=0, lt=1)
    beta: float = param(4.0, gt=0)
    k: float = param(0.05, gt=0)  # k1 = k2
    gamma0: float = param(0.0, ge=0)  # initial adaptive gain (not given)
    # printed: S = de + Int(l1 e + l2 sig(e)^m); damped: S = de + l1 e + l2 Int sig(e)^m (D-AITSMC)
    surface: Literal["printed", "damped"] = "damped"
    # leaky: k dg/dt = |S| - g ; integral: dg/dt = |S| / k (D-ADAPT)
    adaptive_law: Literal["leaky", "integral"] = "leaky"


# Every law block by its name in the kernel (the laws read p.<name>.<key>), and each strategy's pair.
LAWS = {
    "theorem1": Theorem1Params,
    "classical": ClassicalKinematicParams,
    "ptnftsmc": PTNFTSMCParams,
    "ftnftsmc": FTNFTSMCParams,
    "aitsmc": AITSMCParams,
}
STRATEGY_LAWS = {
    "proposed": ("theorem1", "ptnftsmc"),
    "group1": ("classical", "ftnftsmc"),
    "group2": ("classical", "aitsmc"),
}
KINEMATIC_LAWS = ("theorem1", "classical")  # a law's position is its code in p.run.kinematic
DYNAMIC_LAWS = ("ptnftsmc", "ftnftsmc", "aitsmc")  # ... and in p.run.dynamic
assert set(STRATEGY_LAWS) == set(STRATEGIES) and set(KINEMATIC_LAWS + DYNAMIC_LAWS) == set(LAWS)


@dataclass(frozen=True)
class ControllerParams:
    """A strategy (the name) with its kinematic and its dynamic law block (conf/controller/<name>.yaml)."""

    name: Literal[STRATEGIES] = "proposed"
    kinematic: Any = dataclasses.field(default_factory=Theorem1Params)
    dynamic: Any = dataclasses.field(default_factory=PTNFTSMCParams)

    @classmethod
    def from_cfg(cls, data: Mapping[str, Any], prefix: str = "controller") -> "ControllerParams":
        if not isinstance(data, Mapping):
            raise ConfigError(f"config key '{prefix}' must be a mapping, got {data!r}")
        name = data.get("name")
        require(name in STRATEGIES, f"{prefix}.name", name, f"must be one of {', '.join(STRATEGIES)}")
        extra = sorted(set(data) - {"name", "kinematic", "dynamic"})
        if extra:
            raise ConfigError(f"unknown config key '{prefix}.{extra[0]}'; allowed: name, kinematic, dynamic")
        kin, dyn = (LAWS[n] for n in STRATEGY_LAWS[name])
        return cls(
            name,
            build(kin, data.get("kinematic", {}), f"{prefix}.kinematic"),
            build(dyn, data.get("dynamic", {}), f"{prefix}.dynamic"),
        )

    def law(self, name: str):
        """The block of law ``name`` (LAWS): this strategy's own, or the default block if inactive."""
        for b in (self.kinematic, self.dynamic):
            if type(b) is LAWS[name]:
                return b
        return LAWS[name]()


# ----------------------------------------------------------------------------------- observer etc.
@dataclass(frozen=True)
class ObserverParams:
    """NESO (24)-(25) with bandwidth gains (Remark 3, gains.py)."""

    omega0: float = param(150.0, gt=0, unit="rad/s")  # bandwidth
    fal_alpha: float = param(0.5, gt=0, le=1)  # exponent of fal (Remark 3: "typically 0.5")
    fal_sigma: float = param(1.0, gt=0)  # linear interval; not given. 1 makes (27) exact for |x1~| <= 1 (D-FAL)

    fal_scale = property(lambda s: s.fal_sigma ** (1.0 - s.fal_alpha), doc="sigma^(1-alpha) of fal's linear part")
    kappa1, kappa2, kappa3 = (property(lambda s, i=i: bandwidth_gains(s.omega0)[i], doc="Remark 3") for i in range(3))


@dataclass(frozen=True)
class DisturbanceParams:
    """f_i ~ N(mean, variance) on [t1, t2] (fractions of the run), held for ``sample_time`` (D-DIST)."""

    enabled: bool = True
    # force: F = f [N, N m]; wheel_torque: F = (f1 / r, R f2 / r) as F_m of (7); lumped: F_m = f
    entry: Literal["force", "wheel_torque", "lumped"] = "lumped"
    mean: float = param(5.0)
    variance: float = param(0.1, ge=0)
    sample_time: float = param(0.1, gt=0, unit="s")  # zero-order hold (Simulink Random Number block default)
    t1: float = param(0.4, ge=0, le=1, why="(fraction of the run)")  # window start
    t2: float = param(0.6, ge=0, le=1, why="(fraction of the run)")  # window end

    def check(self, prefix: str) -> None:
        require(self.t1 <= self.t2, f"{prefix}.t2", self.t2, f"must satisfy t1 ({self.t1}) <= t2 <= 1")
        require(
            self.t1 < self.t2 or not self.enabled,
            f"{prefix}.t2",
            self.t2,
            f"must be > t1 ({self.t1}): the window is empty (set disturbance.enabled=false for no disturbance)",
        )


@dataclass(frozen=True)
class CommandFilterParams:
    """Second-order command filter that supplies V_c and its two derivatives (D-VCDOT)."""

    omega: float = param(200.0, gt=0, unit="rad/s")  # natural frequency, critically damped
    # D-INIT: the filter starts on the kinematic law's V_c^raw(0) (so e_V(0) = -V_c(0) for the robot at rest),
    # or at rest like the robot (V_c(0) = 0, e_V(0) = 0); its derivatives start at 0 either way
    start: Literal["command", "rest"] = "command"


@dataclass(frozen=True)
class DigitalParams:
    """A digital implementation of the controllers (beyond the paper; simulation.py explains the scheme).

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
    step: float = param(1e-3, gt=0, le=0.01, unit="s")  # fixed RK4 step, chosen by the convergence study (D-STEP)
    laps: float = param(1.0, gt=0)  # run duration in laps of the reference (D-TSIM)
    record_dt: float = param(0.01, gt=0, unit="s")  # output sample period of the recorded signals
    u_max: float = param(math.inf, gt=0, finite=False, unit="V", why="(.inf for no limit)")  # none in the paper
    divergence_limit: float = param(1e6, gt=0)  # |state| above this stops the run as diverged

    def check(self, prefix: str) -> None:
        ratio = self.record_dt / self.step
        require(
            abs(ratio - round(ratio)) < 1e-6 and ratio >= 1,
            f"{prefix}.record_dt",
            self.record_dt,
            f"must be a whole multiple (>= 1) of sim.step = {self.step}",
        )


# ------------------------------------------------------------------------------------------ the run
@dataclass(frozen=True)
class RunParams:
    plant: PlantParams = block(PlantParams)
    mismatch: MismatchParams = block(MismatchParams)
    trajectory: TrajectoryParams = block(TrajectoryParams)
    controller: ControllerParams = dataclasses.field(default_factory=ControllerParams)
    observer: ObserverParams = block(ObserverParams)
    disturbance: DisturbanceParams = block(DisturbanceParams)
    command_filter: CommandFilterParams = block(CommandFilterParams)
    sim: SimParams = block(SimParams)
    digital: DigitalParams = block(DigitalParams)
    speed: float = param(0.5, gt=0, le=5.0, unit="m/s")
    neso: bool = True  # NESO feedforward (-x3^) on/off; the observer always runs
    seed: int = param(0, ge=0)

    # config keys that steer composition or output, not the simulation
    NOT_PARAMS = (
        "hydra",
        "reading",
        "out_dir",
        "run_name",
        "experiment_runs",
        "speed_level",
        "study",
        "study_title",
        "derived",
        "overrides",
    )

    # ------------------------------------------------------------------ construction and checks
    @classmethod
    def from_cfg(cls, cfg: Mapping[str, Any]) -> "RunParams":
        """Validated parameters from a resolved config mapping (OmegaConf containers are converted)."""
        if not isinstance(cfg, dict):  # a DictConfig: resolve it (omegaconf is imported only if used)
            cfg = _resolve(cfg)
        cfg = {k: v for k, v in cfg.items() if k not in cls.NOT_PARAMS}
        controller = ControllerParams.from_cfg(cfg.pop("controller", {}))
        params = dataclasses.replace(build(cls, cfg, ""), controller=controller)
        params.check()  # again: build checked the cross-field rules with the default controller
        return params

    def check(self, prefix: str = "") -> None:
        """Cross-block checks (run by build after each block checked itself)."""
        h = self.sim.step
        n_steps = round(self.duration / h)
        require(
            n_steps >= round(self.sim.record_dt / h),
            "sim.laps",
            self.sim.laps,
            f"must give at least one record_dt of simulated time (one lap is {self.lap_time:.4g} s)",
        )
        n_rec = n_steps // round(self.sim.record_dt / h) + 1
        size = n_rec * (len(STATE_NAMES) + len(OUT_NAMES)) * 8
        require(
            size <= RECORD_LIMIT,
            "sim.laps",
            self.sim.laps,
            f"records {size / 1e9:.3g} GB of signals (limit {RECORD_LIMIT / 1e9:g} GB): fewer laps or a larger "
            f"sim.record_dt (now {self.sim.record_dt:g} s)",
        )
        ts, h = self.disturbance.sample_time, self.sim.step
        require(
            abs(ts / h - round(ts / h)) < 1e-6,
            "disturbance.sample_time",
            ts,
            f"must be a whole multiple of sim.step = {h} (the held noise must switch on step boundaries)",
        )
        # RK4 is stable for |lambda h| < 2.78; keep the fastest designed mode (command filter or NESO) well inside.
        o = self.observer
        fastest = max(self.command_filter.omega, o.kappa1 / o.fal_sigma ** (1 - o.fal_alpha))
        require(
            fastest * h < 1.0,
            "sim.step",
            h,
            f"must be < {1.0 / fastest:.3g} s for the command filter / NESO bandwidth ({fastest:.3g} rad/s)",
        )
        dg = self.digital
        if dg.sampled:
            ratio = dg.sample_time / h
            require(
                abs(ratio - round(ratio)) < 1e-6 and ratio >= 1,
                "digital.sample_time",
                dg.sample_time,
                f"must be a whole multiple (>= 1) of sim.step = {h} (the plant is integrated between samples)",
            )
        if dg.actuator_lag > 0:
            require(
                h < dg.actuator_lag,
                "digital.actuator_lag",
                dg.actuator_lag,
                f"must exceed sim.step = {h} (RK4 on the driver's pole 1/lag)",
            )
        # D-REACH, reaching = proof with q1 > 1: near de = 0 the law is w = G (de gain + Rch) with G = (beta/q1)
        # floor^(1-q1), a mode d(de)/dt = -G de of rate >= G; RK4 needs |lambda h| < 2.78, keep G h < 1.
        d = self.controller.dynamic
        if isinstance(d, PTNFTSMCParams) and d.reaching == "proof" and d.q1 > 1:
            G = d.beta / d.q1 * d.edot_floor_power
            require(
                G * h < 1.0,
                "controller.dynamic.edot_floor",
                d.edot_floor,
                f"gives the reaching gain (beta/q1) floor^(1-q1) = {G:.4g} 1/s near de = 0, too fast for "
                f"sim.step = {h} (needs gain * step < 1): a larger floor, or sim.step < {1.0 / G:.3g} s",
            )
        # The laws cancel the electrical pole -R_m/L_m exactly only while u is unclipped and the model's m, I
        # are the robot's: a voltage limit exposes the whole pole, a mass error the fraction |1 - 1/factor|.
        pole = self.plant.R_m / self.plant.L_m
        exposed = max(
            abs(1 - 1 / self.mismatch.m_factor),
            abs(1 - 1 / self.mismatch.I_factor),
            1.0 if math.isfinite(self.sim.u_max) else 0.0,
        )
        if exposed > 0:
            require(
                exposed * pole * h < 2.0,
                "sim.step",
                h,
                f"must be < {2.0 / (exposed * pole):.3g} s: with sim.u_max or mismatch set, the electrical pole "
                f"{exposed * pole:.4g} 1/s is no longer cancelled and RK4 needs |lambda h| < 2",
            )

    def config_hash(self) -> str:
        """10 hex digits of sha256 over the resolved parameters (YAML keys): names a run's folder."""
        import hashlib
        import json

        return hashlib.sha256(json.dumps(to_dict(self), sort_keys=True).encode()).hexdigest()[:10]

    def as_dict(self) -> dict:
        """Plain-dict form of the resolved parameters (YAML keys), plus the derived run quantities."""
        d = to_dict(self)
        d["derived"] = {"duration": self.duration, "lap_time": self.lap_time, "rate": self.rate}
        return d

    # ------------------------------------------------------------------ derived quantities
    @property
    def rate(self) -> float:
        """Angular rate [1/s] of the reference parameter (circle w, eight a; square: 0)."""
        return self.trajectory.rate(self.speed)

    @property
    def lap_time(self) -> float:
        """Duration of one lap of the reference [s]."""
        return self.trajectory.lap_time(self.speed)

    @property
    def duration(self) -> float:
        """Simulated time T_sim [s], a whole number of steps."""
        n = round(self.sim.laps * self.lap_time / self.sim.step)
        return n * self.sim.step

    def kernel(self):
        """The numeric view the compiled loop reads: one NamedTuple per block (inactive laws at their
        defaults, so every strategy shares one kernel type and one compilation) and the run block."""
        blocks = {n: kernel_block(getattr(self, n)) for n in BLOCKS}
        blocks.update({n: kernel_block(self.controller.law(n)) for n in LAWS})
        kin, dyn = STRATEGY_LAWS[self.controller.name]
        run = RunKernel(
            kinematic=KINEMATIC_LAWS.index(kin),
            dynamic=DYNAMIC_LAWS.index(dyn),
            neso=self.neso,
            speed=self.speed,
            rate=self.rate,
            m_true=self.plant.m * self.mismatch.m_factor,
            I_true=self.plant.I * self.mismatch.I_factor,
        )
        return Kernel(**blocks, run=run)


def unit_of(key: str, strategy: str = "proposed") -> str:
    """The unit of dotted config key ``key`` (controller.* of ``strategy``'s laws); '' if none or unknown."""
    parts = key.split(".")
    if parts[0] == "controller" and len(parts) == 3:
        kin, dyn = STRATEGY_LAWS[strategy]
        cls = LAWS[kin if parts[1] == "kinematic" else dyn]
    else:
        cls = RunParams
        for part in parts[:-1]:
            f = {f.name: f for f in dataclasses.fields(cls)}.get(part)
            if f is None or not f.metadata.get("block"):
                return ""
            cls = type(f.default_factory())
    f = {f.name: f for f in dataclasses.fields(cls)}.get(parts[-1])
    return f.metadata.get("unit", "") if f else ""


def help_text() -> str:
    """The config keys with their defaults (the dataclasses'), units and allowed values."""
    from .schema import describe

    lines = [
        "== Parameters (key, default, unit, allowed) ==",
        "Top level:",
        f"  {'speed_level':34s} {'1':18s} {'':12s} 0, 1 or 2: which of trajectory.speeds sets speed",
    ]
    lines += describe(RunParams, "")
    for f in dataclasses.fields(RunParams):
        if f.metadata.get("block"):
            lines.append(f"{f.name}:")
            lines += describe(type(f.default_factory()), f.name)
    for strategy, (kin, dyn) in STRATEGY_LAWS.items():
        lines.append(f"controller={strategy} (controller.kinematic.*, controller.dynamic.*):")
        lines += describe(LAWS[kin], "controller.kinematic") + describe(LAWS[dyn], "controller.dynamic")
    return "\n".join(lines)


# The kernel's types, generated from the dataclasses above (module attributes, so numba's cache can pickle them).
BLOCKS = tuple(f.name for f in dataclasses.fields(RunParams) if f.metadata.get("block"))
for _cls in [type(f.default_factory()) for f in dataclasses.fields(RunParams) if f.metadata.get("block")] + list(
    LAWS.values()
):
    kernel_type(_cls, globals())
# run-level quantities: the strategy's kinematic and dynamic law (codes in KINEMATIC_LAWS, DYNAMIC_LAWS), NESO
# feedforward, speed [m/s], reference rate [1/s], the true mass [kg] and inertia [kg m^2] of the simulated robot
# (plant model x mismatch factor)
RunKernel = namedtuple("RunKernel", "kinematic dynamic neso speed rate m_true I_true")
Kernel = namedtuple("Kernel", [*BLOCKS, *LAWS, "run"])
del _cls

# integer codes of the choices the laws branch on (compile-time constants in numba)
THEOREM1, CLASSICAL = (KINEMATIC_LAWS.index(n) for n in ("theorem1", "classical"))
PTNFTSMC, FTNFTSMC, AITSMC = (DYNAMIC_LAWS.index(n) for n in ("ptnftsmc", "ftnftsmc", "aitsmc"))
CIRCLE, EIGHT, SQUARE = (PATHS.index(p) for p in ("circle", "eight", "square"))
VC_EXACT = code(Theorem1Params, "vc_form", "exact")
REACH_PROOF = code(PTNFTSMCParams, "reaching", "proof")
AITSMC_DAMPED = code(AITSMCParams, "surface", "damped")
ADAPT_LEAKY = code(AITSMCParams, "adaptive_law", "leaky")
DVDT_NESO = code(DigitalParams, "dvdt_source", "neso")
DVDT_DIFFERENCE = code(DigitalParams, "dvdt_source", "difference")
ENTRY_FORCE, ENTRY_WHEEL_TORQUE, ENTRY_LUMPED = (
    code(DisturbanceParams, "entry", e) for e in ("force", "wheel_torque", "lumped")
)
