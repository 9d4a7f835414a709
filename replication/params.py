"""Frozen parameter dataclasses (field names = YAML keys) and the range checks run before any simulation.

Every choice the paper leaves open is a field here with a default in ``conf/`` and an entry in
REPORT.md's deviations list; the ``D-...`` tags in the comments point to those entries.

``RunParams.from_cfg`` turns a resolved Hydra/OmegaConf config into these dataclasses and raises
``ConfigError`` naming the key and the allowed range for anything out of range, unknown or mistyped.
``RunParams.kernel()`` flattens them into the numeric NamedTuple that the compiled loop reads.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any, Mapping, NamedTuple

from .nonlinearities import predefined_time_gains

try:  # config resolvers: ${pick:list,index} (a path's speed by level 0, 1, 2), ${plus:a,b}
    from omegaconf import OmegaConf

    if not OmegaConf.has_resolver("pick"):
        OmegaConf.register_new_resolver("pick", lambda seq, i: seq[int(i)])
    if not OmegaConf.has_resolver("plus"):
        OmegaConf.register_new_resolver("plus", lambda a, b: float(a) + float(b))
except ImportError:  # pragma: no cover - omegaconf is a dependency
    pass


class ConfigError(ValueError):
    """A config value outside its allowed range; the message names the key."""


def _require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"config key '{key}' = {value!r} is not allowed: {allowed}")


def _positive(obj, prefix: str, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        _require(math.isfinite(v) and v > 0, f"{prefix}.{n}", v, "must be a finite number > 0")


def _choice(obj, prefix: str, name: str, options: tuple[str, ...]) -> None:
    v = getattr(obj, name)
    _require(v in options, f"{prefix}.{name}", v, f"must be one of {', '.join(options)}")


def _build(cls, data: Mapping[str, Any], prefix: str):
    """Instantiate a (possibly nested) dataclass from a mapping, rejecting unknown keys and bad types."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"config key '{prefix}' must be a mapping, got {data!r}")
    known = {f.name: f for f in fields(cls)}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ConfigError(
            f"unknown config key '{prefix}.{unknown[0]}'; allowed keys under '{prefix}': {', '.join(known)}"
        )
    kwargs = {}
    for name, f in known.items():
        if name not in data:
            continue
        v = data[name]
        key = f"{prefix}.{name}"
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
        if dataclasses.is_dataclass(default):
            v = _build(type(default), v, key)
        elif isinstance(default, bool):
            _require(isinstance(v, bool), key, v, "must be true or false")
        elif isinstance(default, float):
            _require(isinstance(v, (int, float)) and not isinstance(v, bool), key, v, "must be a number")
            v = float(v)
        elif isinstance(default, int):
            _require(isinstance(v, int) and not isinstance(v, bool), key, v, "must be an integer")
        elif isinstance(default, str):
            _require(isinstance(v, str), key, v, "must be a string")
        elif isinstance(default, tuple):
            _require(isinstance(v, (list, tuple)) and len(v) == len(default), key, v,
                     f"must be a list of {len(default)} numbers")
            v = tuple(float(x) for x in v)
        kwargs[name] = v
    obj = cls(**kwargs)
    obj.validate(prefix)
    return obj


# --------------------------------------------------------------------------------------------- plant
@dataclass(frozen=True)
class PlantParams:
    """Table 1 (Qbot 2 with geared DC motors). SI units: m, ohm, H, kg m^2, kg, -, V s/rad, N m/A."""

    R: float = 0.115          # half of the wheel track [m] (the paper's 2R is the wheel distance)
    r: float = 0.035          # wheel radius [m]; Table 1 prints "0.0.35" (D-R)
    R_m: float = 5.39         # armature resistance [ohm]
    L_m: float = 0.000362     # armature inductance [H]
    I: float = 2.5            # yaw inertia [kg m^2], as printed (D-KE)
    m: float = 3.82           # mass [kg]
    N: float = 30.0           # gear ratio
    k_e: float = 0.00114286   # back-EMF constant [V s/rad] as printed (D-KE)
    k_tau: float = 0.1091348  # torque constant [N m/A]

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, *[f.name for f in fields(self)])


