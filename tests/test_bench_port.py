"""The benchmark's baseline (replication/bench_port.py) simulates the same closed loop as the package: its
RMS_xy and RMS_theta agree with run_many's on the circle for all three strategies, NESO on and off.

A short run (a fifth of a lap at the middle speed) that still holds the disturbance window (0.4-0.6 of the
run).  Measured: the two implementations agree to 1e-14 relative (round-off of differently ordered sums);
the tolerance 1e-9 leaves room for other compilers, and a wrong term in the port moves RMS by far more."""

from __future__ import annotations

import numpy as np
import pytest

from replication import bench_port
from replication.engine.params import RunParams
from replication.engine.simulation import initial_state
from replication.model.disturbance import noise_sequence
from replication.running.batch import run_many
from replication.running.compose import compose_all


def port_rms(params) -> tuple[float, float]:
    h = params.sim.step
    n = round(params.duration / h)
    x0 = bench_port.port_state(initial_state(params, params.kernel()))
    noise = noise_sequence(params, params.duration)
    hold = round(params.disturbance.sample_time / h)
    sq_xy, sq_th, _ = bench_port.simulate(x0, bench_port.port_params(params), noise, hold, h, n)
    T = n * h
    return float(np.sqrt(sq_xy / T)), float(np.sqrt(sq_th / T))


@pytest.mark.parametrize("neso", ["true", "false"])
@pytest.mark.parametrize("controller", ["proposed", "group1", "group2"])
def test_port_agrees_with_the_package(controller, neso):
    cfg = compose_all(
        [["trajectory=circle", f"controller={controller}", "speed_level=1", f"neso={neso}", "sim.laps=0.2"]]
    )[0]
    ours = run_many([cfg], 1)[0].metrics
    rms_xy, rms_th = port_rms(RunParams.from_cfg(cfg))
    assert rms_xy == pytest.approx(ours["RMS_xy"], rel=1e-9, abs=0)
    assert rms_th == pytest.approx(ours["RMS_theta"], rel=1e-9, abs=0)


def test_port_refuses_what_it_does_not_cover():
    cfg = compose_all([["trajectory=eight", "sim.laps=0.2"]])[0]
    with pytest.raises(ValueError, match="circle only"):
        bench_port.port_params(RunParams.from_cfg(cfg))
