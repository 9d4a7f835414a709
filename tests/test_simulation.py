"""Closed-loop numerics and plumbing: step convergence, sat vs sign, divergence reporting, the RMS
definition, the result file, and fixed Hydra multirun folders."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from replication.engine.result import SimResult
from replication.engine.simulation import SimulationDiverged
from replication.model.metrics import rms_of_signal
from replication.paper import PATHS, STRATEGIES, speeds
from replication.running.simulate import run

FAST = ("sim.laps=0.5",)


@pytest.mark.parametrize("ctrl", STRATEGIES)
@pytest.mark.parametrize("traj,speed", [(p, max(speeds(p))) for p in PATHS])  # each path at its top speed
def test_step_halving_changes_rms_below_one_percent(compose_cfg, ctrl, traj, speed):
    o = (f"controller={ctrl}", f"trajectory={traj}", f"speed={speed}", "neso=true")
    a, b = run(compose_cfg(*o)), run(compose_cfg(*o, "sim.step=5e-4"))
    for m in ("RMS_xy", "RMS_theta"):
        rel = abs(a.metrics[m] - b.metrics[m]) / b.metrics[m]
        assert rel < 0.01, f"{o}: {m} {a.metrics[m]:.6f} at h vs {b.metrics[m]:.6f} at h/2 ({100 * rel:.2f} %)"


@pytest.mark.parametrize("traj", ["circle", "square"])
def test_sat_tends_to_sign(compose_cfg, traj):
    """sat(S/phi) -> sign(S) as phi -> 0: the closed-loop RMS with a tiny layer equals sign's to 1 %."""
    o = ("controller=proposed", f"trajectory={traj}", "controller.dynamic.c4=2.0", "sim.step=2.5e-4")
    sign = run(compose_cfg(*o, "controller.dynamic.sat_layer=0.0"))
    small = run(compose_cfg(*o, "controller.dynamic.sat_layer=1e-3"))
    for m in ("RMS_xy", "RMS_theta"):
        rel = abs(small.metrics[m] - sign.metrics[m]) / sign.metrics[m]
        assert rel < 0.01, (traj, m, sign.metrics, small.metrics)


@pytest.mark.parametrize("c4", [0.5, 2.0])
def test_sat_removes_chattering_of_S(params_of, c4):
    """On the ideal reduced model, sign(S) makes S zig-zag about 0 once reached; sat(S/phi) does not."""
    from replication.analysis.reduced_loops import velocity_loop

    h, n = 1e-4, 20000
    tv = {}
    for layer in (0.0, 0.2):
        k = params_of(f"controller.dynamic.c4={c4}", f"controller.dynamic.sat_layer={layer}").kernel()
        rec = velocity_loop(np.array([1.0, -1.0]), np.array([0.0, 0.0]), k, h, n)
        late = rec[:, 0] > 1.0  # well after reaching (T3 = 0.5 s)
        tv[layer] = np.abs(np.diff(rec[late, 1])).sum()
    assert tv[0.2] < 0.01 * tv[0.0], f"c4={c4}: total variation of S after reaching: {tv}"


def test_divergence_stops_with_time_and_state(compose_cfg):
    cfg = compose_cfg("controller=group1", "speed=1.0", "sim.step=2e-3")  # RK4 unstable at this step
    with pytest.raises(SimulationDiverged) as info:
        run(cfg)
    exc = info.value
    assert 0 < exc.t < 1.0 and "diverged at t =" in str(exc) and "omega=" in str(exc)
    assert any(not np.isfinite(v) or abs(v) > 1e6 for v in exc.state.values()), exc.state


def test_divergence_limit_is_honoured(compose_cfg):
    with pytest.raises(SimulationDiverged) as info:
        run(compose_cfg("sim.divergence_limit=2.0"))  # the robot passes y = 2 m on the circle
    assert max(abs(v) for v in info.value.state.values()) > 2.0


def test_the_accumulators_never_make_a_tracking_run_diverge(compose_cfg):
    """The heading and the wheel angles grow with the distance driven (a run of 2,300 laps at 5 m/s took its
    wheel angles past 1e6 rad and was called diverged): a limit far below what they reach in one lap leaves
    a run that tracks alone, while every other state stays under it; a limit below the position (y passes
    2 m) still stops it."""
    from replication.engine.simulation import UNBOUNDED

    res = run(compose_cfg("sim.divergence_limit=60", "speed=1.0"))
    s = res.signals
    assert all(np.abs(s[n]).max() > 60 for n in ("phi_r", "phi_l")), {n: np.abs(s[n]).max() for n in UNBOUNDED}
    bounded = ("x", "y", "v", "omega", "i_r", "i_l", "z", "v_c", "omega_c", "gamma_v", "gamma_w")
    assert all(np.abs(s[n]).max() < 60 for n in bounded), {n: np.abs(s[n]).max() for n in bounded}
    assert res.metrics["T_sim"] == pytest.approx(res.params.duration)  # the whole run, tracking to the end
    assert np.hypot(s["e_x"][-1], s["e_y"][-1]) < 0.05
    with pytest.raises(SimulationDiverged):
        run(compose_cfg("sim.divergence_limit=2.0"))


