"""A user's own sweep tabulated in one command (it once took a hand-written loop over SimResult.load):
``python -m replication summarize <sweep folder>`` writes a CSV of every job and prints a table of its
swept values and metrics, and ``--plot METRIC KEY`` draws one metric against one swept key by strategy."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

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
    assert f"{ok.RMS_xy.iloc[0]:.5g}" in out and "12 jobs, 6 failed" in out
    assert (sweep / "summary_RMS_xy.png").stat().st_size > 0 and (sweep / "summary_RMS_xy.pdf").exists()


@pytest.mark.parametrize("what", ["empty folder", "not a folder"])
def test_summarize_refuses_bad_input_with_one_line_and_exit_2(tmp_path, capsys, what):
    from replication.reporting.summarize import main

    target = tmp_path if what == "empty folder" else tmp_path / "missing"
    assert main([str(target)]) == 2, what
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and len(err.splitlines()) == 1, (what, err)
    assert ("no job folders" if what == "empty folder" else "is not a folder") in err, (what, err)
