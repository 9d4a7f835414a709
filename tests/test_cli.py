"""The command line's exit statuses and messages: every configuration error, Hydra's own
included, is one line and exit status 2 before any simulation; a sweep is checked before its first job
(one study per sweep, a usable folder, a size limit with the job count and disk need, the launcher's
settings); long job folder names are cut with a hash; a single run under the lumped entry says what the
disturbance is."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from replication.layout import controllers

ROOT = Path(__file__).resolve().parent.parent
LONG = "x" * 300


def _cli(*args: str, cwd: Path = ROOT, timeout: float = 600) -> subprocess.CompletedProcess:
    """``python -m replication simulate`` of this tree (PYTHONPATH: also from another working folder)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "replication", "simulate", *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env, timeout=timeout)


def _one_line(done: subprocess.CompletedProcess, *fragments: str) -> None:
    err = done.stderr.strip()
    assert done.returncode == 2, (done.returncode, err[-1500:])
    assert "Traceback" not in err and len(err.splitlines()) == 1 and err.startswith("error: "), err[-1500:]
    for f in fragments:
        assert f in err, (f, err)


SINGLE = [  # (overrides, fragments of the one line)
    (["controller=pid"], ["controller/pid", ", ".join(controllers())]),
    (["hydra/launcher=nope"], ["hydra/launcher/nope", "batch"]),
    (["+speed=3"], ["speed"]),
    (["seed=é"], ["cannot parse", "quote"]),
    (["trajectory=square", "trajectory.radius=3"], ["trajectory.radius", "allowed keys under 'trajectory'"]),
    (["out_dir="], ["'out_dir' is empty"]),
    (["hydra.run.dir="], ["'hydra.run.dir' is empty"]),
    (["hydra.run.dir=/tmp/a_folder", "out_dir=/tmp/another"], ["hydra.run.dir", "out_dir", "disagree"]),
    ([f"out_dir=/tmp/{LONG}"], ["'out_dir'", "File name too long"]),
    (["~speed"], ["~speed deletes 'speed'", "'run_name' interpolates", "set speed="]),
]


@pytest.mark.parametrize("overrides,fragments", SINGLE[:2], ids=[" ".join(o) for o, _ in SINGLE[:2]])
def test_hydra_errors_of_a_single_run_are_one_line_and_exit_2(overrides, fragments, tmp_path):
    _one_line(_cli(*overrides, cwd=tmp_path), *fragments)
    assert not list(tmp_path.rglob("result.npz"))


@pytest.mark.slow
@pytest.mark.parametrize("overrides,fragments", SINGLE[2:], ids=[" ".join(o)[:40] for o, _ in SINGLE[2:]])
def test_configuration_errors_of_a_single_run_are_one_line_and_exit_2(overrides, fragments, tmp_path):
    done = _cli(*overrides, cwd=tmp_path)
    _one_line(done, *fragments)
    assert not list(tmp_path.rglob("result.npz")), "a refused run wrote a result (in the working folder?)"


SWEEP = [
    (["seed=é,1"], ["cannot parse"]),
    (["hydra/launcher=nope", "seed=1,2"], ["hydra/launcher/nope"]),
    (["seed=1,2", "hydra.launcher.workers=0"], ["hydra.launcher.workers", ">= 1"]),
    (["seed=1,2", "hydra.sweep.dir="], ["'hydra.sweep.dir' is empty"]),
    (["seed=1,2", "out_dir="], ["'out_dir' is empty"]),
    (["seed=1,2", f"hydra.sweep.dir=/tmp/{LONG}"], ["hydra.sweep.dir", "File name too long"]),
    (["+study=eps,step"], ["one study per sweep", "+study=eps", "+study=step"]),
    (["seed=range(0,100000)"], ["100,000 jobs", "GB", "hydra.sweeper.max_jobs=100000"]),
    (["seed=1,2", "sim.laps=0.01", "hydra.sweep.subdir=same"], ["would both write to"]),
]


@pytest.mark.slow
@pytest.mark.parametrize("overrides,fragments", SWEEP, ids=[" ".join(o)[:40] for o, _ in SWEEP])
def test_a_bad_sweep_is_refused_in_one_line_before_its_first_job(overrides, fragments, tmp_path):
    done = _cli("-m", *overrides, cwd=tmp_path)
    _one_line(done, *fragments)
    assert not list(tmp_path.rglob("result.npz")), "a job of a refused sweep ran"


