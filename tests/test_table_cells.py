"""Only the default configuration writes the table cells of results/runs, and a table cell records the
reading and the overrides it was made with; the readers of table cells refuse a cell of results/runs that
is not the default reading's, and a folder whose cells were made with different configurations, naming the
file and the difference (once `batch --experiment circle reading=literal` replaced the 18 circle
cells and `make tables` printed the literal reading's numbers as "ours (default)")."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from replication.engine.result import TABLE_RECORD, SimResult, default_record, load_cell, run_file
from replication.paper import STRATEGIES

ROOT = Path(__file__).resolve().parent.parent
CELL = ("circle", "proposed", 0.5, True)


def _batch(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """``python -m replication batch`` of this tree, from the folder ``cwd`` (its out_dir's base)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "replication", "batch", *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


def _refused(done: subprocess.CompletedProcess, *fragments: str) -> None:
    err = done.stderr.strip()
    assert done.returncode == 2, (done.returncode, err[-1500:])
    assert "Traceback" not in err and len(err.splitlines()) == 1, err[-1500:]
    for f in fragments:
        assert f in err, (f, err)


def test_the_table_runner_with_overrides_does_not_write_the_default_cells(tmp_path):
    """Run from tmp_path, the default out_dir results/runs is tmp_path/results/runs: nothing may land there."""
    _refused(_batch("--experiment", "circle", "reading=literal", "sim.laps=0.01", cwd=tmp_path), "out_dir=")
    assert not (tmp_path / "results").exists() or not list((tmp_path / "results").rglob("result.npz"))


def test_the_table_runner_with_overrides_refuses_the_repository_s_cells_from_another_folder(
    tmp_path, monkeypatch, capsys
):
    """From another working folder, out_dir naming the repository's results/runs (here tmp_path/repo
    stands for it) is refused as the working folder's is: the readers would refuse those cells later, after
    the table runner had replaced the default reading's."""
    from replication.running import batch

    repo, elsewhere = tmp_path / "repo", tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.setattr(batch, "ROOT", repo, raising=False)
    monkeypatch.chdir(elsewhere)
    overrides = ["sim.laps=0.01", f"out_dir={repo}/results/runs"]
    with pytest.raises(SystemExit) as stop:
        batch.table_configs(overrides, "circle")
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "out_dir=<another folder>" in err, (overrides, stop.value.code, err)


@pytest.mark.parametrize("subdir", ["${run_name}", "circle_group1_v1.0_nesoFalse"])
def test_a_sweep_never_replaces_a_table_cell(tmp_path, subdir):
    """A sweep whose job folder is a table cell's (hydra.sweep.dir=results/runs with a subdir naming the
    cell) is refused before it writes: it replaced the default reading's cell, which the readers then
    refused as "written by a sweep" (the cell lost)."""
    cell = tmp_path / "results" / "runs" / ("circle_proposed_v0.5_nesoTrue" if "$" in subdir else subdir)
    cell.mkdir(parents=True)
    (cell / "result.npz").write_bytes(b"the table runner's cell")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "replication", "simulate", "-m", "seed=1", "sim.laps=0.01"]
    cmd += ["hydra.sweep.dir=results/runs", f"hydra.sweep.subdir={subdir}"]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, env=env, timeout=600)
    _refused(done, "table cell", cell.name, "hydra.sweep.dir=")
    assert (cell / "result.npz").read_bytes() == b"the table runner's cell", (subdir, sorted(cell.iterdir()))
    assert sorted(p.name for p in cell.iterdir()) == ["result.npz"], (subdir, sorted(cell.iterdir()))


@pytest.mark.parametrize(
    "overrides,fragments",
    [
        # the first job of the experiment's sweep of ${strategies:} (the paper's, in paper.STRATEGIES' order)
        (["controller.kinematic.T2=3"], ["controller.kinematic.T2", "allowed keys", f"controller={STRATEGIES[0]}"]),
        (["neso=true"], ["two runs", f"circle_{STRATEGIES[0]}_v0.25_nesoTrue"]),
        (["seed=é"], ["cannot parse"]),
        (["out_dir="], ["'out_dir' is empty"]),
    ],
    ids=["key-of-another-law", "one-cell-twice", "grammar", "empty-out_dir"],
)
def test_bad_input_to_the_table_runner_is_one_line_and_exit_2(tmp_path, overrides, fragments):
    out = [] if any(o.startswith("out_dir=") for o in overrides) else [f"out_dir={tmp_path / 'x'}"]
    _refused(_batch("--experiment", "circle", *overrides, *out, cwd=tmp_path), *fragments)
    assert not list(tmp_path.rglob("result.npz"))


def _cell(root: Path, record: dict | None, cell=CELL) -> Path:
    path, strategy, speed, neso = cell
    config = {"trajectory": {"name": path}, "controller": {"name": strategy}, "speed": speed, "neso": neso}
    if record is not None:
        config[TABLE_RECORD] = record
    return SimResult({"t": np.zeros(3)}, {"RMS_xy": 1.0}, config).save(run_file(root, *cell))