@dataclass(frozen=True)
class MismatchParams:
    """The true robot against the controllers' model (beyond the paper): m_true = m * m_factor, I likewise.

    ``plant`` is the model every controller and the NESO use; the simulated physics uses the scaled
    values, so the difference enters the lumped disturbance F_m seen by the reduced model.
    """

    m_factor: float = 1.0
    I_factor: float = 1.0

    def validate(self, prefix: str) -> None:
        for n in ("m_factor", "I_factor"):
            v = getattr(self, n)
            _require(math.isfinite(v) and 0.1 <= v <= 10.0, f"{prefix}.{n}", v, "must satisfy 0.1 <= factor <= 10")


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

    name: str = "circle"
    initial_pose: tuple = (0.0, 0.0, 0.0)  # robot's (x [m], y [m], theta [rad]) at t = 0
    radius: float = 2.5
    center_y: float = 3.5
    amp_x: float = 2.0
    amp_y: float = 1.0
    side: float = 2.0
    start: tuple = (2.0, 0.0)
    speeds: tuple = (0.25, 0.5, 1.0)       # the paper's three speeds for this path [m/s] (speed_level 0, 1, 2)
    eight_speed: str = "mean"              # what "speed" means on the eight: its lap mean or its peak (D-SPEED)

    def validate(self, prefix: str) -> None:
        _choice(self, prefix, "name", ("circle", "eight", "square"))
        _choice(self, prefix, "eight_speed", ("mean", "peak"))
        for i, v in enumerate(self.speeds):
            _require(math.isfinite(v) and v > 0, f"{prefix}.speeds[{i}]", v, "must be > 0")
        _positive(self, prefix, "radius", "amp_x", "amp_y", "side")
        for i, v in enumerate(self.initial_pose):
            _require(math.isfinite(v), f"{prefix}.initial_pose[{i}]", v, "must be finite")
        for i, v in enumerate(self.start):
            _require(math.isfinite(v), f"{prefix}.start[{i}]", v, "must be finite")


# -------------------------------------------------------------------------------------- controllers
@dataclass(frozen=True)
class Theorem1Params:
    """Predefined-time kinematic law, eqs (16)-(17), Table 2."""

    eps: float = 0.5
    T1: float = 2.0
    T2: float = 2.0
    k1: float = 4.0
    k2: float = 8.0
    b7: float = 0.01
    vc_form: str = "exact"      # exact: v_ref cos(e_theta) + omega_c e_y (needed by (18)); printed: v_ref + omega_ref e_y (D-VC)
    sign_layer: float = 0.0     # boundary layer of sat() replacing sgn(zeta); 0 = sgn as printed in (16) (D-SAT)

    def validate(self, prefix: str) -> None:
        _require(0.0 < self.eps < 1.0, f"{prefix}.eps", self.eps, "must satisfy 0 < eps < 1 (Lemma 1)")
        _positive(self, prefix, "T1", "T2", "k1", "k2")
        _require(self.b7 >= 0.0, f"{prefix}.b7", self.b7, "must be >= 0")
        _choice(self, prefix, "vc_form", ("exact", "printed"))
        _require(self.sign_layer >= 0.0, f"{prefix}.sign_layer", self.sign_layer, "must be >= 0")


@dataclass(frozen=True)
class ClassicalKinematicParams:
    """Kanayama-type law of Groups 1 and 2 (Section 4): v_c = v_r cos e_th + kx e_x,
    omega_c = omega_r + v_r ky e_y + v_r k_theta sin e_th."""

    kx: float = 10.0
    ky: float = 10.0
    ktheta: float = 7.0

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "kx", "ky", "ktheta")


