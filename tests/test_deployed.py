"""The first-order variants' building blocks (model/singular_perturbation.py, the variants' configuration, the
anti-windup, the records analysis/deployed.py reads): each on a case whose answer is known.

- (SP1)'s B_0, A_0 are eps B_m, eps C_m and the motors' quasi-steady physics; (SP2)'s closed forms are the
  matrix exponential of the channel with its driver, also at the degenerate a0 = -1/tau and without a driver;
- proposed_dt refuses a continuous controller, proposed_sp a continuous RK4 step that cannot hold the
  uncancelled electrical pole, each in one message naming the key;
- the clamp holds E while a wheel's voltage is at the limit and e would grow |E|, and without it E winds up;
- the ledger's inputs: the variant in the paper's law's place, the baselines kept; its own band on known rows;
- the recorded F_0 is the residual of (SP1) on the true robot (its A_0, B_0 and the driver's output).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy.linalg import expm

from replication.analysis.band import SEED_COLS
from replication.analysis.deployed import PAPER_LAW, ledger_inputs, own_band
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
        assert np.abs(np.diff(E))[~grows].max() > 0, "E never integrates"
        assert np.abs(free[f"Ei_{c}"]).max() > 3 * np.abs(E).max()


def _errors(strategy: str, values: dict, seeds=(0.0, 0.0)) -> pd.DataFrame:
    """Error rows (errors.py's columns) of one cell for the given features."""
    rows = []
    for f, x in values.items():
        row = {"trajectory": "circle", "strategy": strategy, "speed": 0.5, "neso": True, "feature": f, "value": x}
        row |= {"ref": x * 1.01, "step_err": abs(x) * 0.01, "record_dt": 0.01, "seed": 0, "step": 1e-3}
        row |= {c: (x + d if not math.isnan(d) else math.nan) for c, d in zip(SEED_COLS, [0.0, *seeds])}
        rows.append(row)
    return pd.DataFrame(rows)


def test_the_variant_takes_the_papers_law_place_and_the_baselines_stay():
    """ledger_inputs: the variant's cells become "proposed" (features = its error rows' values), the paper's law's
    own profile cells leave, the baselines' stay, in both the feature table and the error rows."""
    E_var = pd.concat(
        [_errors("proposed_dt", {"RMS_xy": 0.02, "RMS_theta": 0.1}), _errors("proposed_sp", {"RMS_xy": 9.0})]
    )
    E_prof = pd.concat([_errors(PAPER_LAW, {"RMS_xy": 1.0, "RMS_theta": 2.0}), _errors("group1", {"RMS_xy": 0.03})])
    F_prof = pd.DataFrame(
        [
            {
                "trajectory": "circle",
                "strategy": PAPER_LAW,
                "speed": 0.5,
                "neso": True,
                "RMS_xy": 1.0,
                "RMS_theta": 2.0,
            },
            {"trajectory": "circle", "strategy": "group1", "speed": 0.5, "neso": True, "RMS_xy": 0.03},
        ]
    )
    F, E = ledger_inputs(E_var, "proposed_dt", F_prof, E_prof)
    assert sorted(F.strategy) == ["group1", PAPER_LAW] and sorted(set(E.strategy)) == ["group1", PAPER_LAW]
    mine = F[F.strategy == PAPER_LAW].iloc[0]
    assert (mine.RMS_xy, mine.RMS_theta) == (0.02, 0.1)
    assert set(E[E.strategy == PAPER_LAW].value) == {0.02, 0.1}
    assert float(F[F.strategy == "group1"].RMS_xy.iloc[0]) == 0.03


def test_own_band_is_the_relative_step_error_and_twice_the_seed_sd():
    E = _errors("proposed_dt", {"RMS_xy": 0.02}, seeds=(0.002, -0.002))
    b = own_band(E).iloc[0]
    assert b.step_rel == pytest.approx(0.01)
    assert b.seed_rel == pytest.approx(2 * np.std([0.02, 0.022, 0.018], ddof=1) / 0.02)


def test_recorded_F0_is_the_residual_of_the_first_order_model(params_of):
    p = params_of("controller=proposed_dt", *PROFILE, "sim.laps=0.1", "disturbance.entry=force")
    s = run_params(p).signals
    a0v, a0w, b0v, b0w = first_order_coefficients(p.kernel())
    assert np.allclose(s["F0_v"], s["dv"] - a0v * s["v"] - b0v * (s["u_r"] + s["u_l"]), atol=1e-9)
    assert np.allclose(s["F0_w"], s["domega"] - a0w * s["omega"] - b0w * (s["u_r"] - s["u_l"]), atol=1e-9)
    assert np.abs(s["F0_v"]).max() > 0
