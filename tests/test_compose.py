"""The fast composer equals Hydra's compose: for a sample of every experiment's and study's jobs, and for
override forms beyond plain key=value (+, ++, ~, lists, .inf, null, interpolation-dependent keys), the
resolved configs are identical, and what Hydra rejects is rejected with Hydra's error."""

from __future__ import annotations

import pytest
from omegaconf import OmegaConf

from replication.layout import studies
from replication.running.compose import Composer, experiment_overrides, hydra_compose, table_overrides


def _jobs():
    """A sample of the table runs, and of every study's jobs (those are slow: two full composes each)."""
    sets = table_overrides()[::9]
    for s in studies():
        jobs = experiment_overrides(s, group="study")
        sets += [pytest.param(o, marks=pytest.mark.slow) for o in jobs[:: max(1, len(jobs) // 2)]]
    return sets


EXTRA = [
    ["controller=group2", "controller.dynamic.surface=printed", "++controller.dynamic.gamma0=0.5"],
    ["trajectory=square", "trajectory.initial_pose=[1.0,2.0,0.5]", "sim.u_max=.inf", "speed_level=0"],
    ["+study=disturbance", "disturbance.t1=0.1", "controller=proposed"],
    ["controller.kinematic.eps=0.3", "speed=0.75", "seed=7", "neso=false"],
    ["~mismatch", "sim.laps=0.5"],
    ["+extra_key=3", "trajectory=eight", "trajectory.eight_speed=peak"],
    ["hydra.sweep.dir=/tmp/x", "hydra/launcher=local", "controller=group1"],
    ["reading=literal", "controller=group2", "trajectory=eight"],
    ["reading.eight_x0=-0.5", "trajectory=eight", "reading.filter_start=rest", "controller=proposed"],
]


@pytest.mark.parametrize("overrides", _jobs() + EXTRA, ids=lambda o: " ".join(o)[:80] if isinstance(o, list) else None)
def test_fast_compose_equals_hydra(overrides):
    fast = Composer()
    for hydra_cfg in (False, True):
        want = hydra_compose(overrides, return_hydra_config=hydra_cfg)
        got = fast(overrides, return_hydra_config=hydra_cfg)
        if hydra_cfg:  # runtime bookkeeping (cwd, config sources) is not part of the composition
            for c in (want, got):
                c.hydra.runtime.config_sources = []
        assert OmegaConf.to_container(got, resolve=not hydra_cfg) == OmegaConf.to_container(want, resolve=not hydra_cfg)
        assert OmegaConf.is_struct(got) == OmegaConf.is_struct(want)
    # the second compose of the same groups comes from the cache and is an independent copy
    a, b = fast(overrides), fast(overrides)
    assert a is not b and OmegaConf.to_container(a) == OmegaConf.to_container(b)


@pytest.mark.parametrize(
    "bad",
    [
        ["controler.dynamic.q1=0.5"],
        ["+seed=3"],
        ["~not_there"],
        ["~seed=4"],  # seed is 0
        ["seed=1,2"],
        ["controller=pid"],
        ["controller.dynamic.q1=[1,2"],
        ["sim@x=1"],
        ["+sim.step={a: 1}", "sim.step.b=2"],
    ],
)
def test_fast_compose_rejects_what_hydra_rejects(bad):
    """The same exception type and the same message as Hydra's compose (the one line the CLI prints)."""
    with pytest.raises(Exception) as want:
        hydra_compose(bad)
    with pytest.raises(type(want.value)) as got:
        Composer()(bad)
    assert str(got.value) == str(want.value), bad
    assert type(got.value.__cause__) is type(want.value.__cause__), bad


@pytest.mark.parametrize(
    "overrides",
    [
        ["~seed=0", "+seed=5"],  # deleted only at its own value, then added
        ["++seed=9", "++new_key.leaf=[1,2]"],  # ++ sets an existing key and adds a new one
        ["+trajectory.initial_pose=[1.0,2.0,0.0]"],  # + merges a list into an existing key
        ["+plant={extra: 1}"],  # + merges a dict into an existing block
        ["~controller.dynamic.eps"],  # a nested key
    ],
)
def test_fast_compose_applies_every_override_form_as_hydra(overrides):
    want = OmegaConf.to_container(hydra_compose(overrides), resolve=False)
    assert OmegaConf.to_container(Composer()(overrides), resolve=False) == want