@dataclass(frozen=True)
class PTNFTSMCParams:
    """Theorem 2, eqs (35)-(40), Table 2."""

    eps: float = 0.5
    T3: float = 0.5
    alpha: float = 30.0
    beta: float = 10.0
    p1: float = 5.0 / 3.0      # Table 2 (D-PQ)
    q1: float = 7.0 / 5.0      # Table 2 (D-PQ)
    c4: float = 0.01
    sat_layer: float = 0.05    # Remark 5 boundary layer for sign(S); not given (D-SAT)
    reaching: str = "proof"    # proof: reaching terms inside (beta/q1)|de|^(1-q1)(...) as (43) needs; nonsingular: outside (D-REACH)
    edot_floor: float = 1e-3   # |de_V| floor in |de_V|^(1-q1) for reaching=proof [m/s^2 or rad/s^2] (D-REACH)

    def validate(self, prefix: str) -> None:
        _require(0.0 < self.eps < 1.0, f"{prefix}.eps", self.eps, "must satisfy 0 < eps < 1 (Lemma 1)")
        _positive(self, prefix, "T3", "alpha", "beta", "edot_floor")
        _require(self.p1 > 1.0 and math.isfinite(self.p1), f"{prefix}.p1", self.p1,
                 "must satisfy p1 > 1 (fast term of the surface (35))")
        _require(0.0 < self.q1 < 2.0, f"{prefix}.q1", self.q1,
                 "must satisfy 0 < q1 < 2 (the equivalent control (39) needs |de_V|^(2-q1), nonsingular only for q1 < 2)")
        _require(self.c4 >= 0.0, f"{prefix}.c4", self.c4, "must be >= 0")
        _require(self.sat_layer >= 0.0, f"{prefix}.sat_layer", self.sat_layer, "must be >= 0 (0 = sign)")
        _choice(self, prefix, "reaching", ("proof", "nonsingular"))


@dataclass(frozen=True)
class FTNFTSMCParams:
    """Group 1 dynamic law (ref. [36] as printed in Section 4)."""

    lambda1: float = 0.5
    lambda2: float = 0.5
    gamma1: float = 2.5
    gamma2: float = 5.0 / 3.0
    Kp: float = 20.0
    Kd: float = 20.0
    c1: float = 0.5
    c2: float = 1.5

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "lambda1", "lambda2", "Kp", "Kd")
        _require(1.0 < self.gamma2 < 2.0, f"{prefix}.gamma2", self.gamma2,
                 "must satisfy 1 < gamma2 < 2 (nonsingular, finite time on S = 0)")
        _require(self.gamma1 > self.gamma2, f"{prefix}.gamma1", self.gamma1, "must satisfy gamma1 > gamma2")
        _require(0.0 < self.c1 < 1.0, f"{prefix}.c1", self.c1, "must satisfy 0 < c1 < 1 (fixed-time reaching)")
        _require(self.c2 > 1.0, f"{prefix}.c2", self.c2, "must satisfy c2 > 1 (fixed-time reaching)")


@dataclass(frozen=True)
class AITSMCParams:
    """Group 2 dynamic law (ref. [17] as printed in Section 4)."""

    lambda1: float = 4.0
    lambda2: float = 4.0
    m_ratio: float = 5.0 / 7.0   # m1/m2
    alpha: float = 0.55
    beta: float = 4.0
    k: float = 0.05              # k1 = k2
    gamma0: float = 0.0          # initial adaptive gain (not given)
    surface: str = "damped"      # printed: S = de + Int(l1 e + l2 sig(e)^m); damped: S = de + l1 e + l2 Int sig(e)^m (D-AITSMC)
    adaptive_law: str = "leaky"  # leaky: k dg/dt = |S| - g ; integral: dg/dt = |S| / k (D-ADAPT)

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "lambda1", "lambda2", "beta", "k")
        _require(0.0 < self.m_ratio < 1.0, f"{prefix}.m_ratio", self.m_ratio, "must satisfy 0 < m1/m2 < 1")
        _require(0.0 < self.alpha < 1.0, f"{prefix}.alpha", self.alpha, "must satisfy 0 < alpha < 1")
        _require(self.gamma0 >= 0.0, f"{prefix}.gamma0", self.gamma0, "must be >= 0")
        _choice(self, prefix, "surface", ("printed", "damped"))
        _choice(self, prefix, "adaptive_law", ("leaky", "integral"))


