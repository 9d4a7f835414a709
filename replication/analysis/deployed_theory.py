"""The first-order variants' own bounds on the models they were designed on (REPORT.md Appendix K,
tests/test_deployed_theory.py): the variants' counterpart of theory.py's velocity loop.

Design loop, one sample per step of period Ts (the rate the law is run at):
    command   V_c(0) = (0.5, 0.2), dV_c/dt = (0.1 cos t, -0.2 sin t), V_c(k+1) = V_c(k) + Ts dV_c(k) (the sampled
              command filter's own recursion, so the discrete law's one-step prediction is exact)
    law       closed_loop.first_order: the closed loop's own code (law, voltage limit, observer), its states
              advanced as closed_loop.digital_update advances them
    plant     the design model sampled exactly under the hold: the recursion (SP2) of
              singular_perturbation.py, with the law's driver model for proposed_dt and without a driver for
              proposed_sp (its design model (SP1) has none), and a given F_0 held over each sample
A small Ts approaches proposed_sp's continuous design; Ts = digital.sample_time is proposed_dt's.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..engine.closed_loop import first_order
from ..engine.params import PTNFTSMC_DT, RunParams
from ..jit import njit
from ..model.metrics import settle_time
from ..model.singular_perturbation import first_order_coefficients, zoh_channel
from ..model.state import CTRL_END, CTRL_FIRST, N_STATE, X
from .reduced_loops import VEL_DE0, VEL_E0

V_C0 = (0.5, 0.2)  # [m/s, rad/s] the command at t = 0


@njit()
def _design_loop(x, V, p, Ts, n, F0):
    """n samples of the design loop from controller state x (N_STATE, with the command's V_c) and plant
    velocities V (2); F0 (n, 2) [m/s^2, rad/s^2] held over each sample.  Rows (t, S_v, S_w, e_v, e_w, u_r, u_l)."""
    dx = np.zeros(x.shape[0])
    rec = np.empty((n + 1, 7))
    lag = p.ptnftsmc_dt.driver_lag if p.run.dynamic == PTNFTSMC_DT else 0.0
    a0v, a0w, b0v, b0w = first_order_coefficients(p)
    mua = np.zeros(2)  # the plant's driver outputs, channel coordinates
    for k in range(n + 1):
        t = k * Ts
        x[X.dv_c], x[X.domega_c] = 0.1 * np.cos(t), -0.2 * np.sin(t)
        ev, ew = x[X.v_c] - V[0], x[X.omega_c] - V[1]
        u_r, u_l, Sv, Sw = first_order(x, V[0], V[1], ev, ew, p, dx)
        rec[k, 0], rec[k, 1], rec[k, 2], rec[k, 3], rec[k, 4], rec[k, 5], rec[k, 6] = t, Sv, Sw, ev, ew, u_r, u_l
        if k == n:
            break
        for q in range(CTRL_FIRST, CTRL_END):
            x[q] += Ts * dx[q]
        x[X.v_c] += Ts * x[X.dv_c]
        x[X.omega_c] += Ts * x[X.domega_c]
        for c in range(2):
            a0, b0, mu = (a0v, b0v, u_r + u_l) if c == 0 else (a0w, b0w, u_r - u_l)
            e0, phi12, gam1, gamF, ad = zoh_channel(a0, b0, Ts, lag)
            V[c] = e0 * V[c] + phi12 * mua[c] + gam1 * mu + gamF * F0[k, c]
            mua[c] = ad * mua[c] + (1.0 - ad) * mu
    return rec


def design_run(params: RunParams, E0, e0, duration: float, Ts: float, F0=None) -> np.ndarray:
    """The design loop from E(0) = E0, e(0) = e0 (2 each; the observer starts on the plant's V, F0^ = 0) for
    ``duration`` [s] at period Ts [s]; F0: None (0) or an (n, 2) array.  Rows (t, S_v, S_w, e_v, e_w, u_r, u_l)."""
    k = params.kernel()
    n = int(round(duration / Ts))
    x = np.zeros(N_STATE)
    x[X.v_c], x[X.omega_c] = V_C0
    x[X.Ei_v], x[X.Ei_w] = E0
    V = np.array(V_C0) - np.asarray(e0, float)
    x[X.vh_v], x[X.vh_w] = V
    F = np.zeros((n, 2)) if F0 is None else np.asarray(F0, float)
    return _design_loop(x, V, k, Ts, n, F)


def reach_times(params: RunParams, tol: float, duration: float, Ts: float) -> list[tuple[float, float, float]]:
    """(time after which |S| <= tol, E0, e0) per grid point (theory.py's grid, E in the role of e_V and e in
    that of de_V) and channel: v from (E0, e0), omega from (-E0, e0)."""
    out = []
    for E0, e0 in itertools.product(VEL_E0, VEL_DE0):
        rec = design_run(params, (E0, -E0), (e0, e0), duration, Ts)
        out += [(settle_time(rec[:, 0], rec[:, c], tol), E, e0) for c, E in ((1, E0), (2, -E0))]
    return out
