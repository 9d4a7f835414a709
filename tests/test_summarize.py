"""A user's own sweep tabulated in one command (it once took a hand-written loop over SimResult.load):
``python -m replication summarize <sweep folder>`` writes a CSV of every job and prints a table of its
swept values and metrics, and ``--plot METRIC KEY`` draws one metric against one swept key, a line per
controller found and per value of any other varying key; the folder is checked against what its last sweep
asked (its jobs.json)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_summarize_tabulates_and_draws_a_t2_sweep(tmp_path, capsys):
    sweep = tmp_path / "t2"
    cmd = [sys.executable, "-m", "replication", "simulate", "-m", "controller.kinematic.T2=1,2,4"]
    cmd += ["trajectory=circle,square", "controller=proposed,group1", "sim.laps=0.05", f"out_dir={sweep}"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 3, done.stderr[-2000:]  # group1's kinematic law has no T2: those jobs fail
    from replication.reporting.summarize import main

    assert main([str(sweep), "--plot", "RMS_xy", "controller.kinematic.T2"]) == 0
    out = capsys.readouterr().out
    df = pd.read_csv(sweep / "summary.csv")
    assert len(df) == 12 and (df.status == "ok").sum() == 6, df[["job", "status"]]
    assert {"controller.kinematic.T2", "RMS_xy", "RMS_theta", "strategy", "trajectory_name"} <= set(df.columns)
    ok = df[df.status == "ok"]
    assert sorted(ok["controller.kinematic.T2"]) == [1, 1, 2, 2, 4, 4] and (ok.RMS_xy > 0).all()
    assert out.startswith("set for every job: ") and "sim.laps=0.05" in out.splitlines()[0], out
    header = out.splitlines()[1]
    assert "controller.kinematic.T2" in header and "RMS_xy" in header and "reason" in header, out
    assert f"{ok.RMS_xy.iloc[0]:.5g}" in out and "12 jobs (of 12 asked), 6 failed" in out
    assert (sweep / "summary_RMS_xy.png").stat().st_size > 0 and (sweep / "summary_RMS_xy.pdf").exists()


@pytest.mark.parametrize("what", ["empty folder", "not a folder"])
def test_summarize_refuses_bad_input_with_one_line_and_exit_2(tmp_path, capsys, what):
    from replication.reporting.summarize import main

    target = tmp_path if what == "empty folder" else tmp_path / "missing"
    assert main([str(target)]) == 2, what
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and len(err.splitlines()) == 1, (what, err)
    assert ("no job folders" if what == "empty folder" else "is not a folder") in err, (what, err)


LAPS = "sim.laps=0.002"


def _sweep(capsys, folder: Path, *overrides: str) -> None:
    """A sweep in this process (the batch launcher), into ``folder``."""
    from replication.running.simulate import main

    assert main(["-m", *overrides, LAPS, f"hydra.sweep.dir={folder}"]) == 0
    capsys.readouterr()


def _summarize(capsys, *args) -> tuple[int, str, str]:
    from replication.reporting.summarize import main

    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_a_key_only_some_jobs_set_is_a_column_and_a_reused_folder_is_warned_about(tmp_path, capsys):
    """Two sweeps into one folder, the second setting speed_level=0: it said "set for every job:
    speed_level=0" (pandas 3's string dtype keeps NaN out of nunique) and hid the column."""
    _sweep(capsys, tmp_path, "neso=false,true")
    _sweep(capsys, tmp_path, "neso=false,true", "speed_level=0")
    code, out, err = _summarize(capsys, tmp_path)
    assert code == 0, err
    first, header = out.splitlines()[:2]
    assert "speed_level" not in first and "speed_level" in header and "asked" in header, out
    assert "sim.laps=0.002" in first, first
    assert "warning: 2 folders are no job of the last sweep into this folder" in err, err
    assert "4 jobs (of 2 asked)" in out, out
    df = pd.read_csv(tmp_path / "summary.csv")
    assert sorted(df.asked) == [False, False, True, True], df[["job", "asked"]]


