"""The compiled functions' cache is keyed on every source file of the package (replication/jit.py).

numba alone decides staleness from the timestamp of the file that defines a function, so an edited law
(sliding_mode.py) would stay compiled into ``closed_loop`` (closed_loop.py).  Here a path's function is
edited in a copy of the package (circle.py, inlined into paths/__init__.py's reference_at: the same
cross-file case, compiled in seconds) and the result must change, with a fresh compilation in a new
cache folder."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # see pyproject.toml: make test leaves these out, make test-all (CI) runs them

ROOT = Path(__file__).resolve().parent.parent
# reference_at (model/paths/__init__.py) inlines every path's function (model/paths/circle.py): the same
# cross-file case as closed_loop and the laws, compiled in seconds instead of the closed loop's minute.  The
# circle's x at t = 1 s, and with the radius doubled in circle.py the mutant's.
SCRIPT = """
from replication.engine.params import RunParams
from replication.jit import cache_problem
from replication.model.paths import reference_at
print("x", repr(float(reference_at(1.0, RunParams().kernel())[0])), "|", cache_problem())
"""
LAW = "    return (k.radius * np.sin(w * t), k.center_y - k.radius * np.cos(w * t), w * t, k.radius * w, w)\n"
MUTANT = "    return (2 * k.radius * np.sin(w * t), k.center_y - k.radius * np.cos(w * t), w * t, k.radius * w, w)\n"


def _copy(tmp: Path) -> Path:
    shutil.copytree(ROOT / "replication", tmp / "replication", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "conf", tmp / "conf")
    shutil.copytree(ROOT / "data", tmp / "data")
    return tmp / "replication"


def _run(tmp: Path, cache: Path) -> tuple[float, str]:
    """(the circle's x at 1 s [m], why the persistent cache cannot be used or 'None') in the copy ``tmp``."""
    (tmp / "tmpdir").mkdir(exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(tmp), REPLICATION_CACHE_DIR=str(cache), TMPDIR=str(tmp / "tmpdir"))
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, cwd=tmp, capture_output=True, text=True, check=True)
    x, problem = out.stdout.strip().splitlines()[-1].removeprefix("x ").split(" | ")
    return float(x), problem


def _mutate(pkg: Path) -> str:
    law = pkg / "model" / "paths" / "circle.py"
    text = law.read_text()
    assert text.count(LAW) == 1, "the circle's return line moved; update LAW in this test"
    law.write_text(text.replace(LAW, MUTANT))
    return text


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
    pkg, cache = _copy(tmp_path), tmp_path / "cache"
    first, problem = _run(tmp_path, cache)
    assert problem == "None" and first == pytest.approx(2.5 * math.sin(0.2)), (first, problem)
    text = _mutate(pkg)
    second, _ = _run(tmp_path, cache)
    assert second == pytest.approx(2 * first), f"unmutated: {first}; mutated: {second} (the old code ran)"
    assert len(list(cache.iterdir())) == 2, "the edited sources did not get their own cache folder"
    (pkg / "model" / "paths" / "circle.py").write_text(text)  # back to the original: its folder is reused
    assert _run(tmp_path, cache)[0] == first


def test_a_copy_of_the_same_sources_elsewhere_loads_the_compilation_of_the_first(tmp_path):
    """Two copies of the tree at different paths (a fresh clone, the tests' copies) share one cache folder
    and one compilation: the second loads what the first compiled; an edited copy compiles its own."""
    code = (
        "from replication.engine.params import RunParams\nfrom replication.model.paths import reference_at\n"
        "reference_at(1.0, RunParams().kernel())\n"
        "print(sum(reference_at.stats.cache_hits.values()), sum(reference_at.stats.cache_misses.values()))"
    )
    cache = tmp_path / "cache"

    def hits_misses(tree: Path) -> tuple[int, int]:
        env = dict(os.environ, PYTHONPATH=str(tree), REPLICATION_CACHE_DIR=str(cache))
        out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tree, capture_output=True, text=True)
        assert out.returncode == 0, out.stderr[-2000:]
        return tuple(map(int, out.stdout.split()))

    a, b, c = (tmp_path / n for n in "abc")
    for t in (a, b, c):
        _copy(t)
    _mutate(c / "replication")
    assert hits_misses(a) == (0, 1)
    assert hits_misses(b) == (1, 0), "the copy at another path compiled again"
    assert hits_misses(c) == (0, 1), "the edited copy loaded the original's compilation"


