"""The run's parameters: the blocks that belong to no single law or model object (the model mismatch,
the integrator, the digital implementation), the controller (a strategy's pair of law blocks), and
``RunParams``, which holds every block, checks the cross-block rules and hands the numeric view to the
compiled loop (``RunParams.kernel()``).

Each block is a frozen dataclass whose field names are the YAML keys and whose fields state their range
once (schema.py); the blocks of the paper's objects live beside the equations they parameterise
(model/plant.py, model/kinematic.py, ...).  Every choice the paper leaves open is a field with a default in
``conf/`` and an entry in REPORT.md's deviations list; the ``D-...`` tags in the comments point to those
entries.
"""

from __future__ import annotations

import dataclasses
import math
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..layout import controllers
from ..model.command_filter import CommandFilterParams
from ..model.disturbance import DisturbanceParams
from ..model.kinematic import ClassicalKinematicParams, Theorem1Params
from ..model.metrics import RMSParams
from ..model.observer import ObserverParams
from ..model.paths import PATHS
from ..model.paths import code as path_code
from ..model.paths.circle import CircleParams
from ..model.plant import PlantParams
from ..model.ptnftsmc_dt import PTNFTSMCDTParams
from ..model.ptnftsmc_sp import PTNFTSMCSPParams
from ..model.sliding_mode import AITSMCParams, FTNFTSMCParams, PTNFTSMCParams
from ..model.state import OUT_NAMES, STATE_NAMES
from ..schema import ConfigError, block, build, built, code, kernel_block, kernel_type, param, require, to_dict
from .sim_params import DigitalParams, SimParams

__all__ = ["ConfigError", "RunParams"]


@dataclass(frozen=True)
class MismatchParams:
    """The true robot against the controllers' model (beyond the paper): m_true = m * m_factor, I likewise.

    ``plant`` is the model every controller and the NESO use; the simulated physics uses the scaled
    values, so the difference enters the lumped disturbance F_m seen by the reduced model.
    """

    m_factor: float = param(1.0, ge=0.1, le=10.0, symbol="factor", label="$m_{true}/m$")
    I_factor: float = param(1.0, ge=0.1, le=10.0, symbol="factor", label="$I_{true}/I$")


RECORD_LIMIT = 2e9  # [bytes] of recorded signals one run may allocate


