"""Hydra composition: the config folder, the resolvers the YAML uses, the job lists of experiments and
studies (what ``python -m replication simulate -m +experiment=<name>`` would launch), and a fast compose.

Resolvers and the parameters' defaults (registered when this module is imported, which every entry point
that composes does, the Hydra launchers' worker processes included; register_defaults):
    ${pick:list,index}   element ``index`` of ``list`` (a path's speed by speed_level 0, 1, 2)
    ${plus:a,b}          a + b (a study's disturbance window end from its start)
    ${short:name}        a job folder's name, shortened to its start and a hash when too long (short_name)
    ${parameters_help:}  the parameter table of ``--help`` (params.help_text)
    ${strategies:}       the paper's strategies, "group2,group1,proposed" (paper.STRATEGIES): a study that
                         compares the paper's design sweeps ``controller: ${strategies:}``, so a controller
                         added to conf/controller/ (the deployed variants) does not enter it

Fast compose.  A Hydra compose costs about 0.1 s, almost all of it in building the defaults list and
merging the YAML files, which depends only on the config-group overrides (``controller=group1``,
``+experiment=circle``, ``hydra/launcher=batch``).  ``Composer`` composes once per combination of group
overrides and applies the value overrides (``seed=3``, ``controller.dynamic.q1=0.5``, ``+a.b=1``,
``~a.b``) to a copy: parsed by Hydra's override parser (same grammar and types) and applied with
OmegaConf's public API under the rules Hydra states for them (``apply_overrides``: struct mode, ``+`` only
for a new key, ``++`` for either, ``~`` for an existing one; the same exception types).
tests/test_compose.py checks the result against Hydra's compose for every experiment and study job, and
the refusals against Hydra's.
"""

from __future__ import annotations

import hashlib
import itertools
import pickle

from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from hydra.errors import ConfigCompositionException
from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

from ..layout import CONF_DIR, controllers, paths
from ..paper import STRATEGIES
from ..paper import cells as paper_cells


def register_resolvers() -> None:
    if not OmegaConf.has_resolver("pick"):
        OmegaConf.register_new_resolver("pick", lambda seq, i: seq[int(i)])
    if not OmegaConf.has_resolver("plus"):
        OmegaConf.register_new_resolver("plus", lambda a, b: float(a) + float(b))
    if not OmegaConf.has_resolver("short"):
        OmegaConf.register_new_resolver("short", short_name)
    if not OmegaConf.has_resolver("parameters_help"):  # hydra.help.template (python -m replication simulate --help)
        OmegaConf.register_new_resolver("parameters_help", _parameters_help)
    if not OmegaConf.has_resolver("strategies"):
        OmegaConf.register_new_resolver("strategies", lambda: ",".join(STRATEGIES))


NAME_BYTES = 200  # file systems allow 255 bytes per folder name; a longer job name ends in a hash


def short_name(name: str) -> str:
    """``name`` if it fits a folder name, else its first characters, "~" and a hash of the whole name (the
    job's full overrides are in its result file)."""
    raw = str(name).encode()
    if len(raw) <= NAME_BYTES:
        return str(name)
    head = raw[: NAME_BYTES - 17].decode(errors="ignore")
    return f"{head}~{hashlib.sha256(raw).hexdigest()[:16]}"


def register_defaults() -> None:
    """The parameters' defaults as Hydra configs, from the dataclasses (each default lives once, in its
    field): ``base`` (every block of RunParams but the controller and the path; conf/config.yaml starts
    from it), ``law/<name>`` (a law block; conf/controller/*.yaml put two of them under kinematic and
    dynamic) and ``path/<name>`` (a registered path's block; conf/trajectory/<name>.yaml starts from it)."""
    from ..engine.params import LAWS, RunParams
    from ..model.paths import PATHS
    from ..schema import to_dict

    cs = ConfigStore.instance()
    base = {k: v for k, v in to_dict(RunParams()).items() if k not in ("controller", "trajectory")}
    cs.store(name="base", node=base, provider="replication")
    for name, cls in LAWS.items():
        cs.store(group="law", name=name, node=to_dict(cls()), provider="replication")
    for name, (cls, _) in PATHS.items():
        cs.store(group="path", name=name, node=to_dict(cls()), provider="replication")


def controller_laws() -> dict[str, tuple[str, str]]:
    """{controller: (kinematic law, dynamic law)} of every conf/controller/*.yaml, as composed."""
    cfgs = compose_all([[f"controller={c}"] for c in controllers()])
    return {str(c.controller.name): (str(c.controller.kinematic.law), str(c.controller.dynamic.law)) for c in cfgs}


