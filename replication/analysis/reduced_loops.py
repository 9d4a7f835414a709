"""The reduced closed loops that are the objects of the proofs (theory.py measures them; the tests assert on
them), integrated with the package's one RK4 step (simulation.py's nodes and weights), the initial-condition
grid and the error-to-pose map:

    kinematic loop  Theorem 1 with ideal velocity tracking (V = V_c), state (x, y, theta, z)
    velocity loop   a dynamic law on the ideal reduced model (7) (F_m = 0, no NESO) tracking
                    V_c(t) = (0.5 + 0.1 sin t, 0.2 cos t), state (v, omega, dv, domega)
"""

from __future__ import annotations

import itertools

import numpy as np

from ..engine.params import FTNFTSMC, PTNFTSMC, ControllerParams, PTNFTSMCParams, RunParams, Theorem1Params
from ..engine.simulation import RK4_C2, RK4_C3, RK4_C4, interruptible_compilation, rk4_stage, rk4_update
from ..jit import njit
from ..model.kinematic import pose_error, theorem1
from ..model.metrics import settle_time
from ..model.paths import reference, reference_at
from ..model.plant import B_m_solve, B_m_times, g_m
from ..model.sliding_mode import ftnftsmc, ptnftsmc

KIN_STEP = 1e-3  # [s]
VEL_STEP = 1e-4  # [s]
VEL_E0 = (-10.0, -1.0, -1e-2, 1e-2, 1.0, 10.0)
VEL_DE0 = (-10.0, -1.0, 0.0, 1e-2, 1.0, 10.0)


def initial_errors(n_random: int = 48, seed: int = 2025) -> np.ndarray:
    """Pose errors (e_x, e_y, e_theta): all sign patterns of the largest and smallest, plus a seeded
    log-uniform set; e_x, e_y in [1e-2, 1e2] m, e_theta in [1e-2, 3.1] rad (it is wrapped to (-pi, pi])."""
    signs = np.array(list(itertools.product((-1, 1), repeat=3)), float)
    big, small = signs * [100.0, 100.0, 3.1], signs * [1e-2, 1e-2, 1e-2]
    rng = np.random.default_rng(seed)
    mag = 10 ** rng.uniform(-2, 2, (n_random, 3))
    mag[:, 2] = 10 ** rng.uniform(-2, np.log10(3.1), n_random)
    return np.vstack([big, small, mag * rng.choice([-1.0, 1.0], (n_random, 3))])


def pose_for_error(e, kernel, t: float = 0.0) -> np.ndarray:
    """Robot pose q with R(theta)(q_ref(t) - q) = e: the inverse of eq. (14)."""
    xr, yr, thr, _, _ = reference_at(t, kernel)
    th = thr - e[2]
    c, s = np.cos(th), np.sin(th)
    return np.array([xr - (c * e[0] - s * e[1]), yr - (s * e[0] + c * e[1]), th])


@njit()
def _kinematic_rhs(t, x, u, p, dx, out):
    """Theorem 1 closed loop with ideal velocity tracking (V = V_c): state (x, y, theta, z)."""
    xr, yr, thr, vr, wr = reference(t, p)
    ex, ey, eth = pose_error(x[0], x[1], x[2], xr, yr, thr)
    vc, wc, zeta, dz = theorem1(ex, ey, eth, x[3], vr, wr, p.theorem1)
    dx[0] = vc * np.cos(x[2])
    dx[1] = vc * np.sin(x[2])
    dx[2] = wc
    dx[3] = dz
    out[0], out[1], out[2], out[3] = ex, ey, eth, zeta


@njit()
def _velocity_rhs(t, x, u, p, dx, out):
    """Dynamic law on the ideal reduced model (7) tracking V_c(t): state (v, omega, dv, domega)."""
    vc, wc = 0.5 + 0.1 * np.sin(t), 0.2 * np.cos(t)
    dvc, dwc = 0.1 * np.cos(t), -0.2 * np.sin(t)
    ddvc, ddwc = -0.1 * np.sin(t), -0.2 * np.cos(t)
    ev, ew, dev, dew = vc - x[0], wc - x[1], dvc - x[2], dwc - x[3]
    if p.run.dynamic == PTNFTSMC:
        wv, Sv = ptnftsmc(ev, dev, p.ptnftsmc)
        ww, Sw = ptnftsmc(ew, dew, p.ptnftsmc)
    elif p.run.dynamic == FTNFTSMC:
        wv, Sv = ftnftsmc(ev, dev, p.ftnftsmc)
        ww, Sw = ftnftsmc(ew, dew, p.ftnftsmc)
    else:
        raise ValueError("the velocity loop has the PTNFTSMC or the FTNFTSMC law")
    gv, gw = g_m(x[0], x[1], x[2], x[3], p)
    u_r, u_l = B_m_solve(ddvc - gv + wv, ddwc - gw + ww, p)
    bv, bw = B_m_times(u_r, u_l, p)
    dx[0], dx[1] = x[2], x[3]
    dx[2], dx[3] = bv + gv, bw + gw
    out[0], out[1], out[2], out[3] = Sv, Sw, ev, ew


