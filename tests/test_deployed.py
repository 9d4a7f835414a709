"""The first-order variants' building blocks (model/singular_perturbation.py, the variants' configuration, the
anti-windup, the records analysis/deployed.py reads): each on a case whose answer is known.

- (SP1)'s B_0, A_0 are eps B_m, eps C_m and the motors' quasi-steady physics; (SP2)'s closed forms are the
  matrix exponential of the channel with its driver, also at the degenerate a0 = -1/tau and without a driver;
- proposed_dt refuses a continuous controller, proposed_sp a continuous RK4 step that cannot hold the
  uncancelled electrical pole, each in one message naming the key;
- the clamp holds E while a wheel's voltage is at the limit and e would grow |E|, and without it E winds up;
- a run recorded every sample, read every tenth row, is the run recorded every 10 ms (what deployed.py does);
- the recorded F_0 is the residual of (SP1) on the true robot (its A_0, B_0 and the driver's output).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from replication.analysis.deployed import every
from replication.analysis.features import features
from replication.engine.params import ConfigError
from replication.engine.simulation import run_params
from replication.model.singular_perturbation import first_order_coefficients, zoh_channel

PROFILE = ("reading=digital_1khz",)


def test_first_order_model_is_the_L_m_limit_of_7(params_of):
    p = params_of("controller=proposed_sp", *PROFILE)
    pl = p.plant
    a0v, a0w, b0v, b0w = first_order_coefficients(p.kernel())
    eps = pl.L_m / pl.R_m
    assert np.allclose([b0v, b0w, a0v, a0w], [eps * pl.B_v, eps * pl.B_w, eps * pl.C_v, eps * pl.C_w])
    # the motors at their quasi-steady current i = (u - k_e N omega_w)/R_m in the body equations (4)-(5)
    g = pl.N * pl.k_tau / pl.r
    assert np.isclose(b0v, g / (pl.m * pl.R_m)) and np.isclose(b0w, pl.R * g / (pl.I * pl.R_m))
    assert np.isclose(a0v, -2 * g * pl.emf_gain / (pl.m * pl.R_m))
    assert np.isclose(a0w, -2 * pl.R**2 * g * pl.emf_gain / (pl.I * pl.R_m))


@pytest.mark.parametrize("tau", [0.0, 1e-3, 5e-3, "degenerate"])
@pytest.mark.parametrize("Ts", [1e-4, 1e-3, 1e-2])
def test_zoh_closed_forms_are_the_matrix_exponential(Ts, tau):
    a0, b0 = -8.9, 4.5
    if tau == "degenerate":  # a0 = -1/tau: the divided differences' limits
        tau = -1.0 / a0
    e0, phi12, gam1, gamF, ad = zoh_channel(a0, b0, Ts, tau)
    if tau == 0.0:
        M = expm(np.array([[a0, b0, 1.0], [0, 0, 0], [0, 0, 0]]) * Ts)  # (V, mu held, F_0 held)
        want = (M[0, 0], 0.0, M[0, 1], M[0, 2], 0.0)
    else:
        lam = 1.0 / tau
        M = expm(np.array([[a0, b0, 0, 1.0], [0, -lam, lam, 0], [0, 0, 0, 0], [0, 0, 0, 0]]) * Ts)
        want = (M[0, 0], M[0, 1], M[0, 2], M[0, 3], M[1, 1])
    assert np.allclose((e0, phi12, gam1, gamF, ad), want, rtol=1e-9, atol=1e-15), (Ts, tau)


def test_discrete_law_refuses_a_continuous_controller(params_of):
    with pytest.raises(ConfigError, match=r"controller\.dynamic\.law.*digital\.sample_time > 0"):
        params_of("controller=proposed_dt")


def test_continuous_first_order_law_needs_a_step_for_the_uncancelled_pole(params_of):
    with pytest.raises(ConfigError, match=r"sim\.step.*first-order law"):
        params_of("controller=proposed_sp")
    assert params_of("controller=proposed_sp", "sim.step=1e-4").sim.step == 1e-4


@pytest.mark.parametrize("variant", ["proposed_sp", "proposed_dt"])
def test_clamp_holds_E_at_the_limit_and_none_winds_up(params_of, variant):
    """A 3 V supply on the eight's start (whose command asks for more): with the clamp, E stands still at
    every sample where a wheel is at the limit and e would grow |E| (to round-off), and stays far smaller
    than without it."""
    o = (f"controller={variant}", *PROFILE, "trajectory=eight", "sim.u_max=3", "sim.laps=0.05", "sim.record_dt=1e-3")
    s = run_params(params_of(*o)).signals
    free = run_params(params_of(*o, "controller.dynamic.anti_windup=none")).signals
    # row k records the sample at t_k: its error e(k) and voltage, and the states after it, so E(k) is row k-1's
    at = (np.maximum(np.abs(s["u_hold_r"]), np.abs(s["u_hold_l"])) >= 3.0)[1:]
    for c, e in (("v", "e_v"), ("w", "e_omega")):
        E, err = s[f"Ei_{c}"], s[e]
        grows = at & (err[1:] * E[:-1] > 0)
        assert grows.sum() > 10, "the limit was never active with e growing |E|: the test measured nothing"
        assert np.abs(np.diff(E))[grows].max() < 1e-12
        assert np.abs(np.diff(E))[~at].max() > 0, "E never integrates"
        assert np.abs(free[f"Ei_{c}"]).max() > 3 * np.abs(E).max()


def test_a_sample_record_read_every_tenth_row_is_the_10ms_record(params_of):
    o = ("controller=proposed_sp", *PROFILE, "trajectory=square", "sim.laps=0.3")
    fine = run_params(params_of(*o, "sim.record_dt=1e-3"))
    coarse = run_params(params_of(*o))
    thin = every(fine, 10)
    assert thin.config["sim"]["record_dt"] == coarse.config["sim"]["record_dt"]
    for k in coarse.signals:
        assert np.array_equal(thin.signals[k], coarse.signals[k]), k
    a, b = features(thin), features(coarse)
    assert all(a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])) for k in b)


def test_recorded_F0_is_the_residual_of_the_first_order_model(params_of):
    p = params_of("controller=proposed_dt", *PROFILE, "sim.laps=0.1", "disturbance.entry=force")
    s = run_params(p).signals
    a0v, a0w, b0v, b0w = first_order_coefficients(p.kernel())
    assert np.allclose(s["F0_v"], s["dv"] - a0v * s["v"] - b0v * (s["u_r"] + s["u_l"]), atol=1e-9)
    assert np.allclose(s["F0_w"], s["domega"] - a0w * s["omega"] - b0w * (s["u_r"] - s["u_l"]), atol=1e-9)
    assert np.abs(s["F0_v"]).max() > 0
