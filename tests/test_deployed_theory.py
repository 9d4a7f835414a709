"""The first-order variants of the proposed law (REPORT.md Appendix K) against their own bounds, on the models
they were designed on and in closed loop at the sample rate they are meant for (1 kHz, the digital profile).

proposed_sp (model/ptnftsmc_sp.py), on the singularly perturbed model (SP1):
  1. continuous design (a sample period of 10 us, F_0 = 0): S reaches the sat() layer before T3 from every
     start of theory.py's grid, for every T3 the closed-loop study sweeps, and the slowest start uses most of it;
  2. sampled at 1 kHz with the voltage held: still before T3 (the sampled law loses no reaching time).
proposed_dt (model/ptnftsmc_dt.py), on its exact discretisation (SP2) with the 1 ms driver:
  3. S = 0 (to round-off) at every sample from T3 on, from every start, for every T3: the discrete reaching
     law (L8) keeps the predefined time exactly, not only to a layer;
  4. with a disturbance and the observer: |S| stays inside the band max(Delta_max, s_bar), Ts Rch(s_bar) =
     Delta_max, that Appendix K.2 derives from the largest landing error Delta_max (measured on the same run).
Both, observers: the continuous ESO's error polynomial is (s + w0)^2, the discrete one's error matrix has
the double eigenvalue exp(-w0 Ts); each estimates a constant F_0 on its design model.
Both, closed loop on the robot at 1 kHz (digital profile: +-12 V, 1 ms driver, exponential integrator):
  5. Theorem 1's T2: zeta settles below 1 mm before T2 over the initial transient, from the paper's initial
     conditions on every path and speed, with exact sensing (with the Qbot 2 sensor set zeta is not within
     5 sd of the pose noise by T2 in every cell: not claimed);
  6. neither reads dV/dt: their runs under the three dV/dt sources are bit-identical;
  7. Theorem 1's T2 from a grid of initial pose errors (the closed-loop study's starting poses), at 1 kHz
     without the voltage limit (the kinematic proof assumes the inner loop tracks).
Both, sign and gains, against formulas typed here (Lemma 1's gains for T3, (L5) and (L8) on a known state):
  8. proposed_dt's first step from S(0) lands on S*(1) = S(0) - Ts Rch(S(0)); proposed_sp's first step moves S
     by -Ts Rch(S(0)) to first order in Ts: a flipped sign or a changed gain in either law fails.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from replication.analysis.deployed_theory import design_run, reach_times
from replication.analysis.theory import t3_grid
from replication.engine.simulation import run_params
from replication.layout import paths, speeds
from replication.model.gains import predefined_time_gains
from replication.model.metrics import settle_time
from replication.model.singular_perturbation import first_order_coefficients, zoh_channel

PROFILE = ("reading=digital_1khz",)
EXACT_SENSING = ("digital.encoder_counts=0", "digital.pose_noise_xy=0", "digital.pose_noise_theta=0")
ROUND_OFF = 1e-9  # |S| that counts as 0 for the discrete law (S is O(1) at the start)


DESIGN = ("sim.u_max=inf",)  # the design models have no voltage limit (the proofs do not)


def sp(params_of, *o):
    """proposed_sp at the profile's sample period, for its design model."""
    return params_of("controller=proposed_sp", *PROFILE, *DESIGN, *o)


def dt(params_of, *o):
    """proposed_dt at the profile's sample period and driver, for its design model."""
    return params_of("controller=proposed_dt", *PROFILE, *DESIGN, *o)


@pytest.mark.parametrize("T3", t3_grid())
def test_sp_reaches_layer_before_T3_continuous(params_of, T3):
    p = sp(params_of, f"controller.dynamic.T3={T3}", "neso=false")
    layer = p.controller.dynamic.sat_layer
    res = reach_times(p, layer, 1.5 * T3 + 0.2, 1e-5)
    late = [r for r in res if r[0] > T3]
    assert not late, f"T3={T3}: S outside |S|<={layer} after T3 for (t, E0, e0) = {late[:5]}"
    assert max(r[0] for r in res) > 0.4 * T3, "the bound should be nearly used by the slowest start"


