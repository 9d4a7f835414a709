"""A single run says what its RMS hides: its peak |u|, |i| and |v| on one line, and a warning when the robot
left the path, when the voltages exceed the motors' supply, or when the disturbance window misses the run
(``+window=seconds sim.laps=0.2`` applied nothing while the note said "f ~ N(5, 0.1) ... added";
``controller.kinematic.T1=0.03`` peaked at thousands of volts without a word)."""

from __future__ import annotations

import pytest

from replication.running.simulate import entry_note, motor_supply, run, run_report


def _report(compose_cfg, *overrides):
    cfg = compose_cfg(*overrides)
    res = run(cfg)
    return res, run_report(res, res.params)


def test_a_run_that_tracks_within_the_supply_prints_its_peaks_and_no_warning(compose_cfg):
    res, (peaks, warnings) = _report(compose_cfg, "sim.laps=0.3")
    u = max(abs(res["u_r"]).max(), abs(res["u_l"]).max())
    i = max(abs(res["i_r"]).max(), abs(res["i_l"]).max())
    assert f"|u| = {u:.4g} V" in peaks and f"|i| = {i:.4g} A" in peaks, peaks
    assert u < motor_supply() and not warnings, warnings


def test_gains_too_fast_for_the_motors_are_warned_about(compose_cfg):
    res, (peaks, warnings) = _report(compose_cfg, "controller.kinematic.T1=0.03", "sim.laps=0.05")
    u = max(abs(res["u_r"]).max(), abs(res["u_l"]).max())
    assert u > motor_supply() and any("exceeds the motors' +-12 V supply" in w for w in warnings), (u, warnings)


def test_a_disturbance_window_outside_the_run_is_warned_about_and_the_note_says_nothing(compose_cfg):
    res, (_, warnings) = _report(compose_cfg, "+window=seconds", "sim.laps=0.2")
    assert res.params.duration < 10.0
    assert any("lies outside the run" in w and "no disturbance was applied" in w for w in warnings), warnings
    assert entry_note(res.params) == ""
    cut, (_, warnings) = _report(compose_cfg, "+window=seconds", "sim.laps=0.4")
    assert 10.0 < cut.params.duration < 15.0 and any("only [10, " in w for w in warnings), warnings
    inside = compose_cfg("+window=seconds")
    from replication.engine.params import RunParams

    note = entry_note(RunParams.from_cfg(inside))
    assert "in [10, 15) s" in note and "jerk level" in note and len(note) < 200, note


def test_a_run_that_leaves_the_path_is_warned_about(compose_cfg):
    """The excursion rule on signals whose answer is known: a position error above the path's half extent
    (the circle's radius, 2.5 m) is a warning, one below it is none."""
    res, _ = _report(compose_cfg, "sim.laps=1")
    s = dict(res.signals)
    for shift, left in ((3.0, True), (2.0, False)):
        res.signals = {**s, "e_x": 0 * s["e_x"] + shift, "e_y": 0 * s["e_y"]}
        warnings = run_report(res, res.params)[1]
        assert any("left the path" in w for w in warnings) == left, (shift, warnings)


def test_the_command_line_prints_the_peaks_and_the_warnings(tmp_path, capsys):
    from replication.running.simulate import main

    assert main(["+window=seconds", "sim.laps=0.2", f"out_dir={tmp_path}"]) == 0
    out = capsys.readouterr()
    assert "peaks: |u| = " in out.out and "|i| = " in out.out, out.out
    assert "warning: the disturbance window [10, 15) s lies outside the run" in out.err, out.err
    assert "note:" not in out.out, out.out


@pytest.mark.parametrize("speed", ["speed=0.5"])
def test_the_lumped_note_is_one_short_line(compose_cfg, speed):
    from replication.engine.params import RunParams

    note = entry_note(RunParams.from_cfg(compose_cfg(speed)))
    assert note.startswith("note: f ~ N(") and "disturbance.entry=force" in note and len(note) < 200, note
