"""A house you can extend: in a copy of the tree, a fourth controller composed from existing laws is one
YAML file, and a new path is its YAML file plus one module with its parameter block and reference function.
Both run and appear in --help, and the new path meets the contract of the recipe (tests/test_paths.py run on
the extended tree); the paper's comparison (the table runs make builds, Tables 3-8, the tie band
measured on the table cells, the claims ledger) is unchanged byte for byte, because it takes its design from
data/paper_tables.csv: the new controller's runs (a noisier law: the proposed one with sign(S) instead of
its boundary layer) enter neither the band nor a verdict."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from replication.jit import cache_dir

ROOT = Path(__file__).resolve().parent.parent

CONTROLLER = """\
# The proposed laws with sign(S) for sat(S / phi): a chattering, noisier law (no style: the figures pick a
# spare one)
defaults:
  - /law/theorem1@kinematic
  - /law/ptnftsmc@dynamic
  - _self_

name: mine
label: Theorem 1 + PTNFTSMC with sign(S)
dynamic:
  sat_layer: 0.0
"""
PATH_YAML = """\
defaults:
  - /path/ellipse@_here_
  - _self_

label: ellipse
speeds: [0.25, 0.5]
"""
PATH_MODULE = '''"""An ellipse x = a sin(phi), y = b (1 - cos(phi)), phi = w t, from the origin heading along x;
one lap in perimeter / speed, so that the lap-mean of v_ref is the speed (the contract of model/paths/base.py)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...jit import njit
from ...schema import param
from .base import PathParams, register


@dataclass(frozen=True)
class EllipseParams(PathParams):
    name: str = "ellipse"
    a: float = param(1.5, gt=0, unit="m")  # semi-axis along x
    b: float = param(1.0, gt=0, unit="m")  # semi-axis along y

    def perimeter(self) -> float:
        """[m] Ramanujan's second approximation (relative error about 1e-10 at these axes)."""
        h = ((self.a - self.b) / (self.a + self.b)) ** 2
        return math.pi * (self.a + self.b) * (1.0 + 3.0 * h / (10.0 + math.sqrt(4.0 - 3.0 * h)))

    def rate(self, speed: float) -> float:
        return 2.0 * math.pi * speed / self.perimeter()


@register(EllipseParams)
@njit(inline="always")
def ellipse(t, p):
    k, w = p.ellipse, p.run.rate
    s, c = np.sin(w * t), np.cos(w * t)
    v2 = w * w * (k.a * k.a * c * c + k.b * k.b * s * s)
    # the heading unwrapped: phi plus the angle of the velocity from the direction phi, within (-pi/2, pi/2)
    theta = w * t + math.atan2((k.b - k.a) * s * c, k.a * c * c + k.b * s * s)
    return k.a * s, k.b * (1.0 - c), theta, math.sqrt(v2), k.a * k.b * w**3 / v2
