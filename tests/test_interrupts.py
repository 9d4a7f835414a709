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

from replication.result import SimResult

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
    cmd = [sys.executable, "-m", "replication.batch", "--experiment", "circle", f"out_dir={tmp_path}", "sim.laps=6"]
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
        "replication.simulate",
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
