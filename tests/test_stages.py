"""The stage report of ``make bench`` (replication/stages.py): a recipe's command records its wall time in
the log the Makefile names (REPLICATION_STAGE_LOG), and the report sums the newest line of each command
by stage."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

from replication import stages

ROOT = Path(__file__).resolve().parents[1]


def test_a_command_records_its_wall_time(tmp_path):
    log = tmp_path / "stages.tsv"
    env = dict(os.environ, REPLICATION_STAGE_LOG=str(log), PYTHONPATH=str(ROOT))
    subprocess.run([sys.executable, "-m", "replication.stages", "--log", str(log)], env=env, capture_output=True)
    subprocess.run(
        [sys.executable, "-m", "replication.running.batch", "--warm"], env=env, check=True, capture_output=True
    )
    lines = [line.split("\t") for line in log.read_text().splitlines()]
    assert [parts[2:] for parts in lines] == [
        ["replication.stages", f"--log {log}"],
        ["replication.running.batch", "--warm"],
    ]
    assert all(float(parts[1]) > 0 for parts in lines)


def test_the_report_sums_the_newest_line_of_each_command_by_stage(tmp_path):
    log = tmp_path / "stages.tsv"
    rows = [
        ("2026-01-01T00:00:00", "99.0", "replication.analysis.search", ""),  # replaced by the newer line below
        ("2026-01-01T00:01:00", "2.0", "replication.analysis.search", ""),
        (
            "2026-01-01T00:01:00",
            "3.0",
            "replication.running.batch",
            "--experiment rms reading=digital_1khz out_dir=results/digital_1khz/runs",
        ),
        ("2026-01-01T00:01:00", "1.5", "replication.running.simulate", "-m +study=eps hydra/launcher=batch"),
        ("2026-01-01T00:02:00", "2.5", "replication.running.simulate", "-m +study=step hydra/launcher=batch"),
        ("2026-01-01T00:02:00", "77.0", "replication.bench", ""),  # the report's own commands are left out
        ("cut",),
    ]
    log.write_text("".join("\t".join(r) + "\n" for r in rows))
    out = io.StringIO()
    assert stages.report(log, out) == 0
    text = out.getvalue()
    assert "reading search                        2.0 s" in text
    assert "digital (54 runs at 1 kHz)            3.0 s" in text
    assert "studies (Hydra multiruns)             4.0 s" in text and "(2 command(s)" in text
    assert "99.0" not in text and "77.0" not in text
    assert "sum (overlaps under make -j2)" in text and text.rstrip().endswith(" 9.0 s")


def test_no_log_says_so(tmp_path):
    out = io.StringIO()
    assert stages.report(tmp_path / "none.tsv", out) == 1
    assert "run make first" in out.getvalue()