KINEMATIC = {"proposed": Theorem1Params, "group1": ClassicalKinematicParams, "group2": ClassicalKinematicParams}
DYNAMIC = {"proposed": PTNFTSMCParams, "group1": FTNFTSMCParams, "group2": AITSMCParams}
STRATEGY_ID = {"proposed": 0, "group1": 1, "group2": 2}


@dataclass(frozen=True)
class ControllerParams:
    name: str
    kinematic: Any
    dynamic: Any


# ----------------------------------------------------------------------------------- observer etc.
@dataclass(frozen=True)
class ObserverParams:
    """NESO (24)-(25) with bandwidth gains (Remark 3)."""

    omega0: float = 150.0     # bandwidth [rad/s]
    fal_alpha: float = 0.5    # exponent of fal (Remark 3: "typically 0.5")
    fal_sigma: float = 1.0    # linear interval; not given. 1 makes (27) exact for |x1~| <= 1 (D-FAL)

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "omega0", "fal_sigma")
        _require(0.0 < self.fal_alpha <= 1.0, f"{prefix}.fal_alpha", self.fal_alpha, "must satisfy 0 < fal_alpha <= 1")


@dataclass(frozen=True)
class DisturbanceParams:
    """f_i ~ N(mean, variance) on [t1, t2] (fractions of the run), held for ``sample_time`` (D-DIST)."""

    enabled: bool = True
    entry: str = "lumped"      # force: F = f [N, N m]; wheel_torque: F = (f1 / r, R f2 / r) as F_m of (7); lumped: F_m = f
    mean: float = 5.0
    variance: float = 0.1
    sample_time: float = 0.1   # zero-order hold [s] (Simulink Random Number block default)
    t1: float = 0.4            # window start, fraction of the run duration
    t2: float = 0.6            # window end, fraction of the run duration

    def validate(self, prefix: str) -> None:
        _choice(self, prefix, "entry", ("force", "wheel_torque", "lumped"))
        _require(math.isfinite(self.mean), f"{prefix}.mean", self.mean, "must be finite")
        _require(math.isfinite(self.variance) and self.variance >= 0, f"{prefix}.variance", self.variance, "must be >= 0")
        _positive(self, prefix, "sample_time")
        _require(0.0 <= self.t1 <= 1.0, f"{prefix}.t1", self.t1, "must satisfy 0 <= t1 <= 1 (fraction of the run)")
        _require(self.t1 <= self.t2 <= 1.0, f"{prefix}.t2", self.t2, f"must satisfy t1 ({self.t1}) <= t2 <= 1")


@dataclass(frozen=True)
class CommandFilterParams:
    """Second-order command filter that supplies V_c and its two derivatives (D-VCDOT)."""

    omega: float = 200.0       # natural frequency [rad/s], critically damped

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "omega")


@dataclass(frozen=True)
class SimParams:
    step: float = 1e-3          # fixed RK4 step [s]; chosen by the convergence study (D-STEP)
    laps: float = 1.0           # run duration in laps of the reference (D-TSIM)
    record_dt: float = 0.01     # output sample period of the recorded signals [s]
    u_max: float = math.inf     # armature-voltage limit [V]; the paper has none
    divergence_limit: float = 1e6  # |state| above this stops the run as diverged

    def validate(self, prefix: str) -> None:
        _positive(self, prefix, "step", "laps", "record_dt", "divergence_limit")
        _require(self.step <= 0.01, f"{prefix}.step", self.step, "must satisfy 0 < step <= 0.01 s")
        _require(self.u_max > 0, f"{prefix}.u_max", self.u_max, "must be > 0 (use .inf for no limit)")
        ratio = self.record_dt / self.step
        _require(abs(ratio - round(ratio)) < 1e-6 and ratio >= 1, f"{prefix}.record_dt", self.record_dt,
                 f"must be a whole multiple (>= 1) of sim.step = {self.step}")