def test_a_sweep_that_did_not_finish_is_warned_about(tmp_path, capsys):
    import shutil

    _sweep(capsys, tmp_path, "seed=1,2,3")
    code, out, err = _summarize(capsys, tmp_path)
    assert code == 0 and "warning" not in err, err
    shutil.rmtree(next(p for p in tmp_path.iterdir() if p.is_dir() and "seed=2" in p.name))
    (tmp_path / "seed=3_stopped").mkdir()
    code, out, err = _summarize(capsys, tmp_path)
    assert "1 of the 3 jobs asked have no outcome here (e.g. seed=2 sim.laps=0.002)" in err, err
    assert "1 job folders have no result.npz or failed.json (e.g. seed=3_stopped)" in err, err


def test_a_folder_without_a_sweep_record_says_it_was_not_checked(tmp_path, capsys):
    from replication.running.simulate import main

    assert main([LAPS, f"out_dir={tmp_path}"]) == 0
    capsys.readouterr()
    code, out, err = _summarize(capsys, tmp_path)
    assert code == 0 and "no sweep record (jobs.json): not checked" in err, err


def _table(rows, swept):
    df = pd.DataFrame(rows)
    df.attrs["swept"] = {k: {"default": None} for k in swept}
    return df


def test_the_plot_draws_a_line_per_controller_found(monkeypatch):
    """A sweep of group1 and a controller the paper does not have drew one line (the paper's three only)."""
    from replication import style
    from replication.reporting.summarize import controllers, plot

    monkeypatch.setitem(style.LINES, "mine", ("Mine (new)", "#7570b3", "-"))
    rows = [
        {"strategy": c, "trajectory_name": "circle", "status": "ok", "k": k, "RMS_xy": k * (1 + (c == "mine"))}
        for c in ("mine", "group1")
        for k in (1.0, 2.0, 3.0)
    ]
    df = _table(rows, ["k", "controller"])
    assert controllers(df) == ["group1", "mine"]
    fig = plot(df, "RMS_xy", "k")
    drawn = [ln for ax in fig.axes for ln in ax.get_lines() if len(ln.get_xdata()) == 3]
    assert sorted(ln.get_label() for ln in drawn) == ["Group 1 (FTNFTSMC)", "Mine (new)"], drawn


def test_the_plot_draws_a_line_per_value_of_another_varying_key():
    """Two swept keys: a line per strategy and value of the other key, by marker (it drew one sawtooth line
    through the other key's values)."""
    from replication.reporting.summarize import plot
    from replication.style import FACTOR_MARKERS

    rows = [
        {"strategy": "proposed", "trajectory_name": "circle", "status": "ok", "a": a, "b": b, "RMS_xy": a * b}
        for a in (1.0, 2.0, 4.0)
        for b in (10.0, 20.0)
    ]
    fig = plot(_table(rows, ["a", "b"]), "RMS_xy", "a")
    drawn = [ln for ax in fig.axes for ln in ax.get_lines() if len(ln.get_xdata()) == 3]
    assert len(drawn) == 2 and {ln.get_marker() for ln in drawn} == set(FACTOR_MARKERS[:2]), drawn
    for ln in drawn:
        y = np.asarray(ln.get_ydata())
        assert (np.diff(y) > 0).all(), y  # each line monotone: no sawtooth through the values of b
    labels = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"b = 10.0", "b = 20.0"} <= labels, labels


def test_a_folder_that_cannot_be_written_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch):
    from replication.reporting import summarize

    _sweep(capsys, tmp_path, "seed=1,2")

    def read_only(path, text):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(summarize, "write_text", read_only)
    code, out, err = _summarize(capsys, tmp_path)
    assert code == 2 and err.startswith("error: cannot write") and len(err.strip().splitlines()) == 1, err
    assert "summary.csv" in err and "--csv" in err, err