def _parameters_help() -> str:
    from ..engine.keys import help_text

    n = len(controllers())
    cfgs = compose_all([[f"controller={c}"] for c in controllers()] + [[f"trajectory={p}"] for p in paths()])
    return help_text(cfgs[:n], cfgs[n:])


register_resolvers()
register_defaults()


def hydra_compose(overrides: list[str], return_hydra_config: bool = False) -> DictConfig:
    """One full Hydra compose of conf/config.yaml (GlobalHydra cleared around it)."""
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose("config", overrides=list(overrides), return_hydra_config=return_hydra_config)
    finally:
        GlobalHydra.instance().clear()


def override_dirname(overrides: list[Override], exclude_keys: list[str], item_sep: str, kv_sep: str) -> str:
    """``hydra.job.override_dirname`` of a job (Hydra's rule: its override lines but the excluded keys, sorted,
    joined by ``item_sep``, each ``=`` replaced by ``kv_sep``)."""
    lines = sorted(o.input_line for o in overrides if o.key_or_group not in exclude_keys)
    return item_sep.join(lines).replace("=", kv_sep)


def apply_overrides(overrides: list[Override], cfg: DictConfig) -> None:
    """Apply parsed value overrides to a composed ``cfg`` in place, as Hydra's compose does: ``key=v`` sets
    an existing key (struct mode refuses a new one), ``+key=v`` adds a new key (or merges a dict or list
    into one), ``++key=v`` adds or sets, ``~key`` (``~key=v``: only if its value is v) deletes an existing
    one.  An error is Hydra's ConfigCompositionException, with the OmegaConf error as its cause."""
    for o in overrides:
        key, value, line = o.key_or_group, o.value(), o.input_line
        if o.package is not None:
            raise ConfigCompositionException(
                f"Override {line} looks like a config group override, but config group '{key}' does not exist."
            )
        try:
            if o.is_delete():
                current = OmegaConf.select(cfg, key, throw_on_missing=False)
                if current is None:
                    raise ConfigCompositionException(f"Could not delete from config. '{key}' does not exist.")
                if value is not None and value != current:
                    raise ConfigCompositionException(
                        f"Could not delete from config. The value of '{key}' is {current} and not {value}."
                    )
                parent, _, leaf = key.rpartition(".")
                with open_dict(cfg):
                    del (OmegaConf.select(cfg, parent) if parent else cfg)[leaf]
            elif o.is_add():
                if OmegaConf.select(cfg, key, throw_on_missing=False) is not None and not isinstance(
                    value, (dict, list)
                ):
                    raise ConfigCompositionException(
                        f"Could not append to config. An item is already at '{key}'.\nEither remove + prefix: "
                        f"'{line[1:]}'\nOr add a second + to add or override '{key}': '+{line}'\n"
                    )
                OmegaConf.update(cfg, key, value, merge=True, force_add=True)
            elif o.is_force_add():
                OmegaConf.update(cfg, key, value, merge=True, force_add=True)
            else:
                try:
                    OmegaConf.update(cfg, key, value, merge=True)
                except (ConfigAttributeError, ConfigKeyError) as exc:
                    raise ConfigCompositionException(
                        f"Could not override '{key}'.\nTo append to your config use +{line}"
                    ) from exc
        except OmegaConfBaseException as exc:
            raise ConfigCompositionException(f"Error merging override {line}") from exc