'''


def _tree(dst: Path) -> Path:
    for d in ("replication", "conf", "data", "hydra_plugins"):
        shutil.copytree(ROOT / d, dst / d, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


def _py(tree: Path, *args, cwd: Path, check: bool = True) -> subprocess.CompletedProcess:
    # this tree's compilation cache root: the copy of the tree compiles nothing (same sources, same folder), the
    # extended one into its own folder (the cache is named by the sources' hash, jit.py)
    env = dict(os.environ, PYTHONPATH=str(tree), REPLICATION_CACHE_DIR=str(cache_dir().parent))
    done = subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True)
    assert not check or done.returncode == 0, f"{args}: {done.stderr[-2000:]}"
    return done


@pytest.fixture(scope="module")
def trees(tmp_path_factory):
    """(original copy, extended copy, a work folder with the 54 table runs)."""
    tmp = tmp_path_factory.mktemp("extend")
    base, ext, work = _tree(tmp / "base"), _tree(tmp / "ext"), tmp / "work"
    (ext / "conf" / "controller" / "mine.yaml").write_text(CONTROLLER)
    (ext / "conf" / "trajectory" / "ellipse.yaml").write_text(PATH_YAML)
    (ext / "replication" / "model" / "paths" / "ellipse.py").write_text(PATH_MODULE)
    _py(ROOT, "-m", "replication", "batch", f"out_dir={work / 'results' / 'runs'}", cwd=ROOT)
    return base, ext, work


def _make_lists(text: str) -> list[str]:
    """The Make variables of the paper's comparison (not the source lists, the cache folder, the config files
    of the studies, which run every controller and so read a new one's file, or the comments, one of which
    names the hash of conf/'s structure, which a new file changes)."""
    return [line for line in text.splitlines() if not line.startswith(("#", "SRC_", "CACHE_DIR", "CONF_study_"))]


@pytest.mark.slow
def test_new_controller_and_path_run_and_are_listed(trees):
    _, ext, work = trees
    out = work / "ext_runs"
    done = _py(
        ext,
        "-m",
        "replication",
        "simulate",
        "controller=mine",
        "trajectory=ellipse",
        "speed_level=1",
        "sim.laps=0.2",
        f"out_dir={out}",
        cwd=work,
    )
    assert "RMS_xy" in done.stdout, done.stdout
    (f,) = out.glob("ellipse_mine_v0.5_nesoTrue_*/result.npz")
    help_text = _py(ext, "-m", "replication", "simulate", "--help", cwd=work).stdout
    assert "controller=mine (laws theorem1 + ptnftsmc" in help_text and "trajectory.a " in help_text
    assert "trajectory=ellipse (trajectory.*; speed levels [0.25, 0.5] m/s)" in help_text
    # the new path meets the recipe's contract: the path tests of this tree, run on the extended one
    paths = _py(
        ext,
        "-m",
        "pytest",
        "-q",
        "-p",
        "no:cacheprovider",
        str(ROOT / "tests" / "test_paths.py"),
        "-k",
        "ellipse",
        cwd=work,
    )
    assert " passed" in paths.stdout and "failed" not in paths.stdout, paths.stdout[-2000:]


@pytest.mark.slow
def test_the_papers_comparison_is_unchanged(trees):
    base, ext, work = trees
    # the original tree's lists are the committed targets.mk (make writes it from this tree before any test)
    ext_lists = _make_lists(_py(ext, "-m", "replication.make", "targets", cwd=work).stdout)
    assert _make_lists((ROOT / "targets.mk").read_text()) == ext_lists, (
        "the Make lists of the paper's runs, figures and tables changed (or targets.mk is stale: make rewrites it)"
    )
    code = "from replication.running.compose import table_overrides; print(len(table_overrides()))"
    assert _py(ext, "-c", code, cwd=work).stdout.strip() == "54"
    outputs = {}
    runs = work / "results" / "runs"
    for name, t in (("base", base), ("ext", ext)):
        _py(
            t,
            "-m",
            "replication",
            "tables",
            f"--results={runs}",
            f"--out={work / name / 'tables'}",
            cwd=work,
        )
        # the tie band, measured in each tree on the table cells (a short version: 2 seeds, h/2)
        band = work / name / "band.csv"
        _py(t, "-m", "replication", "errors", f"--out={band}", "--seeds=2", "--refinement=2", cwd=work)
        _py(
            t,
            "-m",
            "replication",
            "claims",
            f"--results={runs}",
            f"--band={band}",
            f"--out={work / name / 'claims.csv'}",
            cwd=work,
        )
        outputs[name] = {p.relative_to(work / name): p.read_bytes() for p in sorted((work / name).rglob("*.*"))}
    assert len(outputs["base"]) > 10 and outputs["base"] == outputs["ext"], sorted(
        str(k) for k in outputs["base"] if outputs["base"][k] != outputs["ext"].get(k)
    )