def _resolve(cfg) -> dict:
    """A DictConfig resolved to plain containers; an interpolation that fails names its key.  speed_level
    (an index into trajectory.speeds) is checked first, so its message says what it must be."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    if "speed_level" in cfg and "trajectory" in cfg and "speeds" in cfg.trajectory:
        lvl = OmegaConf.select(cfg, "speed_level", throw_on_missing=False, throw_on_resolution_failure=False)
        n = len(cfg.trajectory.speeds)
        require(n > 0, "trajectory.speeds", [], "must list at least one speed [m/s]")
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
        why = str(exc).splitlines()[0]
        if "HydraConfig was not set" in why or "Interpolation key 'hydra." in why:
            why += (
                " (a run's value reads Hydra's job context as ${hydra:job.num}, and only in a run or sweep of "
                "`python -m replication simulate`)"
            )
        raise ConfigError(f"config key '{key}' could not be resolved: {why}") from None


# -------------------------------------------------------------------------------------- controllers
# The laws, by kind; a law's position is its code in p.run.kinematic / p.run.dynamic, its name (its block's
# ``law`` field) is what conf/controller/<name>.yaml selects.  A new law: its block and function beside the
# others (model/), its class here and its branch in engine/closed_loop.control().
KINEMATIC_LAWS = (Theorem1Params, ClassicalKinematicParams)
DYNAMIC_LAWS = (PTNFTSMCParams, FTNFTSMCParams, AITSMCParams, PTNFTSMCSPParams, PTNFTSMCDTParams)
# the laws designed on the singularly perturbed model (model/singular_perturbation.py): they act on dV/dt, not
# on d2V/dt2, so they cancel no electrical pole
FIRST_ORDER_LAWS = (PTNFTSMCSPParams, PTNFTSMCDTParams)
LAWS = {cls.law: cls for cls in KINEMATIC_LAWS + DYNAMIC_LAWS}
# the keys of conf/controller/<name>.yaml that are for the figures, not the simulation
PRESENTATION = ("label", "style")


@dataclass(frozen=True)
class ControllerParams:
    """A controller (conf/controller/<name>.yaml): its name, its kinematic law block and its dynamic law
    block, each selected by its ``law`` key."""

    name: str = "proposed"
    kinematic: Any = dataclasses.field(default_factory=Theorem1Params)
    dynamic: Any = dataclasses.field(default_factory=PTNFTSMCParams)

    @classmethod
    def from_cfg(cls, data: Mapping[str, Any], prefix: str = "controller") -> "ControllerParams":
        if not isinstance(data, Mapping):
            raise ConfigError(f"config key '{prefix}' must be a mapping, got {data!r}")
        names = controllers()
        name = data.get("name")
        require(name in names, f"{prefix}.name", name, f"must be one of {', '.join(names)} (conf/controller/)")
        extra = sorted(set(data) - {"name", "kinematic", "dynamic", *PRESENTATION})
        if extra:
            raise ConfigError(f"unknown config key '{prefix}.{extra[0]}'; allowed: name, kinematic, dynamic")
        blocks = []
        for kind, laws in (("kinematic", KINEMATIC_LAWS), ("dynamic", DYNAMIC_LAWS)):
            block_cfg = data.get(kind, {})
            if not isinstance(block_cfg, Mapping):
                raise ConfigError(f"config key '{prefix}.{kind}' must be a mapping, got {block_cfg!r}")
            block_cfg = dict(block_cfg)
            allowed = [c.law for c in laws]
            law = block_cfg.pop("law", None)
            require(law in allowed, f"{prefix}.{kind}.law", law, f"must be one of {', '.join(allowed)}")
            blocks.append(build(LAWS[law], block_cfg, f"{prefix}.{kind}"))
        return cls(name, *blocks)

    def law(self, name: str):
        """The block of law ``name`` (LAWS): this controller's own, or the default block if inactive."""
        for b in (self.kinematic, self.dynamic):
            if type(b) is LAWS[name]:
                return b
        return LAWS[name]()


