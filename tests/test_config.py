"""Bad input is rejected before any simulation, with the key and the allowed range in the message;
the YAML defaults and the dataclass defaults agree; same config and seed give bit-identical results."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from replication import layout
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
    ("disturbance.t2=1.5", "disturbance.t2", "<= 1 (fraction of the run"),
    ("disturbance.variance=-0.1", "disturbance.variance", ">= 0"),
    ("disturbance.entry=torque", "disturbance.entry", "force, wheel_torque, lumped"),
    ("observer.omega0=0", "observer.omega0", "> 0"),
    ("observer.fal_sigma=-1", "observer.fal_sigma", "> 0"),
    ("plant.m=0", "plant.m", "> 0"),
    ("plant.L_m=-1e-3", "plant.L_m", "> 0"),
    ("+plant.mass=3", "plant.mass", "allowed keys"),
    ("trajectory.name=spiral", "trajectory.name", "circle, eight, square"),
    ("+trajectory.eight_speed=median", "trajectory.eight_speed", "allowed keys under 'trajectory'"),  # circle's
    ("controller.name=pid", "controller.name", f"{', '.join(layout.controllers())} (conf/controller/)"),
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
    ("trajectory.speeds=[]", "trajectory.speeds", "at least one speed"),
    ("disturbance.t1=0.6", "disturbance.t2", "window is empty"),
    ("sim.laps=1e-6", "sim.laps", "at least one record_dt"),
    # the run's length has three makers: the message named sim.laps only (issue: "the wrong key is named")
    ("sim.record_dt=100", "sim.record_dt", "1 laps of 31.42 s"),
    ("trajectory.radius=1e-4", "sim.record_dt", "laps of 0.001257 s (the lap of this path: trajectory.*"),
    ("sim.laps=1e5", "sim.laps", "GB"),
    ("trajectory.initial_pose=[0,true,0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.initial_pose=[0,abc,0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.initial_pose=[0,[1,2],0]", "trajectory.initial_pose[1]", "must be a number"),
    ("trajectory.speeds=[0.25,abc,1.0]", "trajectory.speeds[1]", "must be a number > 0"),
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
    ("trajectory=eight", "trajectory.eight_speed=median", "trajectory.eight_speed", "mean, peak"),
    # a key of another path or law is refused, with or without +
    ("trajectory=square", "+trajectory.radius=3", "trajectory.radius", "allowed keys under 'trajectory': name"),
    ("controller=group1", "+controller.kinematic.k1=3", "controller.kinematic.k1", "allowed keys"),
    ("controller=proposed", "controller.kinematic.law=classical", "controller.kinematic.T1", "allowed keys"),
]


@pytest.mark.parametrize("group,override,key,allowed", BAD_GROUP, ids=[b[1] for b in BAD_GROUP])
def test_bad_baseline_input(compose_cfg, group, override, key, allowed):
    with pytest.raises(ConfigError) as info:
        run(compose_cfg(group, override))
    assert f"'{key}'" in str(info.value) and allowed in str(info.value), str(info.value)


def _leaves(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in (d or {}).items():
        key = f"{prefix}.{k}" if prefix else str(k)
        out.update(_leaves(v, key) if isinstance(v, dict) else {key: v})
    return out


def _settings(group: str, name: str) -> dict:
    """The values a conf/<group>/<name>.yaml sets itself (interpolations and the defaults list excluded)."""
    doc = {k: v for k, v in layout.option(group, name).items() if k != "defaults"}
    return {k: v for k, v in _leaves(doc).items() if "${" not in str(v)}


YAML_FILES = [("controller", c) for c in layout.controllers()] + [("trajectory", p) for p in layout.paths()]
YAML_FILES += [("plant", p) for p in layout.options("plant")]


@pytest.mark.parametrize("group,name", YAML_FILES, ids=[f"{g}/{n}" for g, n in YAML_FILES])
def test_conf_restates_no_default(compose_cfg, group, name):
    """Each default lives once, in its dataclass field (Hydra gets it through running/compose.py
    register_defaults): a value a YAML file of conf/ sets itself must differ from the field's default."""
    from replication.engine.keys import field_of

    cfg = compose_cfg(f"{group}={name}")
    laws = (str(cfg.controller.kinematic.law), str(cfg.controller.dynamic.law))
    restated = []
    for key, value in _settings(group, name).items():
        f = field_of(f"{group}.{key}", laws, str(cfg.trajectory.name))
        if f is not None and f.init and value == (list(f.default) if isinstance(f.default, tuple) else f.default):
            restated.append(f"{key} = {value!r}")
    assert not restated, f"conf/{group}/{name}.yaml restates defaults of its dataclasses: {restated}"


def test_base_config_restates_no_default():
    import yaml

    doc = yaml.safe_load((layout.CONF_DIR / "config.yaml").read_text())
    doc = {k: v for k, v in doc.items() if k not in ("defaults", "hydra")}
    settings = {k: v for k, v in _leaves(doc).items() if not (isinstance(v, str) and v.startswith("${"))}
    from replication.engine.keys import field_of

    restated = [k for k, v in settings.items() if (f := field_of(k)) is not None and v == f.default]
    assert not restated, f"conf/config.yaml restates defaults of its dataclasses: {restated}"


