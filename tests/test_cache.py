"""The compiled loop's cache is keyed on every source file of the package (replication/jit.py).

numba alone decides staleness from the timestamp of the file that defines a function, so an edited law
(sliding_mode.py) would stay compiled into ``closed_loop`` (closed_loop.py).  Here a law is edited in a
copy of the package and the result must change, with a fresh compilation in a new cache folder."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # see pyproject.toml: make test leaves these out, make test-all (CI) runs them

ROOT = Path(__file__).resolve().parent.parent
# Group 2 on the circle at 1 m/s: with the sign of |S| flipped in the adaptive law the run diverges.
SCRIPT = """
from replication.engine.params import RunParams
from replication.engine.simulation import SimulationDiverged, run_params
from replication.running.compose import compose_all
p = RunParams.from_cfg(compose_all([["controller=group2", "speed=1.0", "sim.laps=0.05"]])[0])
try:
    print("RMS_xy", repr(run_params(p).metrics["RMS_xy"]))
except SimulationDiverged as exc:
    print("diverged at", exc.t)
"""
LAW = "        dgam = (abs(S) - gam) / k.k\n"
MUTANT = "        dgam = (-abs(S) - gam) / k.k\n"


def _copy(tmp: Path) -> Path:
    shutil.copytree(ROOT / "replication", tmp / "replication", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "conf", tmp / "conf")
    shutil.copytree(ROOT / "data", tmp / "data")
    return tmp / "replication"


def _run(tmp: Path) -> str:
    env = dict(os.environ, PYTHONPATH=str(tmp), REPLICATION_CACHE_DIR=str(tmp / "cache"))
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, cwd=tmp, capture_output=True, text=True, check=True)
    return out.stdout.strip().splitlines()[-1]


def test_source_hash_covers_every_module(tmp_path):
    pkg = _copy(tmp_path)
    code = "import replication.jit as j; print(j.source_hash())"
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    h = lambda: subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        cwd=tmp_path,
        capture_output=True,  # noqa: E731
        text=True,
        check=True,
    ).stdout.strip()
    before = h()
    for name in ("model/sliding_mode.py", "model/state.py", "engine/params.py", "analysis/claims.py"):
        f = pkg / name
        f.write_text(f.read_text() + "\n# edited\n")
        after = h()
        assert after != before, f"editing {name} left the cache key at {before}"
        before = after


def test_edited_law_is_recompiled_not_loaded_from_cache(tmp_path):
    pkg = _copy(tmp_path)
    first = _run(tmp_path)
    assert first.startswith("RMS_xy"), first
    law = pkg / "model" / "sliding_mode.py"
    text = law.read_text()
    assert text.count(LAW) == 1, "the adaptive law's line moved; update LAW in this test"
    law.write_text(text.replace(LAW, MUTANT))
    second = _run(tmp_path)
    assert second != first and second.startswith("diverged"), f"unmutated: {first}; mutated: {second}"
    assert len(list((tmp_path / "cache").iterdir())) == 2, "the edited sources did not get their own cache folder"
    law.write_text(text)  # back to the original sources: the first folder is reused, the old result returns
    assert _run(tmp_path) == first


CLI = ["-m", "replication", "simulate", "controller=group2", "speed=1.0", "sim.laps=0.05", "out_dir=out"]


def _cli(tmp: Path, cache: Path) -> subprocess.CompletedProcess:
    (tmp / "tmpdir").mkdir(exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(tmp), REPLICATION_CACHE_DIR=str(cache), TMPDIR=str(tmp / "tmpdir"))
    return subprocess.run([sys.executable, *CLI], env=env, cwd=tmp, capture_output=True, text=True)


def test_an_unusable_cache_folder_never_falls_back_to_numba_s_in_tree_cache(tmp_path):
    """With REPLICATION_CACHE_DIR impossible to create (a path under a file), numba would cache in the
    package's __pycache__, keyed on each file alone: an edited law would then run the old code (RMS_xy
    0.04442 after an edit of sig_pair, the old code's number).  The run must say that it compiles
    without a persistent cache, write nothing into the tree, and give the edited law's numbers."""
    pkg = _copy(tmp_path)
    (tmp_path / "not_a_folder").write_text("")
    cache = tmp_path / "not_a_folder" / "cache"
    first = _cli(tmp_path, cache)
    assert first.returncode == 0 and "RMS_xy" in first.stdout, first.stderr[-2000:]
    law = pkg / "model" / "sliding_mode.py"
    text = law.read_text()
    assert text.count(LAW) == 1, "the adaptive law's line moved; update LAW in this test"
    law.write_text(text.replace(LAW, MUTANT))
    second = _cli(tmp_path, cache)
    assert second.returncode == 1 and "diverged" in second.stderr, (first.stdout, second.stdout, second.stderr[-500:])
    in_tree = sorted(str(p.relative_to(tmp_path)) for p in pkg.rglob("*.nb[ic]"))
    assert not in_tree, f"numba cached into the source tree: {in_tree[:5]}"
    assert "cannot be written" in first.stderr and "REPLICATION_CACHE_DIR" in first.stderr, first.stderr
    assert not list((tmp_path / "tmpdir").iterdir()), "the temporary cache folder was not removed at exit"


def test_the_first_compilation_says_so(tmp_path, capsys, monkeypatch):
    """A run that compiles (about a minute, once per source tree) says so before it starts; one that loads
    the compiled loop from the cache does not."""
    from replication import jit
    from replication.engine import simulation
    from replication.running import batch

    monkeypatch.setattr(simulation, "integrate", type("Uncompiled", (), {"signatures": []})())
    monkeypatch.setattr(batch, "compile_loop", lambda params: None)
    monkeypatch.setattr(jit, "_folder", lambda: (tmp_path, None))
    batch.compile_first(None)
    assert "[compile] compiling the closed loop" in capsys.readouterr().err
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "simulation.integrate-233.py311.nbi").write_text("")
    batch.compile_first(None)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("value", ["", "  "])
def test_an_empty_cache_variable_is_unset_not_the_working_folder(tmp_path, value):
    """REPLICATION_CACHE_DIR set but empty put the cache folder (<hash>/) in whatever folder the command ran
    from; it now means unset, and a relative root is made absolute (one folder for every working folder)."""
    code = "import replication.jit as j; print(j.cache_dir())"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "REPLICATION_CACHE_DIR": value}
    run = lambda env: subprocess.run(  # noqa: E731
        [sys.executable, "-c", code], env=env, cwd=tmp_path, capture_output=True, text=True, check=True
    ).stdout.strip()
    got = Path(run(env))
    unset = Path(run({k: v for k, v in env.items() if k != "REPLICATION_CACHE_DIR"}))
    assert got == unset and got.is_absolute(), (repr(value), got, unset)
    assert not any(p.name == got.name for p in tmp_path.iterdir()), (repr(value), sorted(tmp_path.iterdir()))
    relative = Path(run({**env, "REPLICATION_CACHE_DIR": "rel"}))
    assert relative == tmp_path / "rel" / got.name, relative
