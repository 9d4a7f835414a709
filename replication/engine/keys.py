"""What a dotted config key is: the parameter class and field that declare it (its unit, range and label),
and the ``--help`` table of every key with its default, unit and allowed values."""

from __future__ import annotations

import dataclasses

from ..model.paths import PATHS
from .params import LAWS, RunParams

# What disturbance.mean and disturbance.variance are under each disturbance.entry (model/disturbance.py):
# the same numbers are a force, wheel torques, or a jerk-level term of the reduced model (7).
ENTRY_MEANING = {
    "force": "f1 [N], f2 [N m]: the generalised force on the robot, eq. (5)",
    "wheel_torque": "f1, f2 [N m]: sums and differences of the wheel torques (the printed F_m of (7))",
    "lumped": "f1 [m/s^3], f2 [rad/s^3]: added to d2V/dt2 of the reduced model (7), the jerk level",
}
BLOCK_NOTES = {
    "disturbance": [
        "  (mean and variance are those of f = (f1, f2), drawn every sample_time inside [t1, t2]; what f is",
        "   depends on disturbance.entry, which the reading sets (reading.disturbance_entry, default lumped):",
        *(f"     {entry:13s} {meaning}" for entry, meaning in ENTRY_MEANING.items()),
        "   so under lumped a mean of 5 is a small push; for a force of 5 N set disturbance.entry=force)",
    ]
}


def block_class(key: str, laws: tuple[str, str] = ("theorem1", "ptnftsmc"), path: str = "circle"):
    """(class, field name) of dotted config key ``key``: controller.kinematic.* and controller.dynamic.* keys
    of the law pair ``laws``, trajectory.* keys of ``path``, the other blocks' keys; (None, '') if unknown."""
    parts = key.split(".")
    if parts[0] == "controller" and len(parts) == 3 and parts[1] in ("kinematic", "dynamic"):
        return LAWS.get(laws[parts[1] == "dynamic"]), parts[2]
    if parts[0] == "trajectory" and len(parts) == 2:
        return (PATHS[path][0] if path in PATHS else None), parts[1]
    cls = RunParams
    for part in parts[:-1]:
        f = {f.name: f for f in dataclasses.fields(cls)}.get(part)
        if f is None or not f.metadata.get("block"):
            return None, ""
        cls = type(f.default_factory())
    return cls, parts[-1]


def field_of(key: str, laws: tuple[str, str] = ("theorem1", "ptnftsmc"), path: str = "circle"):
    """The dataclass field of dotted config key ``key`` (see block_class); None if it is not a parameter."""
    cls, name = block_class(key, laws, path)
    return {f.name: f for f in dataclasses.fields(cls)}.get(name) if cls else None


def groups_text() -> list[str]:
    """The config groups a user can choose (the folders of conf/), those of conf/config.yaml's defaults as
    ``group=option``, the others (added, not replaced) as ``+group=option``; the groups Hydra's own listing
    adds (``law``, ``path``: the blocks' defaults, conf/controller and conf/trajectory use them) are not
    choices."""
    import yaml

    from ..layout import CONF_DIR, options

    defaults = yaml.safe_load((CONF_DIR / "config.yaml").read_text())["defaults"]
    chosen = {next(iter(d)) for d in defaults if isinstance(d, dict)}
    folders = sorted(p.name for p in CONF_DIR.iterdir() if p.is_dir() and p.name != "hydra" and options(p.name))
    lines = ["== Configuration groups (group=option; +group=option for a group the defaults do not set) =="]
    for g in sorted(folders, key=lambda g: (g not in chosen, g)):
        lines.append(f"{'' if g in chosen else '+'}{g}: {', '.join(options(g))}")
    return lines


def help_text(controllers: list, paths: list) -> str:
    """The config keys with their values without overrides, units and allowed values: the keys every run
    has, the readings, then each path's and each controller's own keys under it.  ``controllers``: one
    composed config per controller, ``paths``: one per path; the values are theirs (a controller's gains as
    its YAML sets them, not its laws' defaults), the other blocks' those of the first controller's config."""
    from omegaconf import OmegaConf

    from ..layout import option
    from ..schema import describe

    def plain(node) -> dict:
        return OmegaConf.to_container(node, resolve=True)

    top = plain(controllers[0])
    lines = groups_text() + [
        "",
        "== Parameters (key, value without overrides, unit, allowed) ==",
        "Top level:",
        f"  {'speed_level':34s} {'1':18s} {'':12s} index into trajectory.speeds (the path's speed levels)",
        f"  {'out_dir':34s} {'results/runs':18s} {'':12s} the root folder of the run folders",
        f"  {'run_name':34s} {'<cell>':18s} {'':12s} the run's folder: <path>_<controller>_v<speed>_neso<on>",
    ]
    lines += describe(RunParams, "", top)
    for f in dataclasses.fields(RunParams):
        if f.metadata.get("block"):
            lines.append(f"{f.name}:")
            lines += describe(type(f.default_factory()), f.name, top.get(f.name)) + BLOCK_NOTES.get(f.name, [])
    lines.append("reading (the paper's open choices: conf/reading/default.yaml; reading=literal, best_fit, ...):")
    lines += [f"  {'reading.' + k:34s} {str(v):18s}" for k, v in option("reading", "default").items()]
    for cfg in paths:
        t = plain(cfg.trajectory)
        lines.append(f"trajectory={t['name']} (trajectory.*; speed levels {t['speeds']} m/s):")
        known = t["name"] in PATHS
        lines += describe(PATHS[t["name"]][0], "trajectory", t) if known else ["  (no path function registered)"]
    for cfg in controllers:
        c = plain(cfg.controller)
        kin, dyn = c["kinematic"]["law"], c["dynamic"]["law"]
        lines.append(f"controller={c['name']} (laws {kin} + {dyn}: controller.kinematic.*, controller.dynamic.*):")
        lines += describe(LAWS[kin], "controller.kinematic", c["kinematic"])
        lines += describe(LAWS[dyn], "controller.dynamic", c["dynamic"])
    return "\n".join(lines)
