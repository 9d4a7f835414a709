"""Where things are, and what ``conf/`` declares that the readers of results need without composing it:
the controllers and paths that can run (one YAML file each, with its label and line style), the paths'
speed levels, the studies and their titles.  Reads YAML with PyYAML only: imports
neither numba nor Hydra."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
CONF_DIR = ROOT / "conf"


def options(group: str) -> list[str]:
    """The options of config group ``group``: conf/<group>/*.yaml."""
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def controllers() -> list[str]:
    """The controllers that can run: conf/controller/*.yaml."""
    return options("controller")


def paths() -> list[str]:
    """The paths that can run: conf/trajectory/*.yaml."""
    return options("trajectory")


@cache
def option(group: str, name: str) -> dict:
    """conf/<group>/<name>.yaml as written (values and interpolation strings, not composed)."""
    f = CONF_DIR / group / f"{name}.yaml"
    if not f.is_file():
        raise SystemExit(f"error: no {group} '{name}': {f} does not exist (options: {', '.join(options(group))})")
    return yaml.safe_load(f.read_text()) or {}


def label(group: str, name: str) -> str:
    """The ``label`` a controller or path declares (its name if it declares none)."""
    return str(option(group, name).get("label", name))


@cache
def speeds(path: str) -> tuple[float, ...]:
    """The speed levels [m/s] of a path (speed_level 0, 1, ...), from conf/trajectory/<path>.yaml."""
    return tuple(float(v) for v in option("trajectory", path)["speeds"])


def studies() -> list[str]:
    """The ablation studies: every conf/study/*.yaml (sorted by name)."""
    return options("study")


@cache
def study_title(name: str) -> str:
    """The ``study_title`` a study file declares (its REPORT.md heading)."""
    return str(option("study", name)["study_title"])


def study_folder(name: str) -> Path:
    """The folder of a study's jobs that make aggregates (conf/study_defaults.yaml's hydra.sweep.dir, from
    the working folder): a study run with overrides of its own never writes there (running/sweep.py)."""
    raw = yaml.safe_load((CONF_DIR / "study_defaults.yaml").read_text())["hydra"]["sweep"]["dir"]
    return Path(str(raw).replace("${hydra.runtime.choices.study}", name))


@cache
def study_keys(name: str) -> frozenset[str]:
    """The keys a job of study ``name`` sets: its sweep's keys (without ``+``) and ``study`` itself."""
    params = option("study", name)["hydra"]["sweeper"]["params"]
    return frozenset({str(k).lstrip("+~") for k in params} | {"study"})