class Composer:
    """``compose(overrides)`` equal to Hydra's, with the composition of the group overrides cached."""

    def __init__(self) -> None:
        self._parser = OverridesParser.create()
        self._bases: dict[tuple, bytes] = {}  # pickled: unpickling a copy is 7x faster than deepcopy
        self._parsed: dict[str, object] = {}  # override line -> Override (sweeps repeat most lines)

    def _parse(self, line: str):
        if len(self._parsed) > 10_000:  # a sweep of many distinct values (seed=range(...)) repeats none
            self._parsed.clear()
        if line not in self._parsed:
            self._parsed[line] = self._parser.parse_overrides([line])[0]
        return self._parsed[line]

    @staticmethod
    def is_group(override) -> bool:
        """A config-group override (its key names a folder of conf/, a hydra/ group, or has an @package)."""
        key = override.key_or_group
        return override.package is not None or "/" in key or (CONF_DIR / key).is_dir()

    def __call__(self, overrides: list[str], return_hydra_config: bool = False) -> DictConfig:
        parsed = [self._parse(line) for line in overrides]
        if any(o.is_sweep_override() for o in parsed):
            return hydra_compose(overrides, return_hydra_config)  # Hydra's own message for a sweep in compose
        groups = tuple(o.input_line for o in parsed if self.is_group(o))
        values = [o for o in parsed if not self.is_group(o) and (return_hydra_config or not o.is_hydra_override())]
        key = (groups, return_hydra_config)
        if key not in self._bases:
            self._bases[key] = pickle.dumps(hydra_compose(list(groups), return_hydra_config))
        cfg = pickle.loads(self._bases[key])
        apply_overrides(values, cfg)
        if return_hydra_config:  # what Hydra records about the overrides of this composition
            task = [o for o in parsed if not o.is_hydra_override()]
            od = cfg.hydra.job.config.override_dirname
            with open_dict(cfg.hydra):
                cfg.hydra.overrides.task = [o.input_line for o in task]
                cfg.hydra.overrides.hydra = [o.input_line for o in parsed if o.is_hydra_override()]
                cfg.hydra.job.override_dirname = override_dirname(task, list(od.exclude_keys), od.item_sep, od.kv_sep)
        return cfg


_COMPOSER = Composer()


def compose_all(override_sets: list[list[str]], return_hydra_config: bool = False) -> list[DictConfig]:
    """One composed config per override set (Hydra semantics; the group composition is cached)."""
    return [_COMPOSER(list(o), return_hydra_config) for o in override_sets]


def experiment_overrides(
    name: str, extra: list[str] | tuple[str, ...] = (), group: str = "experiment"
) -> list[list[str]]:
    """One override list per job of ``conf/<group>/<name>.yaml``: the product of its
    ``hydra.sweeper.params`` (what ``-m`` would launch), or the union of its ``experiment_runs``."""
    runs, grid = _sweep(name, tuple(extra), group)
    if runs:
        return [o for sub in runs for o in experiment_overrides(sub, extra, group)]
    keys = list(grid)
    combos = itertools.product(*grid.values())
    return [[f"+{group}={name}", *(f"{k}={v}" for k, v in zip(keys, vals)), *extra] for vals in combos]


def study_grid(study: str, key: str) -> list[str]:
    """The values conf/study/<study>.yaml sweeps ``key`` over (as override strings)."""
    return _sweep(study, (), "study")[1][key]


def _sweep(name: str, extra: tuple, group: str) -> tuple[list[str], dict[str, list[str]]]:
    """(experiment_runs, {key: values of hydra.sweeper.params}) of conf/<group>/<name>.yaml, composed with
    the cached composer (a table of every reading asks for the same experiment under many overrides)."""
    cfg = _COMPOSER([f"+{group}={name}", *extra], return_hydra_config=True)
    runs = [str(s) for s in cfg.experiment_runs] if "experiment_runs" in cfg else []
    params = {} if runs else (cfg.hydra.sweeper.params or {})
    if not params:
        return runs, {}
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):  # what glob(*) lists
        grid = {k: sweep_values(k, str(params[k])) for k in params}
    GlobalHydra.instance().clear()
    return runs, grid


def sweep_values(key: str, spec: str) -> list[str]:
    """The values of one sweep parameter, parsed by Hydra's own override grammar (lists, range(),
    glob(*) over a config group's options, ...); call inside an initialized Hydra context."""
    parser = OverridesParser.create(config_loader=GlobalHydra.instance().config_loader())
    ov = parser.parse_overrides([f"{key}={spec}"])[0]
    if not ov.is_sweep_override():
        return [spec]
    return list(ov.sweep_string_iterator())


def table_overrides(extra: list[str] | tuple[str, ...] = (), experiment: str = "rms") -> list[list[str]]:
    """The runs of the cells of Tables 3-8 (paper.cells) among the jobs of ``experiment`` (rms: Section
    4.4, the circle, eight and square experiments; all 54), in the experiment's order.  An experiment also
    runs the controllers conf/ adds; the paper's tables compare its own design only."""
    jobs = experiment_overrides(experiment, extra)
    cells = set(paper_cells())
    return [o for o, c in zip(jobs, compose_all(jobs)) if cell_key(c) in cells]


def cell_key(cfg) -> tuple[str, str, float, bool]:
    """(trajectory, strategy, speed, neso) of a composed config: the table cell it fills."""
    return str(cfg.trajectory.name), str(cfg.controller.name), float(cfg.speed), bool(cfg.neso)
