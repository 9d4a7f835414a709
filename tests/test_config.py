"""Bad input is rejected before any simulation, with the key and the allowed range in the message;
the YAML defaults and the dataclass defaults agree; same config and seed give bit-identical results."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from replication.engine.params import ConfigError, RunParams
from replication.running.simulate import run

BAD = [
    # (override, key named in the message, fragment of the allowed range)
    ("controller.kinematic.eps=1.0", "controller.kinematic.eps", "0 < eps < 1"),
    ("controller.kinematic.eps=0", "controller.kinematic.eps", "0 < eps < 1"),
    ("controller.kinematic.T1=0", "controller.kinematic.T1", "> 0"),
    ("controller.kinematic.T2=-1", "controller.kinematic.T2", "> 0"),
    ("controller.dynamic.T3=0", "controller.dynamic.T3", "> 0"),
    ("controller.dynamic.eps=1.5", "controller.dynamic.eps", "0 < eps < 1"),
    ("controller.dynamic.q1=2.5", "controller.dynamic.q1", "0 < q1 < 2"),
    ("controller.dynamic.q1=0", "controller.dynamic.q1", "0 < q1 < 2"),
    ("controller.dynamic.p1=0.9", "controller.dynamic.p1", "p1 > 1"),
    ("controller.dynamic.reaching=inside", "controller.dynamic.reaching", "proof, nonsingular"),
    ("controller.kinematic.vc_form=linear", "controller.kinematic.vc_form", "exact, printed"),
    ("sim.step=0", "sim.step", "0 < step <= 0.01"),
    ("sim.step=-1e-3", "sim.step", "0 < step <= 0.01"),
    ("sim.step=0.003", "sim.record_dt", "whole multiple"),
    ("disturbance.sample_time=0.0105", "disturbance.sample_time", "whole multiple"),
    ("speed=-0.5", "speed", "0 < speed"),
    ("speed=0", "speed", "0 < speed"),
    ("disturbance.t1=0.7", "disturbance.t2", "t1 (0.7) <= t2"),
    ("disturbance.t2=1.5", "disturbance.t2", "<= 1"),
    ("disturbance.variance=-0.1", "disturbance.variance", ">= 0"),
    ("disturbance.entry=torque", "disturbance.entry", "force, wheel_torque, lumped"),
    ("observer.omega0=0", "observer.omega0", "> 0"),
    ("observer.fal_sigma=-1", "observer.fal_sigma", "> 0"),
    ("plant.m=0", "plant.m", "> 0"),
    ("plant.L_m=-1e-3", "plant.L_m", "> 0"),
    ("+plant.mass=3", "plant.mass", "allowed keys"),
    ("trajectory.name=spiral", "trajectory.name", "circle, eight, square"),
    ("+trajectory.eight_speed=median", "trajectory.eight_speed", "mean, peak"),
    ("controller.name=pid", "controller.name", "group2, group1, proposed"),
    ("seed=-1", "seed", ">= 0"),
    ("mismatch.m_factor=0", "mismatch.m_factor", "0.1 <= factor <= 10"),
    ("sim.u_max=12", "sim.step", "electrical pole"),
    ("mismatch.m_factor=0.8", "sim.step", "electrical pole"),
    ("neso=maybe", "neso", "true or false"),
    ("sim.step=1e-2", "sim.step", "bandwidth"),
    # values that used to be accepted silently or gave a traceback without the key
    ("speed_level=5", "speed_level", "integer 0..2"),
    ("speed_level=abc", "speed_level", "integer 0..2"),
    ("speed_level=-1", "speed_level", "integer 0..2"),
    ("speed_level=1.7", "speed_level", "integer 0..2"),
    ("speed_level=true", "speed_level", "integer 0..2"),
    ("disturbance.t1=0.6", "disturbance.t2", "window is empty"),
    ("sim.laps=1e-6", "sim.laps", "at least one record_dt"),
    ("sim.laps=1e5", "sim.laps", "GB"),
    ("trajectory.initial_pose=[0,true,0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.initial_pose=[0,abc,0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.initial_pose=[0,[1,2],0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.speeds=[0.25,abc,1.0]", "trajectory.speeds[1]", "must be a number"),
    ("controller.dynamic.sat_layer=inf", "controller.dynamic.sat_layer", "finite"),
    ("controller.kinematic.b7=inf", "controller.kinematic.b7", "finite"),
    ("controller.dynamic.c4=inf", "controller.dynamic.c4", "finite"),
]


@pytest.mark.parametrize(
    "override,key",
    [
        ("speed_level=5", "speed_level"),
        ("controller.dynamic.q1=3", "q1"),
        ("trajectory.initial_pose=[0,abc,0]", "initial_pose[1]"),
    ],
)
def test_command_line_error_is_one_message_without_traceback(override, key):
    """A single run with a bad value: exit status 2, one line naming the key, no traceback (Hydra not started)."""
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "replication.running.simulate", override],
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parent.parent,
    )
    assert done.returncode == 2, (done.returncode, done.stderr[-1000:])
    assert "Traceback" not in done.stderr and key in done.stderr and len(done.stderr.strip().splitlines()) == 1, (
        done.stderr
    )


@pytest.mark.parametrize("override,key,allowed", BAD, ids=[b[0] for b in BAD])
def test_bad_input_names_key_and_range(compose_cfg, override, key, allowed):
    cfg = compose_cfg(override)
    with pytest.raises(ConfigError) as info:
        run(cfg)
    msg = str(info.value)
    assert f"'{key}'" in msg and allowed in msg, f"override {override!r} gave: {msg}"


BAD_GROUP = [
    ("controller=group1", "controller.dynamic.gamma2=2.0", "controller.dynamic.gamma2", "1 < gamma2 < 2"),
    ("controller=group1", "controller.dynamic.c2=0.5", "controller.dynamic.c2", "c2 > 1"),
    ("controller=group2", "controller.dynamic.m_ratio=1.2", "controller.dynamic.m_ratio", "0 < m1/m2 < 1"),
    ("controller=group2", "controller.dynamic.surface=other", "controller.dynamic.surface", "printed, damped"),
]


@pytest.mark.parametrize("group,override,key,allowed", BAD_GROUP, ids=[b[1] for b in BAD_GROUP])
def test_bad_baseline_input(compose_cfg, group, override, key, allowed):
    with pytest.raises(ConfigError) as info:
        run(compose_cfg(group, override))
    assert f"'{key}'" in str(info.value) and allowed in str(info.value), str(info.value)


@pytest.mark.parametrize("controller", ["proposed", "group1", "group2"])
@pytest.mark.parametrize("trajectory", ["circle", "eight", "square"])
def test_yaml_defaults_match_dataclass_defaults(params_of, controller, trajectory):
    """The YAML files and the dataclass defaults describe the same paper; a drift between them is a bug."""
    from replication.engine.params import LAWS, STRATEGY_LAWS

    kin, dyn = (LAWS[n] for n in STRATEGY_LAWS[controller])
    p = params_of(f"controller={controller}", f"trajectory={trajectory}")
    d = RunParams()
    for block in ("plant", "mismatch", "observer", "disturbance", "command_filter", "sim"):
        assert getattr(p, block) == getattr(d, block), block
    assert p.controller.kinematic == kin(), controller
    assert p.controller.dynamic == dyn(), controller
    defaults = {f.name: f.default for f in dataclasses.fields(p.trajectory)}
    yaml = dataclasses.asdict(p.trajectory)
    for k in ("radius", "center_y", "amp_x", "amp_y", "side"):
        assert yaml[k] == defaults[k], k


@pytest.mark.parametrize(
    "o",
    [
        ("trajectory=circle", "controller=group2", "speed_level=0", "neso=false"),
        ("trajectory=square", "controller=proposed", "speed_level=2", "neso=true"),
    ],
)
def test_run_folder_naming_agrees_with_the_readers(compose_cfg, o):
    """tables/figures/claims find a run by run_dir(); it must be the folder that config.yaml's run_name names."""
    from replication.engine.result import run_file
    from replication.running.compose import cell_key

    cfg = compose_cfg(*o)
    assert run_file(Path("x"), *cell_key(cfg)).parent.name == cfg.run_name


