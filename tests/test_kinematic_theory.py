"""Theorem 1 on our own simulations: the kinematic loop with ideal velocity tracking (V = V_c).

What the proof claims (Section 3.1): zeta = 0 before T2 (Step 1), then e_x, e_theta -> 0 before T1
(Step 2), and the tracking errors reach a set around the origin in predefined time.
What we assert (derivation in replication/kinematic.py):
  1. zeta: |zeta(t)| <= ZETA_TOL for all t >= T2, for >= 50 initial errors spanning 1e-2 .. 1e2 in each
     component, both signs, for several T2; and the worst settling time scales with T2.
  2. e_x, e_theta after zeta = 0: input-to-state stable in k2 atan(e_y): from t_zeta + 2 T1 on,
     |e| <= rho(2 D), D = k2 sup |atan e_y| (+ the sgn(zeta) ripple for e_x).
  3. The paper's stronger claim (e_x, e_theta = 0 within T1 after zeta = 0) fails when e_y(0) is large:
     a strict expected failure, and e_y itself converges only asymptotically (measured behaviour).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from replication.analysis.reduced_loops import initial_errors, kinematic_run, with_kinematic
from replication.analysis.theory import T1_TOL, ZETA_TOL, _start_text, paper_starts, t2_grid
from replication.model.gains import lemma1_settling_time, predefined_time_gains
from replication.model.metrics import settle_time

H = 1e-3
CASES = initial_errors()


def run_case(params_of, e0, T2=2.0, T1=2.0, duration=None, traj="circle"):
    p = params_of(f"trajectory={traj}", f"controller.kinematic.T1={T1}", f"controller.kinematic.T2={T2}")
    return kinematic_run(p, e0, duration or 2 * T2 + 2 * T1 + 2.0), p


def test_case_grid_spans_the_required_range():
    assert len(CASES) >= 50
    for j, lo, hi in ((0, 1e-2, 1e2), (1, 1e-2, 1e2)):
        a = np.abs(CASES[:, j])
        assert a.min() <= lo * 1.0001 and a.max() >= hi * 0.9999
        assert (CASES[:, j] > 0).any() and (CASES[:, j] < 0).any()


@pytest.mark.parametrize("T2", t2_grid())
def test_zeta_settles_before_T2(params_of, T2):
    worst, worst_e = 0.0, None
    for e0 in CASES:
        rec, _ = run_case(params_of, e0, T2=T2, duration=T2 + 3.0)
        t, zeta = rec[:, 0], rec[:, 4]
        ts = settle_time(t, zeta, ZETA_TOL)
        assert ts <= T2, f"T2={T2}: e0={e0}: |zeta| > {ZETA_TOL} until t={ts:.3f} s > T2"
        if ts > worst:
            worst, worst_e = ts, e0
    # The bound is tight, not merely valid: the slowest case uses most of it (Lemma 1: T2 z0/(1+z0)).
    zeta0 = abs(worst_e[0])
    assert worst >= 0.8 * lemma1_settling_time(zeta0, 0.5, T2) - 5 * H, (T2, worst, worst_e)
    assert worst > 0.6 * T2, f"T2={T2}: slowest settling {worst:.3f} s from e0={worst_e} does not scale with T2"


def _rho(g1, g2, g3, eps, level):
    """Inverse of phi(e) = g1 e + g2 e^(1-eps) + g3 e^(1+eps) on e >= 0."""
    if level <= 0:
        return 0.0
    f = lambda e: g1 * e + g2 * e ** (1 - eps) + g3 * e ** (1 + eps) - level  # noqa: E731
    return brentq(f, 0.0, 1e6)


@pytest.mark.parametrize("T1", [1.0, 2.0])
def test_ex_etheta_input_to_state_bound_after_zeta(params_of, T1):
    """From t_zeta + 2 T1 on, |e_x| <= rho_x(2 D_x) and |e_theta| <= rho_theta(2 D_theta)."""
    for e0 in CASES[::2]:
        rec, p = run_case(params_of, e0, T1=T1, duration=2.0 + 2 * T1 + 4.0)
        kin = p.controller.kinematic
        b1, b2, b3 = predefined_time_gains(kin.eps, kin.T1)
        b4 = predefined_time_gains(kin.eps, kin.T2)[0]
        t, ex, ey, eth, zeta = rec.T
        tz = settle_time(t, zeta, ZETA_TOL)
        after = t >= tz
        D_th = kin.k2 * np.abs(np.arctan(ey[after])).max()
        D_x = D_th + kin.b7 + b4 * ZETA_TOL + 1e-3  # + the sgn(zeta) ripple entering de_x = -phi_x + dzeta
        late = t >= tz + 2 * T1
        bx = _rho(kin.k1 + b1, b2, b3, kin.eps, 2 * D_x)
        bth = _rho(b1, b2, b3, kin.eps, 2 * D_th)
        assert np.abs(ex[late]).max() <= bx, f"T1={T1} e0={e0}: max|e_x|={np.abs(ex[late]).max():.4g} > {bx:.4g}"
        assert np.abs(eth[late]).max() <= bth + 1e-9, (
            f"T1={T1} e0={e0}: max|e_th|={np.abs(eth[late]).max():.4g} > {bth:.4g}"
        )


@pytest.mark.xfail(
    strict=True,
    reason="Theorem 1's proof drops the k2 atan(e_y) cross terms (D-PROOF1): "
    "with a large e_y(0), e_x and e_theta are not 0 at t_zeta + T1",
)
def test_paper_claim_ex_etheta_zero_within_T1_after_zeta(params_of):
    for e0 in [(0.0, 10.0, 0.0), (1.0, 100.0, 0.5)]:
        rec, p = run_case(params_of, np.array(e0))
        t, ex, ey, eth, zeta = rec.T
        i = np.searchsorted(t, settle_time(t, zeta, ZETA_TOL) + p.controller.kinematic.T1)
        assert abs(ex[i]) < T1_TOL and abs(eth[i]) < T1_TOL, f"e0={e0}: e_x={ex[i]:.3g}, e_theta={eth[i]:.3g}"


@pytest.mark.xfail(
    strict=True,
    reason="Theorem 1's proof drops the k2 atan(e_y) cross terms (D-PROOF1): even from the paper's own starting "
    "poses (the circle's e = (0, 1 m, 0)) e_x and e_theta are not 0 at t_zeta + T1",
)
def test_paper_claim_within_T1_from_the_papers_own_starts():
    late = [_start_text(r) for r in paper_starts() if r["at_T1"] > T1_TOL]
    assert not late, "; ".join(late)


def test_T1_measurement_at_the_papers_starts_reads_the_loop():
    """The measurement behind the strict xfail above can come out either way: from the circle's start
    e = (0, 1 m, 0) the errors are above the tolerance at t_zeta + T1, from a start 1000 times closer below it;
    and "below for good" is the first record after which they stay below it."""
    from replication.analysis.theory import _step2

    p = with_kinematic()
    T1 = p.controller.kinematic.T1
    for e0, below in (((0.0, 1.0, 0.0), False), ((1e-3, 1e-3, 1e-3), True)):
        rec = kinematic_run(p, e0, 2 * p.controller.kinematic.T2 + 4 * T1 + 4.0)
        r = _step2(rec, T1)
        assert (r["at_T1"] < T1_TOL) == below, (e0, r)
        t, ex, ey, eth, zeta = rec.T
        i = np.searchsorted(t, r["t_zeta"] + r["after_zeta"] - 1e-9)
        big = np.maximum(np.abs(ex), np.abs(eth))
        assert big[i:].max() < T1_TOL and (i == 0 or big[i - 1] >= T1_TOL), (e0, r)


def test_ey_converges_only_asymptotically(params_of):
    """Measured: e_y reaches 1 cm from every start, but the time grows without bound with e_y(0)
    (about 250 s from 100 m): no predefined-time bound holds for e_y."""
    times = []
    for ey0 in (0.1, 1.0, 10.0, 100.0):
        rec, p = run_case(params_of, np.array([0.0, ey0, 0.0]), duration=300.0)
        times.append(settle_time(rec[:, 0], rec[:, 2], 1e-2))
    assert all(ts < 300.0 for ts in times), f"e_y did not reach 1 cm within 300 s: {times}"
    assert times[1] > 2.0 + 2.0, f"e_y from 1 m settled by T1 + T2: {times}"
    assert all(a < b for a, b in zip(times, times[1:])), f"e_y settling times {times} do not grow with e_y(0)"
    assert times[-1] > 10 * (2.0 + 2.0), times


@pytest.mark.parametrize("ey0", [-10.0, -1.0, -0.1, -0.01, 0.01, 0.1, 1.0, 10.0])
def test_k2_term_removes_persisting_ey(params_of, ey0):
    """Abstract and Section 1: without a y-error term in omega_c, e_y persists once e_x and e_theta are 0.
    From (0, e_y0, 0): with k2 = 0 the law leaves e_y where it is (|e_y| stays within 1 % of |e_y0| for 30 s);
    with Table 2's k2 = 8 it falls below 1 cm within 30 s, from 1 cm to 10 m and both signs."""
    ends = {}
    for k2 in (0.0, 8.0):
        p = params_of(f"controller.kinematic.k2={k2}")
        rec = kinematic_run(p, np.array([0.0, ey0, 0.0]), 30.0)
        ends[k2] = rec[:, 2]
    assert np.all(np.abs(np.abs(ends[0.0]) - abs(ey0)) <= 0.01 * abs(ey0)), (ey0, np.abs(ends[0.0]).min())
    assert abs(ends[8.0][-1]) < 1e-2, f"k2 = 8: e_y(30 s) = {ends[8.0][-1]:.3g} m from e_y0 = {ey0} m"
