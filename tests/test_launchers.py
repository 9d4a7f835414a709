"""The project's Hydra launchers and sweeper: hydra/launcher=batch (in-process threads, the default) and
batch_slurm (chunks of jobs per array task, here on submitit's local cluster) write per job exactly what
the joblib launcher's jobs write, bit for bit; a job that does not compose or validate becomes its own
failed.json while the rest of the sweep runs."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from replication.analysis.studies.common import collect

pytestmark = pytest.mark.slow  # see pyproject.toml: make test leaves these out, make test-all (CI) runs them

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ["+study=eps", "controller.kinematic.eps=0.3,0.5", "trajectory=circle,square", "sim.laps=0.02"]


def _multirun(tmp: Path, name: str, *extra: str) -> Path:
    out = tmp / name
    cmd = [sys.executable, "-m", "replication.running.simulate", "-m", *SWEEP, f"hydra.sweep.dir={out}", *extra]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    return out


def _files(root: Path) -> dict[str, dict]:
    out = {}
    for f in sorted(root.rglob("result.npz")):
        with np.load(f) as z:
            out[str(f.parent.relative_to(root))] = {k: z[k].tobytes() for k in z.files}
    return out


@pytest.fixture(scope="module")
def joblib_run(tmp_path_factory):
    return _files(_multirun(tmp_path_factory.mktemp("sweeps"), "joblib", "hydra/launcher=local"))


@pytest.mark.parametrize("launcher", ["batch", "batch_slurm"])
def test_launcher_writes_what_joblib_writes(tmp_path, joblib_run, launcher):
    extra = [f"hydra/launcher={launcher}"]
    if launcher == "batch_slurm":
        extra += ["hydra.launcher.cluster=local", "hydra.launcher.chunk_size=3", "hydra.launcher.workers=1"]
    got = _files(_multirun(tmp_path, launcher, *extra))
    assert sorted(got) == sorted(joblib_run) and len(got) == 4, (sorted(got), sorted(joblib_run))
    for job in got:
        assert got[job] == joblib_run[job], f"{launcher}: {job} differs from the joblib launcher's file"
    if launcher == "batch_slurm":  # 4 jobs in chunks of 3: two array tasks
        logs = list((tmp_path / launcher / ".submitit").rglob("*_result.pkl"))
        assert len(logs) == 2, logs


def test_a_job_that_does_not_compose_fails_alone(tmp_path):
    """speed_level=5 does not resolve (three speeds per path): those jobs get failed.json, the rest run."""
    out = tmp_path / "bad"
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "speed_level=1,5",
        "controller=proposed,group1",
        "sim.laps=0.02",
        f"hydra.sweep.dir={out}",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 3, (done.returncode, done.stderr[-2000:])  # 3: some jobs failed
    df = collect(out)
    assert len(df) == 4 and (df.status == "ok").sum() == 2, df[["job", "status"]]
    assert df[df.status == "failed"].job.str.contains("speed_level=5").all()
    assert "2 ok, 2 failed" in done.stdout, done.stdout[-500:]


def test_the_joblib_launcher_says_when_a_job_failed_or_every_job_was_refused(tmp_path):
    """It exited 0 when a job diverged, and when every job was refused (README: 3 and 2)."""
    base = [sys.executable, "-m", "replication.running.simulate", "-m", "hydra/launcher=local"]
    cmd = [*base, "+study=step", "sim.step=2e-3,1e-3", "controller=group1", "trajectory=circle", "sim.laps=0.02"]
    done = subprocess.run([*cmd, f"hydra.sweep.dir={tmp_path / 'diverged'}"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 3, (done.returncode, done.stderr[-2000:])
    assert "1 ok, 1 failed" in done.stdout and "SimulationDiverged" in done.stdout, done.stdout[-1000:]
    cell = tmp_path / "results" / "runs" / "circle_group1_v1.0_nesoFalse"
    cmd = [*base, "seed=1,2", "controller=group1", "trajectory=circle", "speed_level=2", "neso=false"]
    cmd += ["sim.laps=0.01", "hydra.sweep.dir=results/runs", f"hydra.sweep.subdir={cell.name}"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, env=env)
    assert done.returncode == 2, (done.returncode, done.stderr[-2000:])
    assert "table cell" in done.stderr and not list((tmp_path / "results").rglob("result.npz")), done.stderr[-1000:]


@pytest.mark.parametrize("subdir", ["${hydra.job.num}", "job${hydra:job.num}"])
@pytest.mark.parametrize("launcher", ["batch", "batch_slurm", "local"])
def test_hydra_s_job_interpolations_work_in_every_launcher(tmp_path, launcher, subdir):
    """Hydra's default subdir ${hydra.job.num}, the resolver form ${hydra:job.num}, and a run value that reads
    it (seed=${hydra:job.num}): each job in its numbered folder with its number as its seed, exit 0."""
    from replication.engine.result import SimResult

    out = tmp_path / launcher
    cmd = [sys.executable, "-m", "replication.running.simulate", "-m", "controller=proposed,group1", "sim.laps=0.01"]
    cmd += ["seed=${hydra:job.num}", f"hydra.sweep.subdir={subdir}", f"hydra.sweep.dir={out}"]
    cmd += [f"hydra/launcher={launcher}"]
    if launcher == "batch_slurm":
        cmd += ["hydra.launcher.cluster=local", "hydra.launcher.workers=1"]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    prefix = subdir.partition("$")[0]
    assert sorted(p.name for p in out.iterdir() if p.is_dir() and not p.name.startswith(".")) == [
        f"{prefix}0",
        f"{prefix}1",
    ]
    for num, controller in enumerate(["proposed", "group1"]):
        res = SimResult.load(out / f"{prefix}{num}" / "result.npz")
        assert (res.config["seed"], res.config["controller"]["name"]) == (num, controller), res.config["seed"]
