"""Hydra composition: the config folder, the resolvers the YAML uses, and the job lists of experiments
and studies (what ``python -m replication.simulate -m +experiment=<name>`` would launch).

Resolvers (registered when this module is imported, which every entry point that composes does, the
Hydra launchers' worker processes included):
    ${pick:list,index}   element ``index`` of ``list`` (a path's speed by speed_level 0, 1, 2)
    ${plus:a,b}          a + b (a study's disturbance window end from its start)
"""
from __future__ import annotations

import itertools

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import OmegaConf

from .catalog import CONF_DIR


def register_resolvers() -> None:
    if not OmegaConf.has_resolver("pick"):
        OmegaConf.register_new_resolver("pick", lambda seq, i: seq[int(i)])
    if not OmegaConf.has_resolver("plus"):
        OmegaConf.register_new_resolver("plus", lambda a, b: float(a) + float(b))


register_resolvers()


def compose_all(override_sets: list[list[str]], return_hydra_config: bool = False) -> list:
    """Compose (and so type-check) one config per override set with Hydra's compose API."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfgs = [compose("config", overrides=list(o), return_hydra_config=return_hydra_config) for o in override_sets]
    GlobalHydra.instance().clear()
    return cfgs


def experiment_overrides(name: str, extra: list[str] | tuple[str, ...] = (), group: str = "experiment") -> list[list[str]]:
    """One override list per job of ``conf/<group>/<name>.yaml``: the product of its
    ``hydra.sweeper.params`` (what ``-m`` would launch), or the union of its ``experiment_runs``."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[f"+{group}={name}", *extra], return_hydra_config=True)
        if "experiment_runs" not in cfg:
            params = cfg.hydra.sweeper.params or {}
            keys = list(params)
            values = [sweep_values(k, str(params[k])) for k in keys]
    GlobalHydra.instance().clear()
    if "experiment_runs" in cfg:
        return [o for sub in cfg.experiment_runs for o in experiment_overrides(str(sub), extra, group)]
    grid = itertools.product(*values)
    return [[f"+{group}={name}", *(f"{k}={v}" for k, v in zip(keys, vals)), *extra] for vals in grid]


def sweep_values(key: str, spec: str) -> list[str]:
    """The values of one sweep parameter, parsed by Hydra's own override grammar (lists, range(),
    glob(*) over a config group's options, ...); call inside an initialized Hydra context."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create(config_loader=GlobalHydra.instance().config_loader())
    ov = parser.parse_overrides([f"{key}={spec}"])[0]
    if not ov.is_sweep_override():
        return [spec]
    return list(ov.sweep_string_iterator())


def table_overrides(extra: list[str] | tuple[str, ...] = ()) -> list[list[str]]:
    """The 54 runs of Tables 3-8 (Section 4.4 = the circle, eight and square experiments)."""
    return experiment_overrides("rms", extra)


def cell_key(cfg) -> tuple[str, str, float, bool]:
    """(trajectory, strategy, speed, neso) of a composed config: the table cell it fills."""
    return str(cfg.trajectory.name), str(cfg.controller.name), float(cfg.speed), bool(cfg.neso)
