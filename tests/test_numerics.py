"""First principles that pin the numerics under every optimisation: the RK4 step has local error O(h^5)
(main loop and theory loops), RMS (44) is a root mean square, the disturbance has the configured mean and
variance inside its window, zero outside, held for its sample time, and with c4 = 0 and no layer the
proof placement of Theorem 2 makes dS/dt = -Rch exactly, so S reaches a level when Lemma 1 says."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from replication.analysis.reduced_loops import kinematic_loop, pose_for_error, velocity_loop, with_dynamic
from replication.engine.simulation import initial_state, integrate
from replication.model.disturbance import noise_sequence
from replication.model.gains import lemma1_settling_time
from replication.model.metrics import rms, rms_of_signal, settle_time

STEPS = (4e-4, 2e-4, 1e-4)


def _ratios(err):
    err = np.asarray(err)
    return err[:-1] / err[1:]


def test_closed_loop_rk4_local_error_is_fifth_order(params_of):
    """One step of the compiled loop against 64 steps of h/64, at h, h/2, h/4: the error ratio is 2^5 = 32
    (an integrator of order q gives 2^(q+1); equal stage weights would give 4).  Group 2 from a pose error:
    every switching term is away from its switch over one step, so the right-hand side is smooth there."""
    p = params_of("controller=group2", "trajectory.initial_pose=[0.3,-0.2,0.4]")
    k = p.kernel()
    x0 = initial_state(p, k)
    noise = np.zeros((4, 2))

    def step(h, n):
        return integrate(x0, k, noise, 10**9, h, n, n, np.zeros((1, 3)), 0)[-1]

    err = [np.linalg.norm(step(h, 1) - step(h / 64, 64)) for h in STEPS]
    r = _ratios(err)
    assert np.all((r > 26) & (r < 38)), f"one-step errors {err} at h = {STEPS}: ratios {r} (want about 32)"


def test_theory_loop_rk4_local_error_is_fifth_order(params_of):
    """The same for the Theorem-1 loop of theory.py (its own stage sequence, the shared nodes and weights)."""
    p = params_of()
    k = p.kernel()
    pose = pose_for_error(np.array([0.5, -0.4, 0.3]), k)
    steps = (2e-2, 1e-2, 5e-3)  # the kinematic loop is slow (rates of a few 1/s): larger steps, same ratio
    err = [
        np.linalg.norm(kinematic_loop(pose, k, h, 1)[-1, 1:] - kinematic_loop(pose, k, h / 64, 64)[-1, 1:])
        for h in steps
    ]
    r = _ratios(err)
    assert np.all((r > 26) & (r < 38)), f"one-step errors {err}: ratios {r} (want about 32)"


@pytest.mark.parametrize("c", [-2.5, 0.0, 1e-3, 7.0])
def test_rms_of_a_constant_is_its_magnitude(c):
    t = np.linspace(0.0, 3.0, 301)
    assert rms_of_signal(t, np.full_like(t, c)) == pytest.approx(abs(c), rel=1e-12, abs=1e-15)
    assert rms(c * c * 3.0, 3.0) == pytest.approx(abs(c), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("A,P,periods", [(1.0, 2.0, 1), (0.3, 0.5, 7), (4.0, 10.0, 3)])
def test_rms_of_a_sinusoid_over_whole_periods(A, P, periods):
    t = np.linspace(0.0, P * periods, 20001)
    y = A * np.sin(2 * np.pi * t / P + 0.3)
    assert rms_of_signal(t, y) == pytest.approx(A / math.sqrt(2), rel=1e-6)
    # two components: the Euclidean norm (e_x, e_y) of RMS_xy; and RMS scales linearly
    assert rms_of_signal(t, y, np.full_like(t, A)) == pytest.approx(A * math.sqrt(1.5), rel=1e-6)
    assert rms_of_signal(t, 3.0 * y) == pytest.approx(3.0 * rms_of_signal(t, y), rel=1e-12)


def test_settle_time_never_and_always():
    t = np.arange(5.0)
    assert settle_time(t, np.array([1, 1, 0, 0, 0.0]), 0.5) == 2.0
    assert settle_time(t, np.zeros(5), 0.5) == 0.0
    assert settle_time(t, np.array([0, 0, 0, 0, 1.0]), 0.5) == math.inf


@pytest.mark.parametrize("mean,variance", [(5.0, 0.1), (-1.0, 4.0), (0.0, 0.0)])
def test_disturbance_moments_window_and_hold(params_of, mean, variance):
    p = params_of(
        f"disturbance.mean={mean}",
        f"disturbance.variance={variance}",
        "disturbance.sample_time=0.01",
        "disturbance.t1=0.2",
        "disturbance.t2=0.8",
    )
    T = 400.0
    f = noise_sequence(p, T)
    t = np.arange(f.shape[0]) * p.disturbance.sample_time
    inside = (t >= 0.2 * T - 1e-12) & (t < 0.8 * T - 1e-12)
    assert np.all(f[~inside] == 0.0), "disturbance outside its window"
    x = f[inside].ravel()
    n = x.size
    sd = math.sqrt(variance)
    assert abs(x.mean() - mean) <= 5 * sd / math.sqrt(n) + 1e-12, (x.mean(), mean, n)
    assert abs(x.var(ddof=1) - variance) <= 5 * variance * math.sqrt(2 / (n - 1)) + 1e-12, (x.var(), variance)


def test_disturbance_is_held_between_samples_in_the_loop(params_of):
    """Recorded at every step, the lumped disturbance the plant sees is constant within each sample time
    and jumps at its boundaries (with mean 0 and variance 1, successive samples differ)."""
    p = params_of(
        "disturbance.mean=0.0",
        "disturbance.variance=1.0",
        "disturbance.t1=0.0",
        "disturbance.t2=1.0",
        "sim.laps=0.02",
        "sim.record_dt=1e-3",
        "controller=group1",
    )
    from replication.engine.simulation import run_params

    res = run_params(p)
    fm = res.signals["F_m_v"]
    hold = round(p.disturbance.sample_time / p.sim.step)
    f = noise_sequence(p, p.duration)
    for j in range(fm.size // hold - 1):
        seg = fm[j * hold + 1 : (j + 1) * hold]
        np.testing.assert_allclose(seg, f[j, 0], rtol=1e-6, atol=1e-6, err_msg=f"sample {j}")


def test_reaching_time_equals_lemma1_with_c4_zero_and_no_layer(params_of):
    """With c4 = 0 and sign instead of sat, reaching = proof gives dS/dt = -(c1 S + c2 sig^(1-eps) +
    c3 sig^(1+eps)) exactly (|de| stays above the floor), so |S| falls to tol at
    T3 (z0/(1+z0) - z_tol/(1+z_tol)), z = (S^2/2)^(eps/2), Lemma 1 read backwards; to within 2 steps."""
    # built directly (theory.with_dynamic): the floor 1e-12 is far too fast for the closed loop's step check,
    # and it must never act here, since |de| stays above it on the reduced loop integrated at h = 1e-4
    p = with_dynamic(c4=0.0, sat_layer=0.0, edot_floor=1e-12)
    k, d = p.kernel(), p.controller.dynamic
    h, tol = 1e-4, 1e-3
    for e0, de0 in itertools.product((-2.0, -0.1, 0.5, 3.0), (-1.0, 0.3, 2.0)):
        rec = velocity_loop(np.array([e0, -e0]), np.array([de0, de0]), k, h, int(1.0 / h))
        for c in (1, 2):
            S0 = rec[0, c]
            if abs(S0) < 10 * tol:
                continue  # starts (almost) on the level already
            want = lemma1_settling_time(abs(S0), d.eps, d.T3) - lemma1_settling_time(tol, d.eps, d.T3)
            got = settle_time(rec[:, 0], rec[:, c], tol)
            assert abs(got - want) <= 2 * h, (
                f"e0={e0} de0={de0} channel {c}: S0={S0:.4f}, reached {tol} at {got:.5f} s, Lemma 1: {want:.5f} s"
            )


def test_square_corners_on_the_grid_converge_at_first_order(compose_cfg):
    """The step study's reading of the square (analysis/studies/step.py, _corner_text): a corner's heading jump
    inside a step costs O(h), so with every corner on the grid of every step (side / speed = 4 s at 0.5 m/s)
    halving h halves the change of RMS_xy (order 1, monotone).  Group 2, NESO on, as in the study."""
    from replication.model.paths.square import SquareParams
    from replication.running.simulate import run

    speed, steps = 0.5, (1e-3, 5e-4, 2.5e-4, 1.25e-4)
    every = SquareParams().lap_time(speed) / 4
    assert all(abs(every / h - round(every / h)) < 1e-9 for h in steps), (every, steps)
    overrides = ["controller=group2", "trajectory=square", "speed_level=2", f"trajectory.speeds=[0.25,0.5,{speed}]"]
    rms_xy = np.array([run(compose_cfg(*overrides, f"sim.step={h}", "neso=true")).metrics["RMS_xy"] for h in steps])
    change = np.abs(np.diff(rms_xy))
    order = np.log2(change[:-1] / change[1:])
    assert np.all((order > 0.8) & (order < 1.2)), f"RMS_xy {rms_xy} at h = {steps}: orders {order}"