def test_a_non_finite_accumulator_still_diverges():
    """An accumulator is exempt from the limit, not from finiteness: inf or NaN in a wheel angle stops it."""
    from replication.engine.simulation import BOUNDED, STATE_NAMES, _unsafe

    x = np.zeros(len(STATE_NAMES))
    for name in ("phi_r", "theta"):
        i = STATE_NAMES.index(name)
        assert BOUNDED[i] == 0.0
        for v, bad in ((1e12, False), (np.inf, True), (np.nan, True)):
            x[i] = v
            assert _unsafe(x, 1e6) == bad, (name, v)
        x[i] = 0.0
    x[STATE_NAMES.index("v")] = 2e6
    assert _unsafe(x, 1e6)


@pytest.mark.parametrize("ctrl", ["proposed", "group2"])
def test_rms_matches_recorded_signals(compose_cfg, ctrl):
    """RMS accumulated at the step equals the RMS of eq. (44) recomputed from the 10 ms record (to 1 %)."""
    res = run(compose_cfg(f"controller={ctrl}", "trajectory=eight"))
    s = res.signals
    assert abs(rms_of_signal(s["t"], s["e_x"], s["e_y"]) / res.metrics["RMS_xy"] - 1) < 0.01
    assert abs(rms_of_signal(s["t"], s["e_theta"]) / res.metrics["RMS_theta"] - 1) < 0.01
    # e_x^2 + e_y^2 is frame independent: the world-frame error gives the same number
    world = rms_of_signal(s["t"], s["x_ref"] - s["x"], s["y_ref"] - s["y"])
    assert abs(world / res.metrics["RMS_xy"] - 1) < 0.01


def test_result_file_round_trip(compose_cfg, tmp_path):
    res = run(compose_cfg("trajectory=square", *FAST))
    path = res.save(tmp_path / "r" / "result.npz")
    back = SimResult.load(path)
    assert back.metrics == res.metrics and back.config["controller"]["name"] == "proposed"
    assert back.config["trajectory"]["name"] == "square" and back.config["derived"]["duration"] > 0
    for k, v in res.signals.items():
        assert np.array_equal(back.signals[k], v), k
    assert not list(tmp_path.rglob("*.tmp"))


def test_multirun_writes_fixed_folders(tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "controller=proposed,group1",
        "trajectory=circle",
        "speed=1.0",
        "sim.laps=0.05",
        f"out_dir={tmp_path}",
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=Path(__file__).parent.parent)
    for c in ("proposed", "group1"):
        f = (
            tmp_path
            / f"circle_{c}_v1.0_nesoTrue_controller={c},sim.laps=0.05,speed=1.0,trajectory=circle"
            / "result.npz"
        )
        assert f.exists(), sorted(p.name for p in tmp_path.iterdir())
        assert SimResult.load(f).config["controller"]["name"] == c


def test_sweep_jobs_never_share_a_folder(tmp_path):
    """Three seeds of one cell: three folders, three different results (none overwrites another)."""
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "seed=0,1,2",
        "sim.laps=0.3",
        "disturbance.t1=0.0",
        f"out_dir={tmp_path}",
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=Path(__file__).parent.parent)
    files = sorted(tmp_path.glob("*/result.npz"))
    assert len(files) == 3, files
    rms = {SimResult.load(f).metrics["RMS_xy"] for f in files}
    assert len(rms) == 3, rms


def test_single_run_cannot_replace_a_table_cell(tmp_path):
    """A one-off run writes <cell>_<config hash>/, never the table runner's <cell>/ that make uses; a reader
    of table cells refuses a file that is not the table runner's."""
    from replication.engine.result import load_cell

    cmd = [sys.executable, "-m", "replication.running.simulate", "sim.laps=0.02", "seed=3", f"out_dir={tmp_path}"]
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=Path(__file__).parent.parent)
    cell = "circle_proposed_v0.5_nesoTrue"
    assert not (tmp_path / cell).exists()
    (one,) = tmp_path.glob(f"{cell}_*/result.npz")
    # a sweep's file moved into a cell folder is refused with a message naming it
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "seed=5",
        "sim.laps=0.02",
        f"out_dir={tmp_path / 's'}",
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=Path(__file__).parent.parent)
    (swept,) = (tmp_path / "s").glob("*/result.npz")
    (tmp_path / "t" / cell).mkdir(parents=True)
    swept.rename(tmp_path / "t" / cell / "result.npz")
    with pytest.raises(SystemExit, match="not the table runner's result"):
        load_cell(tmp_path / "t", "circle", "proposed", 0.5, True)


def test_one_run_can_be_drawn_from_its_folder(compose_cfg, tmp_path):
    """python -m replication.plot_run <folder> draws the run's four panels from the file alone."""
    res = run(compose_cfg("trajectory=square", "sim.laps=0.05"))
    res.save(tmp_path / "r" / "result.npz")
    done = subprocess.run(
        [sys.executable, "-m", "replication.reporting.plot_run", str(tmp_path / "r")],
        capture_output=True,
        text=True,
        cwd=Path(__file__).parent.parent,
    )
    assert done.returncode == 0, done.stderr
    for ext in ("pdf", "png"):
        assert (tmp_path / "r" / f"run.{ext}").stat().st_size > 1000
    bad = subprocess.run(
        [sys.executable, "-m", "replication.reporting.plot_run", str(tmp_path / "nothing")],
        capture_output=True,
        text=True,
        cwd=Path(__file__).parent.parent,
    )
    assert bad.returncode == 2 and "no result file" in bad.stderr and "Traceback" not in bad.stderr