def test_sp_reaches_layer_before_T3_at_1khz(params_of):
    p = sp(params_of, "neso=false")
    T3, layer = p.controller.dynamic.T3, p.controller.dynamic.sat_layer
    res = reach_times(p, layer, 1.5 * T3 + 0.2, 1e-3)
    late = [r for r in res if r[0] > T3]
    assert not late, f"S outside |S|<={layer} after T3 at 1 kHz for (t, E0, e0) = {late[:5]}"


@pytest.mark.parametrize("T3", t3_grid())
def test_dt_S_is_zero_from_T3_on(params_of, T3):
    p = dt(params_of, f"controller.dynamic.T3={T3}", "neso=false")
    res = reach_times(p, ROUND_OFF, 1.5 * T3 + 0.2, p.digital.sample_time)
    late = [r for r in res if r[0] > T3]
    assert not late, f"T3={T3}: S != 0 after T3 for (t, E0, e0) = {late[:5]}"
    assert max(r[0] for r in res) > 0.4 * T3, "the bound should be nearly used by the slowest start"


def _rch(k, s):
    """Rch(s) of (L8) for s >= 0 (the reaching rate of block k)."""
    phi = k.sat_layer
    return k.c1 * s + k.c2 * s ** (1 - k.eps) + k.c3 * s ** (1 + k.eps) + k.c4 * (min(s / phi, 1.0) if phi else 1.0)


def test_dt_ultimate_band_with_disturbance(params_of):
    """F_0 = 2 sin(3 t) + 1 [m/s^2, rad/s^2] with the observer on: the law lands S(k+1) off (L8)'s S*(k+1) by
    Delta(k); after T3 and the observer's transient |S| stays within b = max(Delta_max, s_bar),
    Ts Rch(s_bar) = Delta_max (Appendix K.2: |S(k+1)| <= g(|S(k)|) + Delta_max with g(s) = max(0, s - Ts Rch(s))
    nondecreasing), and the band lies far inside the sat() layer."""
    p = dt(params_of, "neso=true")
    k, Ts = p.controller.dynamic, p.digital.sample_time
    T = 2.0
    t = np.arange(round(T / Ts)) * Ts
    F = np.column_stack([2 * np.sin(3 * t) + 1, 2 * np.sin(3 * t) + 1])
    rec = design_run(p, (0.5, -0.5), (0.3, 0.3), T, Ts, F)
    after = (rec[:, 0] >= k.T3 + 10 / p.observer.omega0)[1:]
    for c in (1, 2):
        S = rec[:, c]
        target = np.sign(S[:-1]) * np.maximum(0, np.abs(S[:-1]) - Ts * np.array([_rch(k, abs(x)) for x in S[:-1]]))
        worst = float(np.abs(S[1:] - target)[after].max())
        s_bar = brentq(lambda s, d=worst: Ts * _rch(k, s) - d, 0.0, 1e3)
        assert worst > 0, "the disturbance did not reach S: the test measured nothing"
        b = max(worst, s_bar)
        assert np.abs(S[1:])[after].max() <= b * (1 + 1e-9), (c, np.abs(S[1:])[after].max(), worst, s_bar)
        assert b < 0.1 * k.sat_layer, f"the band {b:.3g} is not small against the layer"


def test_sp_observer_error_polynomial_is_the_bandwidth_rule(params_of):
    p = sp(params_of)
    w0 = p.observer.omega0
    A = np.array([[-2 * w0, 1.0], [-(w0**2), 0.0]])  # (L6)'s linear error system for (V~, F0~)
    assert np.allclose(np.poly(A), np.poly([-w0, -w0]))


