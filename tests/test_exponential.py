"""The exponential integrator of the sampled runs (engine/exponential.py, sim.integrator = exponential):
its coefficients are the phi-functions' (RK4's where the linear part is 0), its linear part is exactly the
plant's, the currents and the driver follow their closed forms under a held voltage at any step, and the
key is checked (a sampled controller only; a bad value named with the allowed ones)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from replication.engine.closed_loop import closed_loop, inputs
from replication.engine.exponential import E2, E, P, Q, block, coefficients, linear_part
from replication.engine.params import ConfigError, RunParams
from replication.engine.simulation import run_params
from replication.model.state import N_OUT, N_STATE, X
from replication.running.compose import compose_all


def params(*overrides):
    return RunParams.from_cfg(compose_all([list(overrides)])[0])


@pytest.mark.parametrize("lam", [-14890.0, -1000.0, -3.0, -1e-3])
@pytest.mark.parametrize("h", [1e-3, 1e-4])
def test_scalar_coefficients_are_the_exact_flow(lam, h):
    """e^z, e^(z/2), (h/2) phi1(z/2) = (e^(z/2) - 1)/lam, h phi1(z) = (e^z - 1)/lam at z = h lam."""
    z = h * lam
    co = coefficients(np.array([[lam]]), h)[:, 0, 0]
    want = [math.exp(z), math.exp(z / 2), math.expm1(z / 2) / lam, math.expm1(z) / lam]
    assert co == pytest.approx(want, rel=1e-12, abs=0)


def test_where_the_linear_part_is_zero_the_step_is_rk4():
    """A = 0: the exact values are RK4's stages y + (h/2) k and y + h k (n = k)."""
    h = 1e-3
    co = coefficients(np.zeros((2, 2)), h)
    for layer, value in ((E, 1.0), (E2, 1.0), (Q, h / 2), (P, h)):
        assert co[layer] == pytest.approx(value * np.eye(2), rel=1e-14, abs=1e-18)


@pytest.mark.parametrize("lag", ["0.0", "1e-3"])
@pytest.mark.parametrize("mismatch", ["1.0", "1.3"])
def test_the_linear_part_is_the_plants(lag, mismatch):
    """f - A y on the block does not depend on the state: closed_loop at random states with the same held
    voltages and disturbance sample gives the same remainder (else A misses or adds a linear term)."""
    p = params(
        "digital.sample_time=1e-3",
        f"digital.actuator_lag={lag}",
        f"mismatch.m_factor={mismatch}",
        "sim.step=1e-3",
        "sim.integrator=exponential",
    )
    k, blk, A = p.kernel(), block(p), linear_part(p)
    rng = np.random.default_rng(1)
    u = inputs(0.3, 4.0, -2.0, k)
    rest = []
    for _ in range(5):
        x = np.zeros(N_STATE)
        x[:] = rng.normal(size=N_STATE)
        x[X.u_hold_r], x[X.u_hold_l] = 3.0, -1.5
        dx, out = np.zeros(N_STATE), np.zeros(N_OUT)
        closed_loop(0.3, x, u, k, dx, out)
        rest.append(dx[blk] - A @ x[blk])
    scale = np.abs(A).max()
    assert np.allclose(rest, rest[0], rtol=0, atol=1e-12 * scale), np.ptp(rest, axis=0)
    assert A[list(blk).index(X.i_r), list(blk).index(X.i_r)] == -p.plant.R_m / p.plant.L_m


FROZEN = ("plant.m=1e9", "plant.I=1e9", "disturbance.entry=force", "sim.u_max=12.0", "digital.sample_time=1e-3")


@pytest.mark.parametrize("h", [1e-5, 1e-3])
def test_the_current_follows_its_closed_form_under_the_held_voltage(h):
    """Mechanics frozen (m, I = 1e9: the back-EMF stays below 1e-7 V): over each sample the current is
    i(t) = u/R_m + (i(t_k) - u/R_m) exp(-R_m (t - t_k)/L_m) with u the held voltage (here +-12 V from the first
    sample on, the current rising from 0) -- at h = 1e-5 along the transient, at h = 1 ms (R_m h/L_m = 14.9,
    where RK4 is unstable) from sample to sample.  A wrong sign of
    the exponent overflows, a wrong exponent misses the transient, an integrating-factor RK4 (Lawson)
    settles at 2.5 times u/R_m."""
    res = run_params(
        params(*FROZEN, "sim.laps=0.002", f"sim.step={h}", f"sim.record_dt={h}", "sim.integrator=exponential")
    )
    s, pl = res.signals, res.params.plant
    lam = pl.R_m / pl.L_m
    assert np.abs(s["u_hold_r"]).max() == 12.0, "the held voltage is not at its limit: the test measures less"
    k = round(1e-3 / h)  # steps per sample
    t = s["t"]
    for name, u_name in (("i_r", "u_hold_r"), ("i_l", "u_hold_l")):
        i, u = s[name], s[u_name]
        for j in range(0, len(t) - k, k):  # sample j: voltage u[j + 1] held (set at the sample's start)
            seg = slice(j, j + k + 1)
            uj = u[j + 1]
            want = uj / pl.R_m + (i[j] - uj / pl.R_m) * np.exp(-lam * (t[seg] - t[j]))
            assert i[seg] == pytest.approx(want, rel=1e-6, abs=1e-9), (name, j)