# ------------------------------------------------------------------------------------------ the run
class Kernel(NamedTuple):
    """Flat numeric view of RunParams for the compiled loop (see simulation.py)."""

    # plant model (controllers, NESO) and the true inertias of the simulated physics
    R: float; r: float; R_m: float; L_m: float; I: float; m: float; N: float; k_e: float; k_tau: float
    m_true: float; I_true: float
    # strategy
    strategy: int; neso_on: float
    # trajectory
    traj: int; rate: float; radius: float; center_y: float; amp_x: float; amp_y: float
    side: float; speed: float; start_x: float; start_y: float
    # Theorem 1
    eps1: float; b1: float; b2: float; b3: float; b4: float; b5: float; b6: float; b7: float
    k1: float; k2: float; vc_exact: float; zeta_layer: float
    # classical kinematic law
    kx: float; ky: float; ktheta: float
    # PTNFTSMC
    eps3: float; c1: float; c2: float; c3: float; c4: float; alpha: float; beta: float
    p1: float; q1: float; s_layer: float; reach_proof: float; edot_floor: float
    # FTNFTSMC
    f_l1: float; f_l2: float; f_g1: float; f_g2: float; f_Kp: float; f_Kd: float; f_c1: float; f_c2: float
    # AITSMC
    a_l1: float; a_l2: float; a_m: float; a_alpha: float; a_beta: float; a_k: float
    a_damped: float; a_leaky: float
    # NESO
    kappa1: float; kappa2: float; kappa3: float; fal_alpha: float; fal_sigma: float
    # command filter, limits
    wf: float; u_max: float; div_limit: float
    # disturbance entry: 0 force, 1 wheel torque, 2 lumped
    dist_entry: int; dist_Ts: float


TRAJ_ID = {"circle": 0, "eight": 1, "square": 2}
ENTRY_ID = {"force": 0, "wheel_torque": 1, "lumped": 2}