def test_a_sweep_over_studies_by_glob_is_refused_naming_each_study(tmp_path):
    """``+study=glob(e*)`` is two studies: refused like ``+study=eps,step``, the matching studies named (it
    said "ConfigLoader is not set")."""
    done = _cli("-m", "+study=glob(e*)", cwd=tmp_path)
    _one_line(done, "one study per sweep", "`-m +study=edot_floor`", "`-m +study=eps`")
    assert not (tmp_path / "results").exists(), sorted(map(str, tmp_path.rglob("*")))[:10]


def test_a_key_the_path_lacks_gets_one_message_in_a_sweep_and_in_its_jobs(tmp_path):
    """trajectory.radius on the square, without +: the sweep's command line is refused with the message of
    a single run (it was Hydra's "use +trajectory.radius=3", which then failed every job), and a job of a
    sweep over paths that lacks the key records that message in its failed.json."""
    done = _cli("-m", "seed=0,1", "trajectory=square", "trajectory.radius=3", f"hydra.sweep.dir={tmp_path}")
    _one_line(done, "unknown config key 'trajectory.radius'", "allowed keys under 'trajectory'", "side")
    assert not list(tmp_path.rglob("result.npz"))
    from replication.running.compose import compose_all
    from replication.running.errors import job_error

    job = ["seed=0", "trajectory.radius=3", "trajectory=square"]
    with pytest.raises(Exception) as composed:
        compose_all([job])
    err = job_error(composed.value, job)
    assert "allowed keys under 'trajectory'" in str(err) and "side" in str(err), (job, type(err), str(err))


def test_a_key_the_controller_lacks_in_every_job_refuses_the_sweep(tmp_path):
    """controller.kinematic.T2 swept on group1 (which has no T2), no group swept: every job would fail the
    same way (it ran, exit 3, every job a failed.json); refused in one line before any job instead.  With the
    controller swept too, only group1's jobs fail."""
    done = _cli("-m", "seed=0,1", "controller=group1", "controller.kinematic.T2=1,2", f"hydra.sweep.dir={tmp_path}")
    _one_line(done, "unknown config key 'controller.kinematic.T2'", "kx, ky, ktheta", "every job")
    assert not list(tmp_path.rglob("*.json")) and not list(tmp_path.rglob("result.npz")), sorted(tmp_path.rglob("*"))
    mixed = _cli(
        "-m", "controller=group1,proposed", "controller.kinematic.T2=1", "sim.laps=0.01", f"hydra.sweep.dir={tmp_path}"
    )
    assert mixed.returncode == 3, (mixed.returncode, mixed.stderr[-1500:])
    assert len(list(tmp_path.rglob("result.npz"))) == 1 and len(list(tmp_path.rglob("failed.json"))) == 1