def trajectory_from_cfg(data: Mapping[str, Any], prefix: str = "trajectory"):
    """The path block of conf/trajectory/<name>.yaml: the registered path ``name``'s parameter class, built
    from the keys besides ``label`` and ``speeds`` (the speed levels, used by composition only)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"config key '{prefix}' must be a mapping, got {data!r}")
    name = data.get("name")
    require(name in PATHS, f"{prefix}.name", name, f"must be one of {', '.join(PATHS)}")
    levels = data.get("speeds", [])
    require(isinstance(levels, (list, tuple)), f"{prefix}.speeds", levels, "must be a list of speeds [m/s]")
    for i, v in enumerate(levels):
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0
        require(ok, f"{prefix}.speeds[{i}]", v, "must be a number > 0 (a speed level [m/s])")
    return build(PATHS[name][0], {k: v for k, v in data.items() if k not in ("label", "speeds")}, prefix)


# ------------------------------------------------------------------------------------------ the run
@dataclass(frozen=True)
class RunParams:
    """Every parameter of one run, validated: one frozen block per conf/ group (``plant``, ``trajectory``,
    ``controller``, ``observer``, ``disturbance``, ``sim``, ...), each a dataclass whose fields are that
    group's YAML keys, with their units and ranges.  Vary one with ``dataclasses.replace``; build one from a
    composed configuration with ``RunParams.from_cfg`` or, without Hydra, ``replication.parameters(...)``.
    """

    plant: PlantParams = block(PlantParams)
    mismatch: MismatchParams = block(MismatchParams)
    trajectory: Any = built(CircleParams, trajectory_from_cfg)  # a registered path's block, chosen by name
    controller: ControllerParams = built(ControllerParams, ControllerParams.from_cfg)
    observer: ObserverParams = block(ObserverParams)
    disturbance: DisturbanceParams = block(DisturbanceParams)
    command_filter: CommandFilterParams = block(CommandFilterParams)
    sim: SimParams = block(SimParams)
    rms: RMSParams = block(RMSParams)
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
        return build(cls, {k: v for k, v in cfg.items() if k not in cls.NOT_PARAMS}, "")

    def check(self, prefix: str = "") -> None:
        """Cross-block checks (run by build after each block checked itself)."""
        h = self.sim.step
        n_steps = round(self.duration / h)
        if n_steps < round(self.sim.record_dt / h):  # the keys that make the run's length: each is named
            sim, lap, T = self.sim, self.lap_time, self.duration
            length, run = (
                (f"'sim.stop_time' = {sim.stop_time!r}", f"a run of {T:.4g} s (one lap of this path is {lap:.4g} s)")
                if sim.stop_time > 0
                else (
                    f"'sim.laps' = {sim.laps!r}",
                    f"{sim.laps:g} laps of {lap:.4g} s (the lap of this path: trajectory.* and speed) are {T:.4g} s",
                )
            )
            raise ConfigError(
                f"config keys {length} and 'sim.record_dt' = {sim.record_dt!r} are not allowed together: {run}, and "
                "a run must give at least one record_dt of simulated time: a smaller sim.record_dt, a longer run "
                "(more sim.laps) or a longer lap"
            )
        require(
            self.rms.start + self.sim.record_dt <= self.duration,
            "rms.start",
            self.rms.start,
            f"must leave at least one record_dt of the run (T_sim = {self.duration:.4g} s) to take the RMS over",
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
        # (The exponential integrator runs a sampled controller, whose filter and NESO advance at the samples.)
        dg = self.digital
        exact = self.sim.integrator == "exponential"  # the electrical and driver poles integrated exactly
        o = self.observer
        fastest = max(self.command_filter.omega, o.kappa1 / o.fal_sigma ** (1 - o.fal_alpha))
        require(
            fastest * h < 1.0 or exact,
            "sim.step",
            h,
            f"must be < {1.0 / fastest:.3g} s for the command filter / NESO bandwidth ({fastest:.3g} rad/s)",
        )
        require(
            dg.sampled or not exact,
            "sim.integrator",
            self.sim.integrator,
            "exponential needs a sampled controller (digital.sample_time > 0: the voltages held between the "
            "samples); a continuous controller cancels the electrical pole in every RK4 stage: use rk4",
        )
        if dg.sampled:
            ratio = dg.sample_time / h
            require(
                abs(ratio - round(ratio)) < 1e-6 and ratio >= 1,
                "digital.sample_time",
                dg.sample_time,
                f"must be a whole multiple (>= 1) of sim.step = {h} (the plant is integrated between samples)",
            )
        if dg.actuator_lag > 0 and not exact:
            require(
                h < dg.actuator_lag,
                "digital.actuator_lag",
                dg.actuator_lag,
                f"must exceed sim.step = {h} (RK4 on the driver's pole 1/lag)",
            )
        # D-REACH, reaching = proof with q1 > 1: near de = 0 the law is w = G (de gain + Rch) with G = (beta/q1)
        # floor^(1-q1), a mode d(de)/dt = -G de of rate >= G; RK4 needs |lambda h| < 2.78, keep G h < 1 (not for
        # the exponential integrator: its sampled controller evaluates the law at the samples only).
        d = self.controller.dynamic
        if isinstance(d, PTNFTSMCParams) and d.reaching == "proof" and d.q1 > 1 and not exact:
            G = d.beta / d.q1 * d.edot_floor_power
            require(
                G * h < 1.0,
                "controller.dynamic.edot_floor",
                d.edot_floor,
                f"gives the reaching gain (beta/q1) floor^(1-q1) = {G:.4g} 1/s near de = 0, too fast for "
                f"sim.step = {h} (needs gain * step < 1): a larger floor, or sim.step < {1.0 / G:.3g} s",
            )
        require(
            dg.sampled or not isinstance(d, PTNFTSMCDTParams),
            "controller.dynamic.law",
            d.law,
            "is a discrete-time law designed at the sample period: it needs digital.sample_time > 0",
        )
        # The laws cancel the electrical pole -R_m/L_m exactly only while u is unclipped, acts continuously and
        # the model's m, I are the robot's: a voltage limit or a sampled controller (voltages held between the
        # samples) exposes the whole pole, a mass error the fraction |1 - 1/factor|; the first-order laws never
        # cancel it.
        pole = self.plant.R_m / self.plant.L_m
        exposed = max(
            abs(1 - 1 / self.mismatch.m_factor),
            abs(1 - 1 / self.mismatch.I_factor),
            1.0 if math.isfinite(self.sim.u_max) or dg.sampled else 0.0,  # held voltages: the whole pole
            1.0 if isinstance(d, FIRST_ORDER_LAWS) else 0.0,
        )
        if exposed > 0 and not exact:
            require(
                exposed * pole * h < 2.0,
                "sim.step",
                h,
                f"must be < {2.0 / (exposed * pole):.3g} s: with sim.u_max, mismatch, a sampled controller or a "
                f"first-order law, the electrical pole {exposed * pole:.4g} 1/s is not cancelled and RK4 needs "
                "|lambda h| < 2 (a sampled controller: sim.integrator=exponential integrates it exactly)",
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
        T = self.sim.stop_time if self.sim.stop_time > 0 else self.sim.laps * self.lap_time
        n = round(T / self.sim.step)
        return n * self.sim.step

    def kernel(self):
        """The numeric view the compiled loop reads: one NamedTuple per block, every law and every
        registered path among them (the inactive ones at their defaults, so every run shares one kernel
        type and one compilation), and the run block with the codes of the active laws and path."""
        blocks = {n: kernel_block(getattr(self, n)) for n in BLOCKS}
        blocks.update({n: kernel_block(self.controller.law(n)) for n in LAWS})
        tr = self.trajectory
        blocks.update({n: kernel_block(tr if type(tr) is cls else cls()) for n, (cls, _) in PATHS.items()})
        run = RunKernel(
            kinematic=KINEMATIC_LAWS.index(type(self.controller.kinematic)),
            dynamic=DYNAMIC_LAWS.index(type(self.controller.dynamic)),
            path=path_code(tr.name),
            neso=self.neso,
            speed=self.speed,
            rate=self.rate,
            m_true=self.plant.m * self.mismatch.m_factor,
            I_true=self.plant.I * self.mismatch.I_factor,
        )
        return Kernel(**blocks, run=run)


# The kernel's types, generated from the dataclasses above (module attributes, so numba's cache can pickle them).
BLOCKS = tuple(f.name for f in dataclasses.fields(RunParams) if f.metadata.get("block"))
for _cls in [type(f.default_factory()) for f in dataclasses.fields(RunParams) if f.metadata.get("block")]:
    kernel_type(_cls, globals())
for _cls in [*LAWS.values(), *(c for c, _ in PATHS.values())]:
    kernel_type(_cls, globals())
# run-level quantities: the codes of the kinematic law, the dynamic law and the path, NESO feedforward,
# speed [m/s], reference rate [1/s], the true mass [kg] and inertia [kg m^2] of the simulated robot (plant
# model x mismatch factor)
RunKernel = namedtuple("RunKernel", "kinematic dynamic path neso speed rate m_true I_true")
Kernel = namedtuple("Kernel", [*BLOCKS, *LAWS, *PATHS, "run"])
del _cls

# integer codes of the choices the loop branches on (compile-time constants in numba)
THEOREM1, CLASSICAL = (KINEMATIC_LAWS.index(c) for c in (Theorem1Params, ClassicalKinematicParams))
PTNFTSMC, FTNFTSMC, AITSMC, PTNFTSMC_SP, PTNFTSMC_DT = (
    DYNAMIC_LAWS.index(c) for c in (PTNFTSMCParams, FTNFTSMCParams, AITSMCParams, PTNFTSMCSPParams, PTNFTSMCDTParams)
)
DVDT_MEASURED, DVDT_NESO, DVDT_DIFFERENCE = (
    code(DigitalParams, "dvdt_source", s) for s in ("measured", "neso", "difference")
)
