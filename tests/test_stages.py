"""The stage report of ``make bench`` (replication/stages.py): a recipe's command records its wall time in
the log the Makefile names (REPLICATION_STAGE_LOG) with its CPU time and its simulated steps, and the
report sums the newest line of each command by stage and prints the simulation floor."""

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
    assert [parts[5:] for parts in lines] == [
        ["replication.stages", f"--log {log}"],
        ["replication.running.batch", "--warm"],
    ]
    assert all(float(parts[1]) > 0 and float(parts[2]) > 0 for parts in lines)
    (_, _, _, steps0, sim0, *_), (_, _, _, steps, sim, *_) = lines
    assert (int(steps0), float(sim0)) == (0, 0.0), "the report's own command simulates nothing"
    # warm(): the three strategies and the sampled run, each over sim.laps = 0.002 of its path
    assert int(steps) > 0 and float(sim) > 0, f"the warm-up ran closed-loop steps: {lines[1]}"


def _rows(text: str) -> dict[str, list[str]]:
    """{stage: [wall, CPU, in loops, steps]} of the report's table (numbers without units)."""
    out = {}
    for line in text.splitlines():
        if line.startswith("  ") and not line.startswith("  at "):
            name, rest = line[2:34].strip(), line[34:].replace(" s", "").replace(" M", "").split()
            out[name] = rest[:4]
    return out


def test_the_report_sums_the_newest_line_of_each_command_by_stage(tmp_path):
    log = tmp_path / "stages.tsv"
    t = "2026-01-01T00:01:00"
    rows = [
        ("2026-01-01T00:00:00", "99.0", "98.0", "7", "9.0", "replication.analysis.search", ""),  # replaced below
        (t, "2.0", "3.5", "200000000", "160.0", "replication.analysis.search", ""),
        (
            t,
            "3.0",
            "2.0",
            "100000000",
            "80.0",
            "replication.running.batch",
            "--experiment rms out_dir=results/digital_1khz/runs",
        ),
        (t, "1.5", "1.0", "0", "0.0", "replication.running.simulate", "-m +study=eps hydra/launcher=batch"),
        ("2026-01-01T00:02:00", "2.5", "1.0", "0", "0.0", "replication.running.simulate", "-m +study=step"),
        ("2026-01-01T00:02:00", "4.0", "replication.reporting.figures", "04"),  # the older log: wall time only
        ("2026-01-01T00:02:00", "77.0", "1.0", "0", "0.0", "replication.bench", ""),  # the report's own: left out
        ("cut",),
        (t, "x", "1.0", "0", "0.0", "replication.analysis.claims", ""),  # not a number: skipped
    ]
    log.write_text("".join("\t".join(r) + "\n" for r in rows))
    out = io.StringIO()
    assert stages.report(log, out, cores=2, ns_per_step={"a target": 400.0}) == 0
    text = out.getvalue()
    table = _rows(text)
    assert table["reading search"] == ["2.0", "3.5", "160.0", "200.0"], text
    assert table["digital (54 runs at 1 kHz)"] == ["3.0", "2.0", "80.0", "100.0"], text
    assert table["studies (Hydra multiruns)"][:3] == ["4.0", "2.0", "0.0"] and "(2 command(s)" in text, text
    assert table["figures"][:2] == ["4.0", "-"], text
    assert "claims" not in table and "99.0" not in text and "77.0" not in text, text
    assert table["sum (overlaps under make -j2)"] == ["13.0", "-", "240.0", "300.0"], text
    # the newest records start at 00:00:57 (the digital runs: 3 s before 00:01:00) and end at 00:02:00
    assert stages.span(log) == 63.0 and "63 s from the first command's start to the last one's end" in text, text
    # 240 core-s for 3e8 steps: 800 ns per step, 120 s on two cores; at 400 ns per step, 60 s
    assert "(800 ns per step); on 2 cores the simulations alone take at least 120 s" in text, text
    assert "at 400 ns per step (a target): at least 60 s" in text, text


def test_no_log_says_so(tmp_path):
    out = io.StringIO()
    assert stages.report(tmp_path / "none.tsv", out) == 1
    assert "run make first" in out.getvalue()
