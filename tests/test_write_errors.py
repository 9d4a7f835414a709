"""What cannot be written, or would be written in the wrong place, is one line and exit status 2, never a
traceback (a full disk gave 70-80 lines and stopped the sweep at its first failed write; a read-only tree
gave summarize, plot_run and aggregate a traceback; a dangling out_dir symlink said "File exists";
``run_name=../x`` wrote outside out_dir); a failed job's folder says why it has nothing to draw."""

from __future__ import annotations

import errno
import json

import numpy as np
import pytest

LAPS = "sim.laps=0.002"


@pytest.fixture
def full_disk(monkeypatch):
    """Every result file's write fails as on a full disk."""

    def no_space(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez", no_space)


def _one_error_line(err: str, *said: str) -> None:
    lines = [line for line in err.splitlines() if line.strip() and not line.startswith("[")]  # not progress
    assert "Traceback" not in err and len(lines) == 1 and lines[0].startswith("error: "), err[-2000:]
    assert all(s in lines[0] for s in said), (said, lines[0])


def test_a_full_disk_is_one_line_in_the_table_runner(tmp_path, full_disk, capsys):
    from replication.running.batch import main

    assert main(["--experiment", "circle", LAPS, f"out_dir={tmp_path}"]) == 2
    _one_error_line(capsys.readouterr().err, "cannot write", "result.npz", "No space left on device")


@pytest.mark.parametrize("sweep", [False, True], ids=["single run", "sweep"])
def test_a_full_disk_is_one_line_in_a_run_and_a_sweep(tmp_path, full_disk, capsys, sweep):
    from replication.running.simulate import main

    args = ["-m", "seed=1,2", LAPS, f"hydra.sweep.dir={tmp_path}"] if sweep else [LAPS, f"out_dir={tmp_path}"]
    try:
        code = main(args)
    except SystemExit as stop:  # a single run exits from inside Hydra's job runner, as for bad input
        code = stop.code
    assert code == 2
    _one_error_line(capsys.readouterr().err, "cannot write", "result.npz", "No space left on device", "rerun")


def test_a_dangling_out_dir_link_is_named(tmp_path, capsys):
    from replication.running.simulate import main

    link = tmp_path / "runs"
    link.symlink_to(tmp_path / "gone")
    with pytest.raises(SystemExit) as stop:
        main([LAPS, f"out_dir={link}"])
    assert stop.value.code == 2
    _one_error_line(capsys.readouterr().err, "symbolic link", "gone", "does not exist")


def test_a_run_name_that_climbs_out_of_out_dir_is_refused(tmp_path, capsys, monkeypatch):
    from replication.running import batch, simulate

    monkeypatch.chdir(tmp_path)
    out = f"out_dir={tmp_path / 'out'}"
    with pytest.raises(SystemExit) as stop:
        simulate.main([LAPS, "run_name=../escaped", out])
    assert stop.value.code == 2
    _one_error_line(capsys.readouterr().err, "'run_name' = '../escaped'", "one folder name")
    with pytest.raises(SystemExit) as stop:
        batch.table_configs([LAPS, "run_name=../escaped", out], "circle")
    assert stop.value.code == 2 and "one folder name" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:  # every job fails, named; nothing lands outside the sweep folder
        simulate.main(["-m", "seed=1,2", LAPS, "run_name=../../escaped", f"hydra.sweep.dir={tmp_path / 'sw' / 'a'}"])
    assert stop.value.code == 3
    failed = sorted((tmp_path / "sw" / "a").glob("*/failed.json"))
    assert len(failed) == 2 and "outside hydra.sweep.dir" in json.loads(failed[0].read_text())["reason"], failed
    assert not list(tmp_path.rglob("result.npz")) and not (tmp_path / "escaped").exists()


def test_plot_run_of_a_failed_job_says_why_and_a_folder_it_cannot_write_is_one_line(tmp_path, capsys, monkeypatch):
    from replication.reporting import plot_run
    from replication.running.compose import compose_all
    from replication.running.simulate import run

    job = tmp_path / "job"
    job.mkdir()
    (job / "failed.json").write_text(json.dumps({"error": "SimulationDiverged", "reason": "diverged at t = 2 s"}))
    assert plot_run.main([str(job)]) == 2
    _one_error_line(capsys.readouterr().err, "the run failed", "SimulationDiverged", "diverged at t = 2 s")
    run(compose_all([[LAPS]])[0]).save(tmp_path / "ok" / "result.npz")

    def read_only(*args, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied", str(tmp_path / "ok" / "run.pdf"))

    monkeypatch.setattr(plot_run, "save_figure", read_only)
    assert plot_run.main([str(tmp_path / "ok")]) == 2
    _one_error_line(capsys.readouterr().err, "cannot write", "run.pdf", "Permission denied", "--out")


def test_aggregate_into_a_folder_it_cannot_write_is_one_line(tmp_path, capsys, monkeypatch):
    from replication.analysis.studies import aggregate

    def read_only(*args, **kwargs):
        raise PermissionError(errno.EROFS, "Read-only file system", str(tmp_path / "eps.csv"))

    monkeypatch.setattr(aggregate, "aggregate", read_only)
    assert aggregate.main(["eps", "--root", str(tmp_path)]) == 2
    _one_error_line(capsys.readouterr().err, "cannot write", "eps.csv", "Read-only file system", "--root")