def test_speed_lists_are_the_papers():
    """conf/trajectory/*.yaml hold the paper's three speeds per path (Sections 4.1-4.3)."""
    from replication.layout import speeds
    from replication.paper import PATHS

    assert {p: speeds(p) for p in PATHS} == {
        "circle": (0.25, 0.5, 1.0),
        "eight": (0.25, 0.5, 1.0),
        "square": (0.15, 0.3, 0.6),
    }


def test_same_seed_bit_identical_other_seed_differs(compose_cfg):
    o = ("trajectory=square", "speed=0.6", "controller=group1", "neso=true", "disturbance.entry=force")
    a, b = run(compose_cfg(*o)), run(compose_cfg(*o))
    c = run(compose_cfg(*o, "seed=1"))
    for k in a.signals:
        assert np.array_equal(a.signals[k], b.signals[k]), k
    assert a.metrics == b.metrics
    assert a.metrics["RMS_xy"] != c.metrics["RMS_xy"]


def test_help_lists_every_key_with_its_range():
    """--help (Hydra's help template) lists every config key of every block with its unit and allowed values."""
    import subprocess
    import sys

    from replication.engine.params import LAWS, RunParams

    out = subprocess.run(
        [sys.executable, "-m", "replication.running.simulate", "--help"],
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parent.parent,
        check=True,
    ).stdout
    for f in dataclasses.fields(RunParams):
        if f.metadata.get("block"):
            for g in dataclasses.fields(type(f.default_factory())):
                assert f"{f.name}.{g.name} " in out, f"{f.name}.{g.name} missing from --help"
    for cls in LAWS.values():
        for g in dataclasses.fields(cls):
            assert f".{g.name} " in out, g.name
    assert "0 < eps < 1" in out and "one of proof, nonsingular" in out and "[m/s]" in out and "speed_level" in out