KINEMATIC, VELOCITY = 0, 1  # which reduced loop _rk4_record integrates


@njit(inline="always")
def _rhs(which, t, x, u, p, dx, out):
    if which == KINEMATIC:
        _kinematic_rhs(t, x, u, p, dx, out)
    elif which == VELOCITY:
        _velocity_rhs(t, x, u, p, dx, out)
    else:
        raise ValueError("unknown reduced loop")


@njit()
def _rk4_record(which, x, p, h, n_steps):
    """Fixed-step RK4 (simulation.py's nodes and weights) of reduced loop ``which`` (no input),
    recording rows (t, out[0..3]) at every step."""
    n = x.shape[0]
    rec = np.empty((n_steps + 1, 5))
    k1, k2, k3, k4, xs = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    out, scratch = np.empty(4), np.empty(4)
    u = (0.0, 0.0)
    for i in range(n_steps + 1):
        t = i * h
        _rhs(which, t, x, u, p, k1, out)
        rec[i, 0] = t
        rec[i, 1:] = out
        if i == n_steps:
            break
        rk4_stage(x, k1, RK4_C2, h, xs)
        _rhs(which, t + RK4_C2 * h, xs, u, p, k2, scratch)
        rk4_stage(x, k2, RK4_C3, h, xs)
        _rhs(which, t + RK4_C3 * h, xs, u, p, k3, scratch)
        rk4_stage(x, k3, RK4_C4, h, xs)
        _rhs(which, t + RK4_C4 * h, xs, u, p, k4, scratch)
        rk4_update(x, k1, k2, k3, k4, h)
    return rec


def kinematic_loop(pose0, p, h: float, n_steps: int) -> np.ndarray:
    """Theorem-1 loop from robot pose (x, y, theta) [m, m, rad]; rows (t, e_x, e_y, e_theta, zeta)."""
    x = np.zeros(4)
    x[0:3] = pose0
    with interruptible_compilation(_rk4_record):
        return _rk4_record(KINEMATIC, x, p, h, n_steps)


def velocity_loop(e0, de0, p, h: float, n_steps: int) -> np.ndarray:
    """Dynamic loop from velocity errors e0, de0 (2 each); rows (t, S_v, S_w, e_v, e_w)."""
    x = np.array([0.5 - e0[0], 0.2 - e0[1], 0.1 - de0[0], 0.0 - de0[1]])  # V_c(0) - e0, dV_c(0) - de0
    with interruptible_compilation(_rk4_record):
        return _rk4_record(VELOCITY, x, p, h, n_steps)


def kinematic_run(params: RunParams, e0, duration: float) -> np.ndarray:
    """Theorem-1 loop with ideal velocity tracking from pose error e0; rows (t, e_x, e_y, e_th, zeta)."""
    k = params.kernel()
    return kinematic_loop(pose_for_error(np.asarray(e0, float), k), k, KIN_STEP, int(round(duration / KIN_STEP)))


def reach_times(params: RunParams, layer: float, duration: float) -> list[tuple[float, float, float]]:
    """(reaching time of |S| <= layer, e0, de0) per grid point and channel on the ideal reduced model.

    Channel v starts from (e0, de0), channel omega from (-e0, de0), so both signs meet every de0.
    """
    k = params.kernel()
    n = int(round(duration / VEL_STEP))
    out = []
    for e0, de0 in itertools.product(VEL_E0, VEL_DE0):
        rec = velocity_loop(np.array([e0, -e0]), np.array([de0, de0]), k, VEL_STEP, n)
        out += [(settle_time(rec[:, 0], rec[:, c], layer), e, de0) for c, e in ((1, e0), (2, -e0))]
    return out


def with_kinematic(**kw) -> RunParams:
    return RunParams(controller=ControllerParams("proposed", Theorem1Params(**kw), PTNFTSMCParams()))


def with_dynamic(**kw) -> RunParams:
    return RunParams(controller=ControllerParams("proposed", Theorem1Params(), PTNFTSMCParams(**kw)))