@dataclass(frozen=True)
class RunParams:
    plant: PlantParams = field(default_factory=PlantParams)
    mismatch: MismatchParams = field(default_factory=MismatchParams)
    trajectory: TrajectoryParams = field(default_factory=TrajectoryParams)
    controller: ControllerParams = field(
        default_factory=lambda: ControllerParams("proposed", Theorem1Params(), PTNFTSMCParams()))
    observer: ObserverParams = field(default_factory=ObserverParams)
    disturbance: DisturbanceParams = field(default_factory=DisturbanceParams)
    command_filter: CommandFilterParams = field(default_factory=CommandFilterParams)
    sim: SimParams = field(default_factory=SimParams)
    speed: float = 0.5
    neso: bool = True
    seed: int = 0

    # ------------------------------------------------------------------ construction and checks
    @classmethod
    def from_cfg(cls, cfg: Mapping[str, Any]) -> "RunParams":
        """Validated parameters from a resolved config mapping (OmegaConf containers are converted)."""
        try:
            from omegaconf import DictConfig, OmegaConf

            if isinstance(cfg, DictConfig):
                cfg = OmegaConf.to_container(cfg, resolve=True)
        except ImportError:  # pragma: no cover - omegaconf is a dependency
            pass
        cfg = {k: v for k, v in cfg.items()
               if k not in ("hydra", "out_dir", "run_name", "experiment_runs", "speed_level", "study")}
        ctrl = cfg.get("controller", {})
        if not isinstance(ctrl, Mapping):
            raise ConfigError(f"config key 'controller' must be a mapping, got {ctrl!r}")
        name = ctrl.get("name")
        _require(name in STRATEGY_ID, "controller.name", name, f"must be one of {', '.join(STRATEGY_ID)}")
        extra = sorted(set(ctrl) - {"name", "kinematic", "dynamic"})
        if extra:
            raise ConfigError(f"unknown config key 'controller.{extra[0]}'; allowed: name, kinematic, dynamic")
        controller = ControllerParams(
            name,
            _build(KINEMATIC[name], ctrl.get("kinematic", {}), "controller.kinematic"),
            _build(DYNAMIC[name], ctrl.get("dynamic", {}), "controller.dynamic"),
        )
        top = {k: v for k, v in cfg.items() if k != "controller"}
        known = {f.name for f in fields(cls)} - {"controller"}
        unknown = sorted(set(top) - known)
        if unknown:
            raise ConfigError(f"unknown config key '{unknown[0]}'; allowed top-level keys: {', '.join(sorted(known | {'controller'}))}")
        sub = {}
        for f in fields(cls):
            if f.name in top and f.name not in ("speed", "neso", "seed"):
                sub[f.name] = _build(type(f.default_factory()), top[f.name], f.name)  # type: ignore[misc]
        speed = top.get("speed", 0.5)
        _require(isinstance(speed, (int, float)) and not isinstance(speed, bool) and math.isfinite(speed)
                 and 0 < speed <= 5.0, "speed", speed, "must satisfy 0 < speed <= 5 m/s")
        neso = top.get("neso", True)
        _require(isinstance(neso, bool), "neso", neso, "must be true or false")
        seed = top.get("seed", 0)
        _require(isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0, "seed", seed,
                 "must be an integer >= 0")
        out = cls(controller=controller, speed=float(speed), neso=neso, seed=seed, **sub)
        out.validate()
        return out

    def validate(self) -> None:
        """Cross-field checks (the per-block checks ran in _build)."""
        ts, h = self.disturbance.sample_time, self.sim.step
        _require(abs(ts / h - round(ts / h)) < 1e-6, "disturbance.sample_time", ts,
                 f"must be a whole multiple of sim.step = {h} (the held noise must switch on step boundaries)")
        # RK4 is stable for |lambda h| < 2.78; keep the fastest designed mode (command filter or NESO) well inside.
        fastest = max(self.command_filter.omega, 3.0 * self.observer.omega0 / self.observer.fal_sigma ** (1 - self.observer.fal_alpha))
        _require(fastest * h < 1.0, "sim.step", h,
                 f"must be < {1.0 / fastest:.3g} s for the command filter / NESO bandwidth ({fastest:.3g} rad/s)")
        # The laws cancel the electrical pole -R_m/L_m exactly only while u is unclipped and the model's m, I
        # are the robot's: a voltage limit exposes the whole pole, a mass error the fraction |1 - 1/factor|.
        pole = self.plant.R_m / self.plant.L_m
        exposed = max(abs(1 - 1 / self.mismatch.m_factor), abs(1 - 1 / self.mismatch.I_factor),
                      1.0 if math.isfinite(self.sim.u_max) else 0.0)
        if exposed > 0:
            _require(exposed * pole * h < 2.0, "sim.step", h,
                     f"must be < {2.0 / (exposed * pole):.3g} s: with sim.u_max or mismatch set, the electrical pole "
                     f"{exposed * pole:.4g} 1/s is no longer cancelled and RK4 needs |lambda h| < 2")

    def as_dict(self) -> dict:
        """Plain-dict form of the resolved parameters (YAML keys), plus the derived run quantities."""
        d = dataclasses.asdict(self)
        d["derived"] = {"duration": self.duration, "lap_time": self.lap_time, "rate": self.rate}
        return d

    # ------------------------------------------------------------------ derived quantities
    @property
    def eight_rate(self) -> float:
        """a [1/s] of the figure-eight such that its lap-mean (or peak) speed equals ``speed``."""
        t = self.trajectory
        return self.speed / eight_speed_per_rate(t.amp_x, t.amp_y, t.eight_speed)

    @property
    def rate(self) -> float:
        """Angular rate [1/s] of the reference parameter (circle w, eight a; square: 0)."""
        t = self.trajectory
        if t.name == "circle":
            return self.speed / t.radius
        if t.name == "eight":
            return self.eight_rate
        return 0.0

    @property
    def lap_time(self) -> float:
        """Duration of one lap of the reference [s]."""
        t = self.trajectory
        if t.name == "square":
            return 4.0 * t.side / self.speed
        return 2.0 * math.pi / self.rate

    @property
    def duration(self) -> float:
        """Simulated time T_sim [s], a whole number of steps."""
        n = round(self.sim.laps * self.lap_time / self.sim.step)
        return n * self.sim.step

    def kernel(self) -> Kernel:
        p, t, c = self.plant, self.trajectory, self.controller
        kin, dyn = c.kinematic, c.dynamic
        k = dict(
            R=p.R, r=p.r, R_m=p.R_m, L_m=p.L_m, I=p.I, m=p.m, N=p.N, k_e=p.k_e, k_tau=p.k_tau,
            m_true=p.m * self.mismatch.m_factor, I_true=p.I * self.mismatch.I_factor,
            strategy=STRATEGY_ID[c.name], neso_on=1.0 if self.neso else 0.0,
            traj=TRAJ_ID[t.name], rate=self.rate, radius=t.radius, center_y=t.center_y, amp_x=t.amp_x,
            amp_y=t.amp_y, side=t.side, speed=self.speed, start_x=t.start[0], start_y=t.start[1],
            eps1=0.5, b1=0, b2=0, b3=0, b4=0, b5=0, b6=0, b7=0, k1=0, k2=0, vc_exact=1.0, zeta_layer=0.0,
            kx=0, ky=0, ktheta=0,
            eps3=0.5, c1=0, c2=0, c3=0, c4=0, alpha=1, beta=1, p1=2, q1=1.5, s_layer=0, reach_proof=0,
            edot_floor=1e-3,
            f_l1=1, f_l2=1, f_g1=2, f_g2=1.5, f_Kp=0, f_Kd=0, f_c1=0.5, f_c2=1.5,
            a_l1=0, a_l2=0, a_m=0.5, a_alpha=0.5, a_beta=0, a_k=1, a_damped=0, a_leaky=1,
            fal_alpha=self.observer.fal_alpha, fal_sigma=self.observer.fal_sigma,
            kappa1=3 * self.observer.omega0, kappa2=3 * self.observer.omega0 ** 2, kappa3=self.observer.omega0 ** 3,
            wf=self.command_filter.omega, u_max=self.sim.u_max, div_limit=self.sim.divergence_limit,
            dist_entry=ENTRY_ID[self.disturbance.entry], dist_Ts=self.disturbance.sample_time,
        )
        if isinstance(kin, Theorem1Params):
            b1, b2, b3 = predefined_time_gains(kin.eps, kin.T1)
            b4, b5, b6 = predefined_time_gains(kin.eps, kin.T2)
            k.update(eps1=kin.eps, b1=b1, b2=b2, b3=b3, b4=b4, b5=b5, b6=b6, b7=kin.b7, k1=kin.k1, k2=kin.k2,
                     vc_exact=1.0 if kin.vc_form == "exact" else 0.0, zeta_layer=kin.sign_layer)
        else:
            k.update(kx=kin.kx, ky=kin.ky, ktheta=kin.ktheta)
        if isinstance(dyn, PTNFTSMCParams):
            c1, c2, c3 = predefined_time_gains(dyn.eps, dyn.T3)
            k.update(eps3=dyn.eps, c1=c1, c2=c2, c3=c3, c4=dyn.c4, alpha=dyn.alpha, beta=dyn.beta, p1=dyn.p1,
                     q1=dyn.q1, s_layer=dyn.sat_layer, reach_proof=1.0 if dyn.reaching == "proof" else 0.0,
                     edot_floor=dyn.edot_floor)
        elif isinstance(dyn, FTNFTSMCParams):
            k.update(f_l1=dyn.lambda1, f_l2=dyn.lambda2, f_g1=dyn.gamma1, f_g2=dyn.gamma2, f_Kp=dyn.Kp,
                     f_Kd=dyn.Kd, f_c1=dyn.c1, f_c2=dyn.c2)
        else:
            k.update(a_l1=dyn.lambda1, a_l2=dyn.lambda2, a_m=dyn.m_ratio, a_alpha=dyn.alpha, a_beta=dyn.beta,
                     a_k=dyn.k, a_damped=1.0 if dyn.surface == "damped" else 0.0,
                     a_leaky=1.0 if dyn.adaptive_law == "leaky" else 0.0)
        ints = {"strategy", "traj", "dist_entry"}
        return Kernel(**{n: (int(v) if n in ints else float(v)) for n, v in k.items()})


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
