"""The Python API (replication/api.py): a run under a reading with no Hydra at the call site, typed
values, the same run as the command line's composition, and one ConfigError for what is not allowed."""

from __future__ import annotations

import dataclasses
import inspect
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import replication
from replication.engine.params import RunParams
from replication.engine.simulation import run_params
from replication.running.compose import compose_all

ROOT = Path(__file__).resolve().parent.parent


def _composed(*lines: str) -> RunParams:
    return RunParams.from_cfg(compose_all([list(lines)])[0])


def test_typed_values_give_the_parameters_the_override_text_gives():
    got = replication.parameters(
        trajectory="eight",
        controller="group2",
        reading="literal",
        window="seconds",  # a config group outside conf/config.yaml's defaults list
        speed_level=0,
        neso=False,
        sim={"laps": 0.25, "record_dt": 0.02},  # a block, merged
        controller__dynamic__surface="damped",  # a nested key
        **{"disturbance.entry": "force", "seed": 4},
    )
    want = _composed(
        "trajectory=eight", "controller=group2", "reading=literal", "+window=seconds", "speed_level=0", "neso=false",
        "sim.laps=0.25", "sim.record_dt=0.02", "controller.dynamic.surface=damped", "disturbance.entry=force", "seed=4",
    )  # fmt: skip
    assert got == want
    assert replication.parameters() == _composed()  # the defaults: the circle, the proposed law, the default reading
    varied = dataclasses.replace(got, seed=5)  # frozen blocks, varied typed
    assert varied.seed == 5 and got.seed == 4


def test_a_run_is_the_command_line_s_run_bit_for_bit():
    res = replication.simulate(trajectory="square", controller="group1", speed_level=2, sim={"laps": 0.05})
    ref = run_params(_composed("trajectory=square", "controller=group1", "speed_level=2", "sim.laps=0.05"))
    assert res.metrics == ref.metrics
    assert res.signals.keys() == ref.signals.keys()
    for name in ref.signals:
        np.testing.assert_array_equal(res[name], ref[name], err_msg=name)
    assert res.params.trajectory.name == "square" and res.params.speed == 0.6


@pytest.mark.parametrize(
    ("call", "words"),
    [
        ({"controller": "pid"}, ["no controller 'pid'", "group1", "proposed"]),
        ({"reading": "nope"}, ["no reading 'nope'", "literal"]),
        ({"sim": {"lapz": 1}}, ["unknown config key 'sim.lapz'", "laps"]),
        ({"controller__kinematic__T9": 1.0}, ["unknown config key 'controller.kinematic.T9'"]),
        ({"sim": {"step": -1.0}}, ["sim.step", "-1.0"]),
        ({"speed_level": 7}, ["speed_level", "0..2"]),
    ],
)
def test_what_is_not_allowed_is_one_config_error_naming_it(call, words):
    with pytest.raises(replication.ConfigError) as err:
        replication.simulate(**call)
    assert all(w in str(err.value) for w in words), str(err.value)
    assert "\n" not in str(err.value)


def test_the_public_api_is_listed_documented_and_light_to_import():
    for name in replication.__all__:
        assert getattr(replication, name) is not None and name in dir(replication)
    for f in (replication.simulate, replication.parameters):
        doc = inspect.getdoc(f)
        for section in ("Parameters\n----------", "Returns\n-------", "Raises\n------"):
            assert section in doc, (f.__name__, section)
    heavy = "{'numba', 'hydra', 'omegaconf'}"
    code = f"import sys, replication; print(sorted({{m.split('.')[0] for m in sys.modules}} & {heavy}))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]", out


def test_the_console_script_is_the_command_line():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    module, _, function = scripts["replication"].partition(":")
    main = getattr(__import__(module, fromlist=[function]), function)
    from replication.__main__ import main as python_m

    assert main is python_m and main([]) == 0


def test_the_readme_s_example_runs():
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Python API", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    scope: dict = {}
    exec(block, scope)  # noqa: S102  (the README's own lines)
    assert scope["res"].metrics["RMS_xy"] > 0 and scope["res"].params.controller.kinematic.T1 == 0.5
    assert scope["p"].controller.name == "group2"