def test_an_unusable_cache_folder_never_falls_back_to_numba_s_in_tree_cache(tmp_path):
    """With REPLICATION_CACHE_DIR impossible to create (a path under a file), numba would cache in the
    package's __pycache__, keyed on each file alone: an edited law would then run the old code.  The
    package must say why it compiles without a persistent cache, write nothing into the tree, remove its
    temporary folder at exit and give the edited law's numbers."""
    pkg = _copy(tmp_path)
    (tmp_path / "not_a_folder").write_text("")
    cache = tmp_path / "not_a_folder" / "cache"
    first, problem = _run(tmp_path, cache)
    assert problem not in ("", "None"), "no reason given for the temporary cache"
    _mutate(pkg)
    second, _ = _run(tmp_path, cache)
    assert second == pytest.approx(2 * first), (first, second)
    in_tree = sorted(str(p.relative_to(tmp_path)) for p in pkg.rglob("*.nb[ic]"))
    assert not in_tree, f"numba cached into the source tree: {in_tree[:5]}"
    assert not list((tmp_path / "tmpdir").iterdir()), "the temporary cache folder was not removed at exit"


def test_a_run_says_why_it_compiles_without_a_persistent_cache(tmp_path, capsys, monkeypatch):
    """The runners name the folder, the reason and the variable that fixes it."""
    from replication import jit
    from replication.engine import simulation
    from replication.running import batch

    monkeypatch.setattr(simulation, "integrate", type("Uncompiled", (), {"signatures": []})())
    monkeypatch.setattr(batch, "compile_loop", lambda params: None)
    monkeypatch.setattr(jit, "_folder", lambda: (tmp_path, "Not a directory"))
    batch.compile_first(None)
    err = capsys.readouterr().err
    assert "cannot be written (Not a directory)" in err and "REPLICATION_CACHE_DIR" in err, err


def test_the_first_compilation_says_so(tmp_path, capsys, monkeypatch):
    """A run that compiles (about half a minute, once per source tree) says so before it starts; one that loads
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


# a continuous run and a sampled one with the exponential integrator: every entry of COMPILE_STAGES in use
RUNS = """
from replication.engine import closed_loop, simulation
from replication.running.batch import run_many
from replication.running.compose import compose_all
sampled = ["digital.sample_time=1e-3", "sim.step=1e-3", "sim.integrator=exponential", "sim.laps=0.002"]
run_many(compose_all([["controller=group2", "sim.laps=0.002"], sampled]), workers=1)
used = (closed_loop.closed_loop, closed_loop.inputs, simulation.integrate, simulation.integrate_exponential)
print(*(sum(sum(getattr(f.stats, k).values()) for f in used) for k in ("cache_hits", "cache_misses")))
"""


def test_warm_compiles_what_the_runs_load_each_function_once(tmp_path):
    """warm() (two processes, stage by stage) compiles each entry for the argument types its callers pass: a
    run afterwards loads everything it calls and compiles nothing, and no function of the closed loop was
    compiled for a second signature (a stage-2 process compiling rhs again because stage 1 guessed its types
    wrong would leave a second overload in the cache)."""
    cache = tmp_path / "cache"
    env = dict(os.environ, REPLICATION_CACHE_DIR=str(cache))
    warm = [sys.executable, "-m", "replication.running.batch", "--warm"]
    done = subprocess.run(warm, cwd=ROOT, env=env, capture_output=True, text=True)
    assert done.returncode == 0 and "[compile] compiling the closed loop" in done.stderr, done.stderr[-2000:]
    engine = next(cache.glob("*/replication_engine"))
    names = {p.name.split("-")[0] for p in engine.glob("*.nbi")}
    assert {"closed_loop.rhs", "closed_loop.digital_update", "simulation.integrate"} <= names, names
    assert not list(engine.glob("*.2.nbc")), sorted(p.name for p in engine.glob("*.2.nbc"))
    runs = subprocess.run([sys.executable, "-c", RUNS], cwd=ROOT, env=env, capture_output=True, text=True)
    assert runs.returncode == 0, runs.stderr[-2000:]
    hits, misses = map(int, runs.stdout.split()[-2:])
    assert (hits, misses) == (4, 0), f"after warm a run compiled {misses} of its 4 entries again"
    again = subprocess.run(warm, cwd=ROOT, env=env, capture_output=True, text=True)
    assert again.returncode == 0 and again.stderr == "", "a second warm compiled again"