def test_dt_observer_eigenvalues_are_the_exact_images(params_of):
    p = dt(params_of)
    k, Ts, w0 = p.controller.dynamic, p.digital.sample_time, p.observer.omega0
    a0v, a0w, b0v, b0w = first_order_coefficients(p.kernel())
    z0 = math.exp(-w0 * Ts)
    for a0, b0 in ((a0v, b0v), (a0w, b0w)):
        e0, _, _, gamF, _ = zoh_channel(a0, b0, Ts, k.driver_lag)
        l1, l2 = e0 + 1 - 2 * z0, (1 - z0) ** 2 / gamF
        M = np.array([[e0 - l1, gamF], [-l2, 1.0]])
        assert np.allclose(np.poly(M), np.poly([z0, z0]), atol=1e-12)


@pytest.mark.parametrize("variant", ["proposed_sp", "proposed_dt"])
def test_observer_estimates_constant_F0(params_of, variant):
    """F_0 = (1 m/s^2, -0.5 rad/s^2) on the design model: the estimate is within 1 % of it after 10 / w0; each
    variant at the period of its design (proposed_sp: continuous, 10 us; proposed_dt: its sample period)."""
    p = params_of(f"controller={variant}", *PROFILE, *DESIGN, "neso=true")
    Ts = p.digital.sample_time if variant == "proposed_dt" else 1e-5
    n = round(0.5 / Ts)
    F = np.tile([1.0, -0.5], (n, 1))
    # the estimate is not recorded by the design loop: the law's landing error is, and with an exact
    # estimate S follows (L8) / (L5) as without a disturbance; compare against the undisturbed run
    ref = design_run(p, (0.0, 0.0), (0.1, 0.1), 0.5, Ts)
    dis = design_run(p, (0.0, 0.0), (0.1, 0.1), 0.5, Ts, F)
    late = ref[:, 0] >= 10 / p.observer.omega0
    assert np.abs(dis[late, 3:5] - ref[late, 3:5]).max() < 1e-2 * 0.1


def _zeta_settling(res):
    from replication.analysis.features import initial_period

    s = res.signals
    pre = initial_period(s["t"], res.config)
    return s["t"][pre], s["zeta"][pre]


CELLS = [(path, lvl) for path in paths() for lvl in range(len(speeds(path)))]


@pytest.mark.slow  # 36 runs of the robot
@pytest.mark.parametrize("variant", ["proposed_sp", "proposed_dt"])
@pytest.mark.parametrize("path,lvl", CELLS)
def test_T2_in_closed_loop_at_1khz(params_of, variant, path, lvl):
    base = (f"controller={variant}", *PROFILE, f"trajectory={path}", f"speed_level={lvl}", "neso=true")
    p = params_of(*base, *EXACT_SENSING)
    T2 = p.controller.kinematic.T2
    t, z = _zeta_settling(run_params(p))
    assert settle_time(t, z, 1e-3) <= T2, f"{variant} {path} level {lvl}: zeta above 1 mm after T2 (exact sensing)"


@pytest.mark.parametrize("variant", ["proposed_sp", "proposed_dt"])
def test_variants_read_no_dvdt(params_of, variant):
    runs = [
        run_params(params_of(f"controller={variant}", *PROFILE, "sim.laps=0.2", f"digital.dvdt_source={s}"))
        for s in ("measured", "neso", "difference")
    ]
    for r in runs[1:]:
        for name in ("x", "y", "theta", "u_r", "u_l"):
            assert np.array_equal(r.signals[name], runs[0].signals[name]), name


def test_lemma1_gains_shared_with_the_paper(params_of):
    """The variants' c1..c3 are Lemma 1's for T3, as the paper's law's are (a sign or factor change in either
    law's gains fails here)."""
    for variant in ("proposed_sp", "proposed_dt"):
        k = params_of(f"controller={variant}", *PROFILE).controller.dynamic
        assert np.allclose((k.c1, k.c2, k.c3), predefined_time_gains(k.eps, k.T3))