def test_the_driver_lag_follows_its_closed_form():
    """With a 2 ms driver lag at h = 1 ms: u_act(t_k + h) = u + (u_act(t_k) - u) exp(-h/lag), u the held voltage."""
    lag, h = 2e-3, 1e-3
    res = run_params(
        params(
            *FROZEN,
            "sim.laps=0.01",
            f"sim.step={h}",
            f"sim.record_dt={h}",
            f"digital.actuator_lag={lag}",
            "sim.integrator=exponential",
        )
    )
    s = res.signals
    for a, u in (("u_act_r", "u_hold_r"), ("u_act_l", "u_hold_l")):
        want = s[u][1:] + (s[a][:-1] - s[u][1:]) * math.exp(-h / lag)
        assert s[a][1:] == pytest.approx(want, rel=1e-12, abs=1e-12)
        assert np.abs(s[a]).max() > 1.0


def test_integrator_key_is_checked():
    with pytest.raises(ConfigError, match=r"sim\.integrator.*must be one of rk4, exponential"):
        params("sim.integrator=lawson")
    with pytest.raises(ConfigError, match=r"sim\.integrator.*needs a sampled controller"):
        params("sim.integrator=exponential")
    # the exponential step may exceed RK4's limits on the exposed pole and on the driver's lag
    params(
        "digital.sample_time=1e-3",
        "sim.step=1e-3",
        "sim.u_max=12.0",
        "digital.actuator_lag=1e-3",
        "sim.integrator=exponential",
    )
    with pytest.raises(ConfigError, match=r"sim\.step"):
        params("digital.sample_time=1e-3", "sim.step=1e-3", "sim.u_max=12.0")
    # and the NESO's: a sampled controller advances it at the samples, not in the integrator's stages
    params("digital.sample_time=1e-2", "sim.step=1e-2", "sim.integrator=exponential")
    with pytest.raises(ConfigError, match=r"sim\.step.*NESO bandwidth"):
        params("sim.step=1e-2")


# runs of the digital reading and of the digital study (conf/reading/digital_1khz.yaml, conf/study/digital.yaml)
# whose RK4 ladder converges (1e-4 -> 2.5e-5 changes RMS by < 1e-3); in the study's other cells the loop is
# sensitive (encoder counts, chattering at the voltage limit) and any two integrations differ by the
# reading's seed-sized spread (REPORT's digital tie band), RK4's own 1e-4 -> 2.5e-5 change included
CONVERGED = [
    ("reading=digital_1khz", "controller=group1"),
    ("digital.sample_time=5e-4", "controller=group2", "+sensing=ideal"),
    ("digital.sample_time=1e-3", "controller=group1", "+sensing=qbot2", "sim.u_max=12.0"),
]


@pytest.mark.parametrize("cell", CONVERGED, ids=lambda c: " ".join(c))
def test_at_the_sample_period_it_is_as_close_to_the_converged_reference_as_rk4_at_a_tenth(cell):
    """The exponential run at h = the sample time (0.5 or 1 ms) against the 0.1 ms RK4 reference and RK4 at
    2.5e-5 s: it is at least as close to the 2.5e-5 run as the 0.1 ms reference is (measured: 1e-6 against
    3e-4 to 5e-4), so it agrees with the 0.1 ms reference within that reference's own step error."""
    base = ["trajectory=circle", "speed_level=1", "neso=true", "sim.laps=0.5", *cell]
    ts = params(*base, "sim.step=2.5e-5", "sim.integrator=rk4").digital.sample_time
    rms = {}
    for tag, extra in (  # the integrator named in each: the digital reading's own is the exponential one
        ("fine", ["sim.step=2.5e-5", "sim.integrator=rk4"]),
        ("rk4", ["sim.step=1e-4", "sim.integrator=rk4"]),
        ("exp", [f"sim.step={ts}", "sim.integrator=exponential"]),
    ):
        rms[tag] = np.array([run_params(params(*base, *extra)).metrics[k] for k in ("RMS_xy", "RMS_theta")])
    band = np.abs(rms["rk4"] / rms["fine"] - 1).max()  # the 0.1 ms reference's own step error
    err = np.abs(rms["exp"] / rms["fine"] - 1).max()
    assert 1e-5 < band < 1e-3, f"not a converging cell: the RK4 ladder moves RMS by {band:.2e}"
    assert err <= max(band, 2e-6), (err, band)
    assert np.abs(rms["exp"] / rms["rk4"] - 1).max() <= 2 * band


def study_sample_times() -> list[float]:
    """The sample times the digital study sweeps (conf/study/digital.yaml)."""
    import yaml

    from replication.layout import CONF_DIR

    study = yaml.safe_load((CONF_DIR / "study" / "digital.yaml").read_text())
    return [float(t) for t in str(study["hydra"]["sweeper"]["params"]["digital.sample_time"]).split(",")]


def test_the_digital_targets_run_the_exponential_integrator_at_the_sample_period():
    """`make digital` (reading=digital_1khz, every one of its 54 cells) and every sample time of the digital
    study integrate with the exponential integrator at the run's own sample period, not RK4 at 0.1 ms (the
    sample period divides the record interval: the step check passes)."""
    from replication.running.compose import table_overrides

    reading = [RunParams.from_cfg(c) for c in compose_all(table_overrides(["reading=digital_1khz"]))]
    study = [params("+study=digital", f"digital.sample_time={ts}") for ts in study_sample_times()]
    assert len(reading) == 54 and len(study) == 7
    for p in reading + study:
        assert p.sim.integrator == "exponential"
        assert p.sim.step == p.digital.sample_time
    assert {p.sim.step for p in reading} == {1e-3}
    assert sorted(p.sim.step for p in study) == sorted(study_sample_times())
