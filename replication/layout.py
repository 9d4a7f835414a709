"""Where things are: the repository root, the configuration folder, and what ``conf/`` declares that the
readers of results need without composing it (the paths' speeds, the studies and their titles).  Reads
YAML with PyYAML only: imports neither numba nor Hydra."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
CONF_DIR = ROOT / "conf"
STUDY_DIR = CONF_DIR / "study"


@cache
def speeds(path: str) -> tuple[float, ...]:
    """The paper's three speeds [m/s] of a path (speed_level 0, 1, 2), from conf/trajectory/<path>.yaml."""
    return tuple(float(v) for v in yaml.safe_load((CONF_DIR / "trajectory" / f"{path}.yaml").read_text())["speeds"])


def studies() -> list[str]:
    """The ablation studies: every conf/study/*.yaml (sorted by name)."""
    return sorted(p.stem for p in STUDY_DIR.glob("*.yaml"))


@cache
def study_title(name: str) -> str:
    """The ``study_title`` a study file declares (its REPORT.md heading)."""
    return str(yaml.safe_load((STUDY_DIR / f"{name}.yaml").read_text())["study_title"])


@cache
def base_config() -> dict:
    """conf/config.yaml as written (values, not composed): the defaults of the base configuration."""
    return yaml.safe_load((CONF_DIR / "config.yaml").read_text())