@pytest.mark.parametrize("controller", layout.controllers())
@pytest.mark.parametrize("trajectory", layout.paths())
def test_composed_defaults_are_the_dataclass_defaults(params_of, compose_cfg, controller, trajectory):
    """Under the default reading every composed run has the dataclasses' defaults, but for what its
    controller's and path's YAML files set deliberately (conf/reading/default.yaml: the defaults)."""
    from replication.engine.params import FIRST_ORDER_LAWS, LAWS, ControllerParams, DigitalParams, SimParams
    from replication.model.paths import PATHS

    # the first-order laws cancel no electrical pole: composed with a sampled controller (model/ptnftsmc_*.py)
    sampled = {"digital": DigitalParams(sample_time=1e-3), "sim": SimParams(integrator="exponential")}
    first = LAWS[compose_cfg(f"controller={controller}").controller.dynamic.law] in FIRST_ORDER_LAWS
    extra = sampled if first else {}
    p = params_of(
        f"controller={controller}",
        f"trajectory={trajectory}",
        *(["digital.sample_time=1e-3", "sim.integrator=exponential"] if first else []),
    )
    kin, dyn = type(p.controller.kinematic), type(p.controller.dynamic)
    own = _settings("controller", controller)
    pick = lambda cls, kind: cls(**{k.split(".")[1]: v for k, v in own.items() if k.startswith(kind + ".")})  # noqa: E731
    path = PATHS[trajectory][0](
        **{
            k: tuple(v) if isinstance(v, list) else v
            for k, v in _settings("trajectory", trajectory).items()
            if k not in ("label", "speeds")
        }
    )
    want = RunParams(
        trajectory=path, controller=ControllerParams(controller, pick(kin, "kinematic"), pick(dyn, "dynamic")), **extra
    )
    assert kin in LAWS.values() and dyn in LAWS.values()
    for f in dataclasses.fields(RunParams):
        if f.name != "speed":  # the speed comes from the path's speed levels
            assert getattr(p, f.name) == getattr(want, f.name), (controller, trajectory, f.name)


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
    """--help (Hydra's help template) lists every config key of every block with its unit and allowed values,
    the readings, out_dir and run_name, and each path's and controller's own keys under that path or
    controller (discovered from conf/)."""
    import subprocess
    import sys

    from replication.engine.params import RunParams
    from replication.running.compose import controller_laws

    out = subprocess.run(
        [sys.executable, "-m", "replication", "simulate", "--help"],
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parent.parent,
        check=True,
    ).stdout
    for f in dataclasses.fields(RunParams):
        if f.metadata.get("block"):
            for g in dataclasses.fields(type(f.default_factory())):
                assert f"{f.name}.{g.name} " in out, f"{f.name}.{g.name} missing from --help"
    for key in [*layout.option("reading", "default"), "out_dir", "run_name", "speed_level"]:
        assert f" {'reading.' + key if key in layout.option('reading', 'default') else key} " in out, key

    def section(header: str) -> str:
        start = out.index(header)
        end = out.find("\ncontroller=", start + 1)
        nxt = out.find("\ntrajectory=", start + 1)
        ends = [e for e in (end, nxt) if e > 0]
        return out[start : min(ends) if ends else len(out)]

    from replication.model.paths import PATHS

    for name in layout.paths():
        block = section(f"trajectory={name} ")
        for g in dataclasses.fields(PATHS[name][0]):
            assert f"trajectory.{g.name} " in block, f"trajectory.{g.name} missing under trajectory={name}"
    from replication.engine.params import LAWS

    for name, (kin, dyn) in controller_laws().items():
        block = section(f"controller={name} ")
        for kind, law in (("kinematic", kin), ("dynamic", dyn)):
            for g in dataclasses.fields(LAWS[law]):
                if g.init:
                    assert f"controller.{kind}.{g.name} " in block, f"controller.{kind}.{g.name} missing under {name}"
    assert "trajectory.radius " not in section("trajectory=square "), "the circle's radius is listed for the square"
    assert "0 < eps < 1" in out and "one of proof, nonsingular" in out and "[m/s]" in out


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


def test_help_shows_the_composed_values_and_only_the_groups_a_user_can_choose():
    """--help showed a controller's laws' defaults (kx 10 for a controller whose YAML sets 14), "a finite
    number" for a string key, and the groups law and path, which cannot be chosen."""
    from replication.engine.keys import help_text
    from replication.running.compose import _parameters_help, compose_all

    mine = compose_all([["controller=group1", "controller.kinematic.kx=14", "trajectory.radius=3"]])[0]
    text = help_text([mine], [mine])
    assert re.search(r"controller\.kinematic\.kx +14(\.0)? ", text), text
    assert re.search(r"trajectory\.radius +3(\.0)? ", text), text
    out = _parameters_help()
    groups = out[: out.index("== Parameters")]
    assert not re.search(r"^\+?(law|path):", groups, re.M), groups
    for g in ("controller", "trajectory", "reading", "+study", "+experiment", "+window"):
        assert re.search(rf"^{re.escape(g)}: ", groups, re.M), (g, groups)
    assert re.search(r"trajectory\.name +circle +any text", out), "a string key says what it allows"