def test_a_default_cell_is_read(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _cell(Path("results/runs"), default_record())
    assert load_cell("results/runs", *CELL).metrics["RMS_xy"] == 1.0


@pytest.mark.parametrize(
    "change,named",
    [
        ({"reading": {"vc_form": "printed"}, "overrides": ["reading=literal"]}, "reading.vc_form = 'printed'"),
        ({"overrides": ["sim.step=5e-4"]}, "overrides sim.step=5e-4"),
        (None, "no record of the table runner's reading"),
    ],
    ids=["literal-reading", "an-override", "no-record"],
)
def test_a_cell_of_results_runs_not_made_with_the_default_reading_is_refused(tmp_path, monkeypatch, change, named):
    monkeypatch.chdir(tmp_path)
    record = None
    if change is not None:
        record = default_record()
        record = {"reading": {**record["reading"], **change.get("reading", {})}, "overrides": change["overrides"]}
    f = _cell(Path("results/runs"), record)
    with pytest.raises(SystemExit) as info:
        load_cell("results/runs", *CELL)
    msg = str(info.value)
    assert str(f) in msg and named in msg and "make results" in msg, msg


def test_a_folder_of_cells_made_with_different_configurations_is_refused(tmp_path):
    """Another folder (the digital protocol's, a user's reading) holds one configuration: any, but one."""
    literal = {**default_record(), "overrides": ["reading=literal"]}
    _cell(tmp_path, literal)
    assert load_cell(tmp_path, *CELL).metrics["RMS_xy"] == 1.0
    other = ("eight", "proposed", 0.5, True)
    _cell(tmp_path / "mixed", literal)
    _cell(tmp_path / "mixed", {**default_record(), "overrides": ["reading=digital_1khz"]}, other)
    with pytest.raises(SystemExit) as info:
        load_cell(tmp_path / "mixed", *CELL)
    assert "different configurations" in str(info.value) and "reading=digital_1khz" in str(info.value)


def test_a_truncated_result_file_is_named_in_one_line(tmp_path):
    f = _cell(tmp_path, default_record())
    f.write_bytes(f.read_bytes()[:100])
    with pytest.raises(SystemExit) as info:
        load_cell(tmp_path, *CELL)
    msg = str(info.value)
    assert str(f) in msg and "make results" in msg and "\n" not in msg, msg
    with pytest.raises(SystemExit) as info:
        SimResult.load(f)
    assert str(f) in str(info.value) and "delete it" in str(info.value)


@pytest.mark.slow
def test_the_table_runner_records_the_reading_and_overrides_of_each_cell(tmp_path):
    done = _batch("--experiment", "circle", "reading=literal", "sim.laps=0.01", f"out_dir={tmp_path}", cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    files = sorted(tmp_path.glob("*/result.npz"))
    assert len(files) == 18
    rec = SimResult.load(files[0]).config[TABLE_RECORD]
    assert rec["overrides"] == ["reading=literal", "sim.laps=0.01"]
    assert rec["reading"]["vc_form"] == "printed" and rec["reading"]["aitsmc_surface"] == "printed"
    assert load_cell(tmp_path, *CELL).config[TABLE_RECORD] == rec


def test_the_rebuild_hint_names_the_stamp_of_a_stamped_run_folder(tmp_path):
    """make remakes a table cell by itself, but a folder it marks done (half-step, 1 kHz, digital) only
    without its stamp: the hint for a bad file there must say to delete the stamp, or the user loops."""
    from replication.engine.result import REBUILD, rebuild_hint

    stamped = tmp_path / "results" / "hirate_halfstep"
    (stamped / "runs" / "cell").mkdir(parents=True)
    (stamped / ".done").write_text("")
    hint = rebuild_hint(stamped / "runs" / "cell" / "result.npz")
    assert str(stamped / ".done") in hint and "make all" in hint, hint
    plain = tmp_path / "results" / "runs" / "cell"
    plain.mkdir(parents=True)
    assert rebuild_hint(plain / "result.npz") == REBUILD


def _batch_main(capsys, *args: str) -> tuple[int, str, str]:
    """batch.main in this process: (exit status, stdout, stderr)."""
    from replication.running import batch

    try:
        code = batch.main(list(args))
    except SystemExit as stop:
        code = stop.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_table_runner_refuses_when_no_run_is_a_table_cell(tmp_path, capsys):
    """``batch --experiment circle speed=0.7`` printed nothing, wrote nothing and exited 0."""
    code, out, err = _batch_main(capsys, "--experiment", "circle", "speed=0.7", f"out_dir={tmp_path}")
    assert code == 2 and len(err.strip().splitlines()) == 1, (code, err)
    assert "none of the 18 runs" in err and "speed 0.7 m/s is none of the paper's on the circle" in err, err
    assert not list(tmp_path.rglob("result.npz"))


def test_the_table_runner_says_what_it_drops_and_why(tmp_path, capsys):
    """``trajectory.speeds=[0.3,0.5,1.0]`` wrote 12 of the 18 runs without a word about the other 6."""
    code, out, err = _batch_main(
        capsys, "--experiment", "circle", "trajectory.speeds=[0.3,0.5,1.0]", "sim.laps=0.002", f"out_dir={tmp_path}"
    )
    assert code == 0, err
    assert len(list(tmp_path.glob("*/result.npz"))) == 12
    assert "6 of the 18 runs" in err and "speed 0.3 m/s is none of the paper's on the circle (0.25, 0.5, 1)" in err, err
    import re

    lines = out.splitlines()  # one line per cell, whole: two threads' print()s glued theirs together
    assert len(lines) == 12 and all(re.fullmatch(r"\S+ +RMS_xy = [\d.]+  RMS_theta = [\d.]+", x) for x in lines), out


def test_the_default_cells_are_refused_when_conf_no_longer_makes_every_one(tmp_path, monkeypatch, capsys):
    """An edit of a path's speeds in conf/: the default table cells the conf no longer makes were never
    rewritten (make reran forever, Figure 4 read the stale ones).  Here the paper asks for a cell conf does
    not make (a speed of 0.3 m/s on the circle), as after such an edit."""
    from replication.running import batch

    extra, cells = ("circle", "proposed", 0.3, True), batch.paper_cells()
    monkeypatch.setattr(batch, "paper_cells", lambda: [*cells, extra])
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        batch.table_cells([], "circle")
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "1 cells of Tables 3-8 are not run" in err and "0.3 m/s" in err, err