@pytest.mark.parametrize(
    "line",
    [
        "seed=range(0,10)",
        "seed=range(3,20,4)",
        "x=range(0,1,0.25)",
        "x=range(5,0,-1)",
        "x=range(5,5)",
        "x=shuffle(range(0,7))",
        "x=1,2,3",
        "x=7",
    ],
)
def test_a_sweep_parameter_is_counted_as_hydra_lists_it(line):
    """The size check counts a range without listing it; the count is the number of values Hydra sweeps."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    from replication.running.sweep import _size

    (o,) = OverridesParser.create().parse_overrides([line])
    listed = list(o.sweep_string_iterator()) if o.is_sweep_override() else [o.value()]
    n, first = _size(o)
    assert n == len(listed), (line, n, listed)
    assert not listed or float(first.split("=")[1]) in [float(v) for v in listed], (line, first, listed)


def test_a_sweep_of_a_billion_jobs_is_refused_at_once(tmp_path):
    """seed=range(0,1e9) was listed in full before the size check (20 s and 0.8 GB for 1e7 jobs; a
    billion would exhaust the memory): now refused in one line with the count, at once."""
    done = _cli("-m", "seed=range(0,1000000000)", f"hydra.sweep.dir={tmp_path}", timeout=120)
    _one_line(done, "1,000,000,000 jobs", "hydra.sweeper.max_jobs=1000000000")


@pytest.mark.slow
def test_long_job_names_end_in_a_hash_and_the_result_keeps_every_override(tmp_path):
    """14 overrides make a job folder name over 255 bytes: cut at 200 bytes with a hash of the whole."""
    keys = ["T1", "T2", "k1", "k2", "eps", "b7"]
    values = ["2.0", "2.0", "4.0", "8.0", "0.5", "0.01"]
    dyn = ["T3=0.5", "alpha=30.0", "beta=10.0", "c4=0.01", "sat_layer=0.05", "edot_floor=0.001", "q1=1.4"]
    overrides = [f"controller.kinematic.{k}={v}" for k, v in zip(keys, values)]
    overrides += [f"controller.dynamic.{d}" for d in dyn] + ["seed=1,2", "sim.laps=0.01"]
    done = _cli("-m", *overrides, f"hydra.sweep.dir={tmp_path}")
    assert done.returncode == 0, done.stderr[-2000:]
    files = sorted(tmp_path.rglob("result.npz"))
    assert len(files) == 2, files
    from replication.engine.result import SimResult

    for f in files:
        name = f.parent.name
        assert len(name.encode()) <= 200 and "~" in name, name
        recorded = SimResult.load(f).config["overrides"]
        assert len(recorded) == 15 and all(o in recorded for o in overrides if "," not in o), recorded


def test_a_single_run_under_the_lumped_entry_says_what_the_disturbance_is(tmp_path):
    done = _cli("sim.laps=0.01", f"out_dir={tmp_path}")
    assert done.returncode == 0, done.stderr[-2000:]
    assert "jerk level" in done.stdout and "disturbance.entry=force" in done.stdout, done.stdout
    forced = _cli("sim.laps=0.01", "disturbance.entry=force", f"out_dir={tmp_path}")
    assert forced.returncode == 0 and "jerk level" not in forced.stdout, forced.stdout


def test_the_help_says_what_mean_and_variance_are_under_each_entry():
    import typing

    from replication.engine.keys import ENTRY_MEANING
    from replication.model.disturbance import DisturbanceParams

    out = _cli("--help").stdout
    block = out[out.index("\ndisturbance:") : out.index("\ncommand_filter:")]
    assert set(ENTRY_MEANING) == set(typing.get_type_hints(DisturbanceParams)["entry"].__args__)
    for entry, meaning in ENTRY_MEANING.items():
        assert f"{entry:13s} {meaning}" in block, (entry, block)
    assert "mean and variance" in block and "jerk level" in block


@pytest.mark.slow
def test_ctrl_c_stops_a_sweep_of_100000_jobs_within_seconds_and_memory_stays_flat(tmp_path, ctrl_c):
    """The jobs are composed as they run: Ctrl-C lands in the composition or between runs and stops the
    sweep within a few seconds; the process stays far below the GBs that composing every job first took."""
    import time

    cmd = [sys.executable, "-m", "replication", "simulate", "-m", "seed=range(0,100000)", "sim.laps=0.01"]
    cmd += ["hydra.sweeper.max_jobs=100000", f"hydra.sweep.dir={tmp_path}"]
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while len(list(tmp_path.glob("*/result.npz"))) < 200 and time.time() - t0 < 240 and p.poll() is None:
        time.sleep(0.5)
    assert p.poll() is None, p.stderr.read()[-2000:]
    rss = int(
        next(
            line for line in Path(f"/proc/{p.pid}/status").read_text().splitlines() if line.startswith("VmHWM")
        ).split()[1]
    )
    stopped = ctrl_c(p, 10, "to the sweep of 100,000 jobs")
    err = p.stderr.read()
    assert p.returncode == 130 and "interrupted" in err and "Traceback" not in err, (p.returncode, err[-1500:])
    assert stopped < 5, f"stopped {stopped:.1f} s after Ctrl-C"
    assert rss < 1_500_000, f"peak memory {rss / 1e6:.2f} GB before the interrupt"
    assert not list(tmp_path.rglob("*.tmp"))
    for f in list(tmp_path.glob("*/result.npz"))[:20]:
        assert np.load(f)["t"].size > 0


def test_the_command_list_gives_each_command_s_first_sentence_whole():
    """`python -m replication` cut each description at the end of its docstring's first line, mid-sentence."""
    import ast

    from replication.__main__ import commands, summary
    from replication.imports import module_file

    for name, m in commands().items():
        doc = ast.get_docstring(ast.parse(module_file(m).read_text())) or ""
        first = doc.split("\n\n")[0]
        said = summary(doc)
        assert said and said[-1] in ".!?:" and " ".join(first.split()).startswith(said), (name, said)
    assert summary("Tabulate a sweep: one\nline and more. Then the rest.") == "Tabulate a sweep: one line and more."
