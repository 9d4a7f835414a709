"""The package from Python, with no Hydra at the call site: the validated parameters of a run, and the run.

    >>> import replication
    >>> res = replication.simulate(trajectory="eight", controller="proposed", speed_level=1, neso=True)
    >>> res.metrics["RMS_xy"], res.to_pandas()["e_x"]

A run is composed as ``python -m replication simulate`` composes it (conf/config.yaml, the chosen config
groups, the dataclass defaults); the values are then set typed on the composed configuration (no
override text is written or parsed), and validated into ``RunParams`` before anything is simulated.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the annotation only: the module is imported on first use
    from .engine.result import SimResult

__all__ = ["parameters", "simulate"]


@cache
def _default_groups() -> frozenset[str]:
    """The config groups conf/config.yaml's defaults list selects (set as ``group=option``; any other group
    of conf/ is added as ``+group=option``)."""
    import yaml

    from .layout import CONF_DIR

    defaults = yaml.safe_load((CONF_DIR / "config.yaml").read_text())["defaults"]
    return frozenset(k for d in defaults if isinstance(d, dict) for k in d if not k.startswith("override "))


def _groups() -> list[str]:
    from .layout import CONF_DIR

    return sorted(p.name for p in CONF_DIR.iterdir() if p.is_dir() and p.name not in ("hydra", "study", "experiment"))


def _compose(groups: dict[str, str], values: dict[str, Any]):
    """The composed configuration of the chosen config-group options, with ``values`` set on it."""
    from omegaconf import OmegaConf

    from .layout import options
    from .running.compose import compose_all
    from .running.errors import CONFIG_ERRORS, one_line
    from .schema import ConfigError

    lines = []
    for group, option in groups.items():
        if option not in options(group):
            raise ConfigError(f"no {group} {option!r}: the options are {', '.join(options(group))} (conf/{group}/)")
        lines.append(f"{'' if group in _default_groups() else '+'}{group}={option}")
    try:
        cfg = compose_all([lines])[0]
    except CONFIG_ERRORS as exc:
        raise ConfigError(one_line(exc)) from None
    for key, value in values.items():  # unknown keys are added here and named by the validation
        OmegaConf.update(cfg, key, value, merge=True, force_add=True)
    return cfg


def _split(trajectory: str, controller: str, reading: str, overrides: dict[str, Any]):
    """(config groups, values): an override naming a config group with a str value chooses its option;
    ``a__b=v`` is the key ``a.b``."""
    groups = {"trajectory": trajectory, "controller": controller, "reading": reading}
    values = {}
    for key, value in overrides.items():
        key = key.replace("__", ".")
        if key in _groups() and isinstance(value, str):
            groups[key] = value
        else:
            values[key] = value
    return groups, values


def parameters(trajectory: str = "circle", controller: str = "proposed", reading: str = "default", **overrides):
    """The validated parameters of one run, without simulating it.

    Parameters
    ----------
    trajectory, controller, reading, **overrides
        As for ``simulate``.

    Returns
    -------
    RunParams
        Frozen dataclasses, one block per YAML block (``p.sim.step`` [s], ``p.controller.kinematic``, ...);
        ``dataclasses.replace`` varies them, ``replication.engine.simulation.run_params`` runs them.

    Raises
    ------
    ConfigError
        As for ``simulate``.
    """
    from .engine.params import RunParams

    return RunParams.from_cfg(_compose(*_split(trajectory, controller, reading, overrides)))


def simulate(
    trajectory: str = "circle", controller: str = "proposed", reading: str = "default", **overrides
) -> SimResult:
    """Simulate one closed-loop run of the paper's Section 4 (or of any path and controller of conf/).

    Parameters
    ----------
    trajectory : str
        A path of conf/trajectory/: ``"circle"`` (Section 4.1), ``"eight"`` (4.2), ``"square"`` (4.3).
    controller : str
        A controller of conf/controller/: ``"proposed"`` (PTNFTSMC), ``"group1"`` (FTNFTSMC), ``"group2"``
        (AITSMC), or any other file there (``python -m replication simulate --help`` lists them all).
    reading : str
        How the paper's open choices are read, conf/reading/: ``"default"``, ``"literal"`` (everything as
        printed), ``"best_fit"`` (the reading search's best agreement with Tables 3-8; ``make readings``),
        ``"digital_1khz"`` (a 1 kHz controller with the Qbot 2's sensing).
    **overrides
        Any other key of the run's configuration, typed: a top-level key (``speed_level=0`` for the path's
        first speed, ``speed=0.75`` [m/s], ``neso=False``, ``seed=3``); a block as a dict, merged into it
        (``sim={"laps": 0.5, "step": 5e-4}``); a nested key as ``a__b__c`` or ``**{"a.b.c": v}``
        (``controller__kinematic__T1=0.5`` [s]); another config group by option name (``sensing="qbot2"``).
        ``python -m replication simulate --help`` lists every key with its default, unit and range.

    Returns
    -------
    SimResult
        The recorded signals (``res["e_x"]``, ``res.to_pandas()`` indexed by t [s]), the metrics
        (``RMS_xy`` [m], ``RMS_theta`` [rad], ``T_sim`` [s], ``steps``) and the resolved configuration;
        ``res.save(path)`` writes the result file the command line writes.

    Raises
    ------
    ConfigError
        An option, key or value that is not allowed, before any simulation (the message names it and what
        is allowed).
    SimulationDiverged
        The run left ``sim.divergence_limit`` (the message gives the time and the state).

    Notes
    -----
    The first run of a source tree compiles the closed loop (about half a minute, said on stderr); later ones,
    in any process, load it from the cache folder (replication/jit.py).

    Examples
    --------
    >>> res = simulate(trajectory="square", controller="group2", speed_level=0, neso=False)
    >>> round(res.metrics["T_sim"], 3) == round(res.params.duration, 3)
    True
    """
    from .engine.result import run_name
    from .engine.simulation import run_params
    from .running.batch import compile_first

    p = parameters(trajectory, controller, reading, **overrides)
    compile_first(p)
    return run_params(p, label=run_name(p.trajectory.name, p.controller.name, p.speed, p.neso))
