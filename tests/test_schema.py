"""The parameter schema: every range a field declares is enforced with a message naming key and range;
the kernel is generated from the dataclasses (one type for every strategy, names = YAML keys, derived
gains from gains.py); a result rebuilds its RunParams and converts to pandas with units."""

from __future__ import annotations

import dataclasses
import math

import numba
import pytest

from replication.engine.params import LAWS, RunParams
from replication.model.gains import bandwidth_gains, predefined_time_gains
from replication.paper import STRATEGIES
from replication.schema import ConfigError, Range, choices


def _blocks():
    """(config prefix, dataclass) for every block, the law blocks under controller.kinematic/dynamic."""
    out = [(f.name, type(f.default_factory())) for f in dataclasses.fields(RunParams) if f.metadata.get("block")]
    kin = {"theorem1": "proposed", "classical": "group1"}
    dyn = {"ptnftsmc": "proposed", "ftnftsmc": "group1", "aitsmc": "group2"}
    out += [(f"controller.kinematic@{kin[n]}", c) for n, c in LAWS.items() if n in kin]
    out += [(f"controller.dynamic@{dyn[n]}", c) for n, c in LAWS.items() if n in dyn]
    return out


def _outside(r: Range) -> list[float]:
    """Values just outside each declared bound (and on an open one), NaN, and inf where finite is required."""
    eps = lambda b: 1e-9 * max(1.0, abs(b))  # noqa: E731
    vals = [math.nan] + ([math.inf] if r.finite else [])
    vals += [r.gt, r.gt - eps(r.gt)] if r.gt is not None else []
    vals += [r.ge - eps(r.ge)] if r.ge is not None else []
    vals += [r.lt, r.lt + eps(r.lt)] if r.lt is not None else []
    vals += [r.le + eps(r.le)] if r.le is not None else []
    return vals


CASES = [
    (prefix, f.name, v)
    for prefix, cls in _blocks()
    for f in dataclasses.fields(cls)
    if "range" in f.metadata
    for v in _outside(f.metadata["range"])
]


@pytest.mark.parametrize("prefix,name,value", CASES, ids=[f"{p}.{n}={v}" for p, n, v in CASES])
def test_every_declared_range_is_enforced(compose_cfg, prefix, name, value):
    path, _, strategy = prefix.partition("@")
    over = [f"controller={strategy}"] if strategy else []
    cls = dict(_blocks())[prefix]
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    v = f"[{','.join([repr(value)] * len(f.default))}]" if isinstance(f.default, tuple) else repr(value)
    v = v.replace("nan", ".nan").replace("inf", ".inf")
    cfg = compose_cfg(*over, f"++{path}.{name}={v}")
    key = f"{path}.{name}"
    with pytest.raises(ConfigError) as info:
        RunParams.from_cfg(cfg)
    msg = str(info.value)
    assert f"'{key}" in msg and "not allowed" in msg, f"{key}={value}: {msg}"


@pytest.mark.parametrize("prefix,cls", _blocks(), ids=[p for p, _ in _blocks()])
def test_choices_are_enforced(compose_cfg, prefix, cls):
    path, _, strategy = prefix.partition("@")
    over = [f"controller={strategy}"] if strategy else []
    for f in dataclasses.fields(cls):
        opts = choices(cls, f.name)
        if not opts:
            continue
        with pytest.raises(ConfigError) as info:
            RunParams.from_cfg(compose_cfg(*over, f"++{path}.{f.name}=not_an_option"))
        assert ", ".join(opts) in str(info.value), str(info.value)


def test_one_kernel_type_for_every_strategy(params_of):
    """Inactive laws enter at their defaults: the three strategies compile to one loop."""
    types = {str(numba.typeof(params_of(f"controller={c}").kernel())) for c in STRATEGIES}
    assert len(types) == 1, types


@pytest.mark.parametrize("controller", STRATEGIES)
def test_kernel_carries_every_yaml_key_and_the_derived_gains(params_of, controller):
    p = params_of(f"controller={controller}", "controller.kinematic.T1=1.5" if controller == "proposed" else "seed=1")
    k = p.kernel()
    for prefix, cls in _blocks():
        name = prefix.split("@")[0].split(".")[-1]
        block = {"kinematic": p.controller.kinematic, "dynamic": p.controller.dynamic}.get(name)
        kb = getattr(k, name if block is None else next(n for n, c in LAWS.items() if c is type(block)), None)
        if kb is None or (block is not None and type(block) is not cls):
            continue
        src = getattr(p, name) if block is None else block
        for f in dataclasses.fields(cls):
            v = getattr(src, f.name)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                assert getattr(kb, f.name) == v, (prefix, f.name)
    o = p.observer
    assert (k.observer.kappa1, k.observer.kappa2, k.observer.kappa3) == bandwidth_gains(o.omega0)
    if controller == "proposed":
        kin, dyn = p.controller.kinematic, p.controller.dynamic
        assert (k.theorem1.b1, k.theorem1.b2, k.theorem1.b3) == predefined_time_gains(kin.eps, 1.5)
        assert (k.theorem1.b4, k.theorem1.b5, k.theorem1.b6) == predefined_time_gains(kin.eps, kin.T2)
        assert (k.ptnftsmc.c1, k.ptnftsmc.c2, k.ptnftsmc.c3) == predefined_time_gains(dyn.eps, dyn.T3)


def test_result_rebuilds_params_and_converts_to_pandas(compose_cfg):
    from replication.running.simulate import run

    cfg = compose_cfg("controller=group1", "trajectory=eight", "sim.laps=0.02", "seed=4")
    res = run(cfg)
    assert res.params == RunParams.from_cfg(cfg)
    df = res.to_pandas()
    assert df.index.name == "t" and len(df) == res.signals["t"].size
    assert set(df.columns) == set(res.signals) - {"t"}
    units = df.attrs["units"]
    assert units["t"] == "s" and units["e_x"] == "m" and units["u_r"] == "V" and units["theta"] == "rad"
    assert all(units[c] for c in df.columns), [c for c in df.columns if not units[c]]
