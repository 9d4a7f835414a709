"""The digital implementation (sim_params.DigitalParams, closed_loop.digital_update): a sampled controller
converges to the continuous one as the sample time falls (first order: forward Euler and the hold), holds
its voltages exactly between samples, counts whole encoder steps, draws seeded pose noise, lags through the
driver as a first-order system, and the new wheel-angle states integrate the wheel speeds."""

from __future__ import annotations

import numpy as np
import pytest

from replication.engine.params import ConfigError, RunParams
from replication.engine.simulation import run_params
from replication.running.compose import compose_all


def run(*overrides):
    return run_params(RunParams.from_cfg(compose_all([list(overrides)])[0]))


SHORT = ("sim.laps=0.1", "sim.step=2.5e-5", "sim.record_dt=1e-3")


@pytest.mark.parametrize("controller", ["group1", "proposed"])
def test_sampled_controller_converges_to_the_continuous_one_at_first_order(controller):
    """Max position deviation from the continuous controller (same step) for Ts = 2e-4, 1e-4, 5e-5 s:
    each halving of Ts divides it by 1.6-3.2 (order 1), and at 5e-5 s it is below 1 cm."""
    cont = run(f"controller={controller}", *SHORT)
    errs = []
    for Ts in (2e-4, 1e-4, 5e-5):
        s = run(f"controller={controller}", *SHORT, f"digital.sample_time={Ts}").signals
        errs.append(max(np.abs(s["x"] - cont["x"]).max(), np.abs(s["y"] - cont["y"]).max()))
    ratios = [a / b for a, b in zip(errs, errs[1:])]
    assert all(1.6 < r < 3.2 for r in ratios), (controller, errs, ratios)
    assert errs[-1] < 1e-2, errs


def test_zero_order_hold_keeps_the_voltage_between_samples():
    """Recorded at every step (1e-4 s) with Ts = 5e-4 s: u_r and u_l are constant over each period of five
    steps, and they do change from one period to the next."""
    s = run("sim.laps=0.05", "sim.step=1e-4", "sim.record_dt=1e-4", "digital.sample_time=5e-4").signals
    for name in ("u_r", "u_l"):
        u = s[name][: (len(s[name]) // 5) * 5].reshape(-1, 5)
        assert np.all(u == u[:, :1]), f"{name} changes inside a sample period"
        assert np.count_nonzero(np.diff(u[:, 0])) > 0.9 * (len(u) - 1), f"{name} is not updated at the samples"


def test_encoder_velocity_is_a_whole_number_of_counts_per_period():
    """With N counts per wheel revolution the measured v is r q (n_r + n_l) / (2 Ts), q = 2 pi / N."""
    N, Ts = 2578.33, 1e-3
    res = run("sim.laps=0.05", "sim.step=1e-4", f"digital.sample_time={Ts}", f"digital.encoder_counts={N}")
    p, s = res.params, res.signals
    counts = s["v_meas"] * 2 * Ts / (p.plant.r * 2 * np.pi / N)
    assert np.allclose(counts, np.round(counts), atol=1e-6), counts[:10]
    assert np.abs(counts).max() > 5, "the robot never moved: the test measured nothing"


def test_pose_noise_is_seeded_and_bit_identical():
    noisy = ("sim.laps=0.05", "sim.step=1e-4", "digital.sample_time=1e-3", "digital.pose_noise_xy=1e-3")
    a, b = run(*noisy, "seed=3").signals, run(*noisy, "seed=3").signals
    assert all(np.array_equal(a[k], b[k]) for k in a), "same seed, different results"
    c = run(*noisy, "seed=4").signals
    assert not np.array_equal(a["x"], c["x"]), "the seed does not reach the pose noise"
    quiet = run(*noisy[:-1], "seed=3").signals
    assert not np.array_equal(a["x"], quiet["x"]), "the pose noise has no effect"


def test_actuator_lag_is_first_order():
    """Between samples the held command c is constant, so the driver output is c + (u0 - c) exp(-t / lag)."""
    lag, Ts, h = 2e-3, 1e-3, 1e-4
    s = run(
        "sim.laps=0.02",
        f"sim.step={h}",
        f"sim.record_dt={h}",
        f"digital.sample_time={Ts}",
        f"digital.actuator_lag={lag}",
    ).signals
    k = 10  # steps per period
    for start in (50, 200, 400):  # a few periods, each from its first sample
        c, u0 = s["u_hold_r"][start], s["u_act_r"][start]
        t = np.arange(k) * h
        want = c + (u0 - c) * np.exp(-t / lag)
        np.testing.assert_allclose(s["u_act_r"][start : start + k], want, rtol=1e-6, atol=1e-6 * max(1.0, abs(c)))


def test_wheel_angles_integrate_the_wheel_speeds():
    """phi_r(T) = Int (v + R omega) / r dt and phi_l(T) = Int (v - R omega) / r dt (trapezoid on the record)."""
    res = run("sim.laps=0.2", "sim.record_dt=1e-3")
    s, pl = res.signals, res.params.plant
    for name, sign in (("phi_r", 1.0), ("phi_l", -1.0)):
        rate = (s["v"] + sign * pl.R * s["omega"]) / pl.r
        want = float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s["t"])))
        assert abs(s[name][-1] - want) < 1e-3 * max(1.0, abs(want)), (name, s[name][-1], want)