def test_long_run_shows_its_progress():
    import io
    import threading

    from replication.engine.simulation import _progress

    buf, done = io.StringIO(), threading.Event()
    th = threading.Thread(target=_progress, args=(10**10, done, buf))
    th.start()
    threading.Timer(1.3, done.set).start()
    th.join(timeout=5)
    assert "[run]" in buf.getvalue() and "s of about 8000 s" in buf.getvalue(), buf.getvalue()


@pytest.mark.parametrize(
    "overrides, key, want",
    [
        (["reading=literal", "controller=group2"], ("controller", "dynamic", "surface"), "printed"),
        (["reading=literal", "controller=proposed"], ("controller", "kinematic", "vc_form"), "printed"),
        (["reading=literal", "controller=proposed"], ("controller", "dynamic", "q1"), 1.4),
        (["reading.q1=0.5", "reading.p1=1.5"], ("controller", "dynamic", "q1"), 0.5),
        (["reading.eight_x0=-0.5", "trajectory=eight"], ("trajectory", "initial_pose"), (-0.5, 0.0, 0.0)),
        (["reading.eight_x0=-0.5", "trajectory=circle"], ("trajectory", "initial_pose"), (0.0, 0.0, 0.0)),
        (["reading.filter_start=rest"], ("command_filter", "start"), "rest"),
        (["reading.disturbance_entry=force"], ("disturbance", "entry"), "force"),
    ],
)
def test_reading_keys_reach_the_fields_they_steer(overrides, key, want):
    """A reading (conf/reading/) sets each open choice once; the value must arrive in the field it names,
    and only on the runs whose path or law has that field."""
    from replication.running.compose import compose_all

    p = RunParams.from_cfg(compose_all([overrides])[0])
    got = p
    for k in key:
        got = getattr(got, k)
    assert got == want, f"{overrides}: {'.'.join(key)} = {got!r}, expected {want!r}"


@pytest.mark.parametrize("start", ["command", "rest"])
def test_command_filter_start_D_INIT(start):
    """D-INIT: the command filter starts on V_c^raw(0) (e_V(0) = -V_c^raw(0), the robot being at rest)
    or at rest (V_c(0) = 0 = V(0)); its derivatives start at 0 either way."""
    from replication.engine.simulation import run_params
    from replication.running.compose import compose_all

    cfg = compose_all([[f"command_filter.start={start}", "sim.laps=0.01"]])[0]
    s = run_params(RunParams.from_cfg(cfg)).signals
    assert s["v_c_raw"][0] > 0.1, s["v_c_raw"][0]  # the circle's kinematic law commands a forward speed at t = 0
    want = (s["v_c_raw"][0], s["omega_c_raw"][0]) if start == "command" else (0.0, 0.0)
    assert (s["v_c"][0], s["omega_c"][0]) == want, (start, s["v_c"][0], s["omega_c"][0], want)
    assert s["dv_c"][0] == s["domega_c"][0] == 0.0
