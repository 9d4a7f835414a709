"""REPORT.md Appendix K's speed figures (reporting/speed.py) from make bench's record: each verdict (the port
ratio, the digital speed-up, the build's 3 minutes, the simulation floor against them) comes out either way
on records whose answer is known."""

from __future__ import annotations

import json

import pytest

from replication.reporting.speed import speed_block


def _record(tmp_path, ours=500.0, port=1000.0, speedup=6.0, span=600.0, steps=600e6, sim=420.0, cpu=480.0):
    rec = {
        "measured": "2026-01-01 00:00 UTC",
        "machine": {"cpu": "a CPU", "cores": 2, "python": "3.11.0", "numba": "0.0"},
        "port": {"ours_ns": ours, "port_ns": port, "target": 0.4},
        "digital": {"speedup": speedup, "target": 5.0},
        "build": {
            "cores": 2,
            "span_s": span,
            "stages": {
                "reading search": {"wall": 300.0, "cpu": cpu - 80.0, "sim": sim - 20.0, "steps": int(steps) - 1000},
                "figures": {"wall": 50.0, "cpu": 80.0, "sim": 20.0, "steps": 1000},
            },
        },
    }
    path = tmp_path / "bench.json"
    path.write_text(json.dumps(rec))
    return speed_block(path)


@pytest.mark.parametrize(
    ("ours", "verdict"),
    [(500.0, "ratio 0.50, issue 20's target 0.4: not met"), (390.0, "ratio 0.39, issue 20's target 0.4: met")],
)
def test_the_port_ratio_against_its_target(tmp_path, ours, verdict):
    text = _record(tmp_path, ours=ours)
    assert verdict in text, text


@pytest.mark.parametrize(("speedup", "verdict"), [(6.0, "target 5x, met"), (4.9, "target 5x, not met")])
def test_the_digital_speed_up_against_its_target(tmp_path, speedup, verdict):
    assert verdict in _record(tmp_path, speedup=speedup)


def test_the_build_and_its_simulation_floor(tmp_path):
    # 600 M steps: at 0.4 x 1000 ns on 2 cores, 120 s, less than 180 s; the loops' 420 core-s: 210 s
    text = _record(tmp_path)
    assert "ran 10.0 min" in text and "(target 3 min: not met)" in text, text
    assert "600 million RK4 steps in 420 core-seconds of compiled loops (700 ns per step" in text, text
    assert "88 % of its 480 CPU-seconds; the rest (60 s:" in text, text
    assert "the simulations alone take at least 210 s and the rest 30 s more" in text, text
    assert "(0.4x the port, 400 ns per step) the simulations alone would take 120 s of the whole build's 180 s" in text
    assert "target." in text and "and more" not in text, text
    assert "| reading search | 300.0 | 400.0 | 400.0 | 600.0 |" in text, text
    assert "| figures | 50.0 | 80.0 | 20.0 | 0.0 |" in text, text  # 1000 steps: 0.0 million, not none
    # 1.2e9 steps: 240 s at the kernel target, more than the build's target; a 170 s build meets it
    text = _record(tmp_path, steps=1.2e9, span=170.0)
    assert "would take 240 s of the whole build's 180 s target and more." in text, text
    assert "(target 3 min: met)" in text, text


def test_a_stage_without_simulation_shows_no_loop_figures(tmp_path):
    path = tmp_path / "bench.json"
    _record(tmp_path)
    rec = json.loads(path.read_text())
    rec["build"]["stages"]["theory"] = {"wall": 40.0, "cpu": 41.0, "sim": 0.0, "steps": 0}
    path.write_text(json.dumps(rec))
    assert "| theory | 40.0 | 41.0 | - | - |" in speed_block(path)


def test_no_record_says_how_to_make_one(tmp_path):
    assert "`make bench` writes" in speed_block(tmp_path / "none.json")