def _rch_typed(S: float, eps: float, T3: float, c4: float, layer: float) -> float:
    """Lemma 1's reaching rate for T3, typed from REPORT.md Appendix K (not from the package): c1 = 2/(eps T3),
    c2 = c1 2^(eps/2 - 1), c3 = c1 2^(-eps/2 - 1), plus c4 sat(S/phi)."""
    c1 = 2.0 / (eps * T3)
    c2, c3 = c1 * 2.0 ** (eps / 2 - 1), c1 * 2.0 ** (-eps / 2 - 1)
    a = abs(S)
    return math.copysign(c1 * a + c2 * a ** (1 - eps) + c3 * a ** (1 + eps) + c4 * min(a / layer, 1.0), S)


@pytest.mark.parametrize("E0,e0", [(0.5, 0.2), (-0.3, 0.4), (0.05, -0.6), (-1.0, -0.1)])
def test_dt_first_step_lands_on_the_reaching_law(params_of, E0, e0):
    p = dt(params_of, "neso=false")
    k, Ts = p.controller.dynamic, p.digital.sample_time
    rec = design_run(p, (E0, -E0), (e0, e0), 2 * Ts, Ts)
    for c in (1, 2):
        S0, S1 = rec[0, c], rec[1, c]
        want = S0 - Ts * _rch_typed(S0, k.eps, k.T3, k.c4, k.sat_layer)
        want = 0.0 if want * S0 <= 0 else want
        assert S0 != 0 and want != 0 and S1 == pytest.approx(want, rel=1e-9, abs=1e-15), (c, S0, S1, want)


@pytest.mark.parametrize("E0,e0", [(0.5, 0.2), (-0.3, 0.4), (0.05, -0.6), (-1.0, -0.1)])
def test_sp_first_step_moves_S_at_the_reaching_rate(params_of, E0, e0):
    """(L5) with F_0 = 0: dS/dt = -Rch(S) where |e| is above the floor; at Ts = 1 us the first step's
    (S(1) - S(0))/Ts is that rate to 1e-3."""
    p = sp(params_of, "neso=false")
    k, Ts = p.controller.dynamic, 1e-6
    rec = design_run(p, (E0, -E0), (e0, e0), 2 * Ts, Ts)
    for c in (1, 2):
        S0, S1 = rec[0, c], rec[1, c]
        rate = -_rch_typed(S0, k.eps, k.T3, k.c4, k.sat_layer)
        assert (S1 - S0) / Ts == pytest.approx(rate, rel=1e-3), (c, S0, (S1 - S0) / Ts, rate)


def _initial_poses() -> list[str]:
    """The closed-loop study's starting poses (conf/study/predefined_times.yaml)."""
    from replication.running.compose import study_grid

    return study_grid("predefined_times", "trajectory.initial_pose")


@pytest.mark.slow  # 8 runs of the robot
@pytest.mark.parametrize("variant", ["proposed_sp", "proposed_dt"])
@pytest.mark.parametrize("pose", _initial_poses())
def test_T2_from_a_grid_of_initial_poses_at_1khz(params_of, variant, pose):
    """Exact sensing, 1 ms driver, the circle, no voltage limit (Theorem 1 assumes the inner loop tracks V_c;
    with the +-12 V limit the farthest start settles just after T2): zeta below 1 mm before T2 from
    every starting pose."""
    p = params_of(
        f"controller={variant}",
        *PROFILE,
        *EXACT_SENSING,
        *DESIGN,
        "trajectory=circle",
        f"trajectory.initial_pose={pose}",
        "sim.laps=0.25",
    )
    T2 = p.controller.kinematic.T2
    t, z = _zeta_settling(run_params(p))
    assert np.abs(z).max() > 1e-3, "zeta never left 1 mm: the test measures nothing"
    assert settle_time(t, z, 1e-3) <= T2, f"{variant} from {pose}: zeta above 1 mm after T2"