@pytest.mark.parametrize(
    "overrides, key",
    [
        (["digital.dvdt_source=neso"], "digital.dvdt_source"),
        (["digital.encoder_counts=1000"], "digital.encoder_counts"),
        (["digital.pose_noise_xy=0.01"], "digital.pose_noise_xy"),
        (["digital.sample_time=2.5e-3", "sim.step=1e-3"], "digital.sample_time"),
        (["digital.actuator_lag=5e-4"], "digital.actuator_lag"),
        (["digital.dvdt_filter=1.5", "digital.sample_time=1e-3"], "digital.dvdt_filter"),
    ],
)
def test_digital_config_is_checked(overrides, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        RunParams.from_cfg(compose_all([overrides])[0])


def test_encoder_velocities_follow_the_true_ones():
    """v_meas, w_meas from the count differences track v, omega to within a few count resolutions
    (Ts = 5 ms, 200 Hz with the NESO's dV/dt, at which the proposed law tracks: r q / Ts = 1.7 cm/s for v);
    a sign or scale error in the wheel-to-body map fails this."""
    N, Ts = 2578.33, 5e-3
    res = run(
        "sim.laps=0.1",
        "sim.step=1e-4",
        "sim.record_dt=5e-3",
        f"digital.sample_time={Ts}",
        f"digital.encoder_counts={N}",
        "digital.dvdt_source=neso",
    )
    p, s = res.params, res.signals
    res_v = p.plant.r * 2 * np.pi / N / Ts
    late = s["t"] > 0.5  # after the start, where v changes fastest within one period
    assert np.median(np.abs(s["v_meas"][late] - s["v"][late])) < 3 * res_v, np.abs(s["v_meas"] - s["v"]).max()
    assert np.median(np.abs(s["w_meas"][late] - s["omega"][late])) < 3 * res_v / p.plant.R
    # omega is about 0.2 rad/s on the circle: its mean catches a sign or scale error the quantisation hides
    assert abs(s["w_meas"][late].mean() - s["omega"][late].mean()) < 0.1 * abs(s["omega"][late].mean())


@pytest.mark.parametrize("source, state", [("difference", "dv_f"), ("neso", "xh2_v")])
def test_dvdt_sources_estimate_the_acceleration(source, state):
    """The filtered difference (10 kHz, bandwidth 0.2 / Ts) and the NESO's x2^ follow the true dV/dt: correlation
    > 0.9 after the first 0.2 s (Group 1, which tracks with either source at this rate)."""
    s = run(
        "controller=group1",
        "sim.laps=0.1",
        "sim.step=1e-4",
        "sim.record_dt=1e-3",
        "digital.sample_time=1e-4",
        f"digital.dvdt_source={source}",
    ).signals
    late = s["t"] > 0.2
    assert np.corrcoef(s[state][late], s["dv"][late])[0, 1] > 0.9, source


def test_sampled_run_starts_the_command_filter_like_the_continuous_one():
    """D-INIT with a sampled controller: the filter starts on the law's V_c^raw(0) at the true state, the
    same values as the continuous run (a sampled closed_loop does not evaluate the law, so reading them from
    its output would read unset memory)."""
    from replication.engine.simulation import initial_state

    cont = RunParams.from_cfg(compose_all([["sim.step=1e-4"]])[0])
    samp = RunParams.from_cfg(compose_all([["sim.step=1e-4", "digital.sample_time=1e-3"]])[0])
    a, b = initial_state(cont, cont.kernel()), initial_state(samp, samp.kernel())
    assert np.array_equal(a, b), (a[8:10], b[8:10])
    assert a[8] > 0.1  # V_c(0) of the circle's law: a forward speed
