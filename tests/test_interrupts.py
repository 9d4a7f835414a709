"""Ctrl-C in the middle of the table runner or a sweep leaves no temporary or partial file, and running
again completes: every output is written under a temporary name, renamed when complete, and the temporary
file is removed when the write is interrupted."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from replication.engine.result import SimResult

pytestmark = pytest.mark.slow  # see pyproject.toml: make test leaves these out, make test-all (CI) runs them

ROOT = Path(__file__).resolve().parent.parent


def _interrupt(cmd: list[str], folder: Path, n_done: int) -> None:
    """Start cmd, send Ctrl-C (SIGINT) once n_done result files exist (mid-run by construction)."""
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while len(list(folder.rglob("result.npz"))) < n_done and time.time() - t0 < 60 and p.poll() is None:
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    p.wait(timeout=120)


@pytest.mark.parametrize("n_done", [3])
def test_interrupted_batch_leaves_no_partial_file_and_reruns(tmp_path, n_done):
    cmd = [
        sys.executable,
        "-m",
        "replication.running.batch",
        "--experiment",
        "circle",
        f"out_dir={tmp_path}",
        "sim.laps=6",
    ]
    _interrupt(cmd, tmp_path, n_done)
    done = list(tmp_path.rglob("result.npz"))
    assert len(done) < 18, "the batch finished before the interrupt: the test interrupted nothing"
    assert not list(tmp_path.rglob("*.tmp")), sorted(tmp_path.rglob("*.tmp"))
    for f in tmp_path.rglob("result.npz"):  # whatever was written is complete
        SimResult.load(f)
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    assert len(list(tmp_path.rglob("result.npz"))) == 18
    assert not list(tmp_path.rglob("*.tmp"))


def test_interrupted_sweep_leaves_no_partial_file(tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "+study=montecarlo",
        "trajectory=circle",
        "sim.laps=0.2",
        f"hydra.sweep.dir={tmp_path}",
    ]
    _interrupt(cmd, tmp_path, 20)
    assert len(list(tmp_path.rglob("result.npz"))) < 540, "the sweep finished before the interrupt"
    assert not list(tmp_path.rglob("*.tmp")), sorted(tmp_path.rglob("*.tmp"))
    for f in tmp_path.rglob("result.npz"):
        SimResult.load(f)


def test_interrupt_during_first_compilation_stops_at_once(tmp_path, ctrl_c):
    """numba's compiler swallows KeyboardInterrupt (LLVM's ctypes callbacks print "Exception ignored" and
    the run goes on to the end, measured).  With an empty cache the first small function is cached about
    1.5 s after start and the closed loop's machine code is generated over the next 3-6 s; a Ctrl-C 2.5 s
    after the first cache file lands in the compilation and must end the process within 2 s, with no
    result written.  Whether the unguarded compiler would swallow it depends on the phase it lands in
    (Python-level passes raise KeyboardInterrupt, LLVM's code generation does not), so the next test pins
    the guard itself."""
    import os

    env = dict(os.environ, REPLICATION_CACHE_DIR=str(tmp_path / "cache"))
    cmd = [sys.executable, "-m", "replication.running.simulate", "+experiment=circle", f"out_dir={tmp_path / 'out'}"]
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    t0 = time.time()
    while not list((tmp_path / "cache").rglob("*.nbc")) and time.time() - t0 < 60 and p.poll() is None:
        time.sleep(0.05)
    time.sleep(2.5)
    assert p.poll() is None, "the run ended before the interrupt: the test interrupted nothing"
    assert ctrl_c(p, 2.0, "during the first compilation") < 2.0
    assert p.returncode != 0
    assert not list((tmp_path / "out").rglob("result.npz")), "the interrupted run still wrote its result"


def test_compilation_guard_gives_sigint_its_default_action_only_while_compiling():
    """The mechanism behind the test above, which depends on when the signal lands: while a dispatcher
    has no compiled signature SIGINT takes the default action (ends the process), and Python's handler
    is back afterwards and whenever everything is compiled already."""
    import numba as nb

    from replication.engine.simulation import interruptible_compilation

    @nb.njit
    def fresh(a):
        return a + 1

    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with interruptible_compilation(fresh):
        assert signal.getsignal(signal.SIGINT) is signal.SIG_DFL
        fresh(1)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with interruptible_compilation(fresh):  # compiled now: Ctrl-C raises KeyboardInterrupt as usual
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_killed_rerun_of_a_sweep_keeps_every_earlier_result(tmp_path):
    """A rerun replaces each job's result when that job finishes and deletes nothing up front: SIGKILL
    shortly after the rerun's first job has finished leaves every job with a complete result file (the sweep
    used to clear every job's result.npz before running any)."""
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "seed=range(0,24)",
        "sim.laps=0.5",
        f"hydra.sweep.dir={tmp_path}",
    ]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    files = sorted(tmp_path.glob("*/result.npz"))
    assert len(files) == 24
    before = {f: f.stat().st_mtime_ns for f in files}
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < 120 and p.poll() is None:
        now = {f: f.stat().st_mtime_ns if f.exists() else None for f in files}
        if any(v != before[f] for f, v in now.items()):  # a job of the rerun has finished (or a file went)
            break
        time.sleep(0.01)
    p.kill()  # SIGKILL: no handler, no clean-up
    p.wait(timeout=30)
    replaced = [f for f in files if f.exists() and f.stat().st_mtime_ns != before[f]]
    assert len(replaced) < 24, "the rerun finished before the kill: the test killed nothing"
    missing = [f.parent.name for f in files if not f.exists()]
    assert not missing, f"the killed rerun lost {len(missing)} of 24 earlier results: {missing[:3]}"
    for f in files:
        SimResult.load(f)


def test_interrupt_during_warm_stops_its_processes_at_once(tmp_path):
    """Ctrl-C at a terminal reaches warm() and the two processes it compiles in (one process group): all end
    within 2 s, mid-compilation, however numba's compiler treats KeyboardInterrupt."""
    import os

    env = dict(os.environ, REPLICATION_CACHE_DIR=str(tmp_path / "cache"))
    cmd = [sys.executable, "-m", "replication.running.batch", "--warm"]
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stderr=subprocess.PIPE, start_new_session=True)
    t0 = time.time()
    while not list((tmp_path / "cache").rglob("*.nbc")) and time.time() - t0 < 60 and p.poll() is None:
        time.sleep(0.05)
    time.sleep(2.0)
    assert p.poll() is None, "warm ended before the interrupt: the test interrupted nothing"
    os.killpg(p.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole foreground group
    t0 = time.time()
    while time.time() - t0 < 2.0:
        p.poll()  # reaps warm's own process (a zombie still counts as a member of its group)
        try:
            os.killpg(p.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        os.killpg(p.pid, signal.SIGKILL)
        pytest.fail("a process of warm() was still running 2 s after Ctrl-C")
    assert p.wait(1) != 0
