"""Measured settling times against the predefined-time bounds T1, T2, T3 of the proofs.

    python -m replication theory        # writes results/theory.{md,json} for REPORT.md

The tests (tests/test_*_theory.py) assert on the same measurements; this module holds the pieces
both use: the reduced closed loops that are the objects of the proofs, the initial-condition grids and
the error-to-pose map (the settling-time definition is metrics.settle_time).

Reduced closed loops, integrated with the package's one RK4 step (simulation.rk4_step):
    kinematic loop  Theorem 1 with ideal velocity tracking (V = V_c), state (x, y, theta, z)
    velocity loop   a dynamic law on the ideal reduced model (7) (F_m = 0, no NESO) tracking
                    V_c(t) = (0.5 + 0.1 sin t, 0.2 cos t), state (v, omega, dv, domega)
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import sys
import time

import numpy as np

from ..engine.params import FTNFTSMC, PTNFTSMC, ControllerParams, PTNFTSMCParams, RunParams, Theorem1Params
from ..engine.simulation import RK4_C2, RK4_C3, RK4_C4, interruptible_compilation, rk4_stage, rk4_update
from ..jit import njit
from ..model.gains import lemma1_settling_time
from ..model.kinematic import pose_error, theorem1
from ..model.metrics import settle_time
from ..model.paths import reference, reference_at
from ..model.plant import B_m_solve, B_m_times, g_m
from ..model.sliding_mode import ftnftsmc, ptnftsmc
from ..outputs import write_text
from ..running.compose import study_grid

KIN_STEP = 1e-3  # [s]
VEL_STEP = 1e-4  # [s]
ZETA_TOL = 1e-4  # [m]; the sgn(zeta) ripple is about b7 h = 1e-5
VEL_E0 = (-10.0, -1.0, -1e-2, 1e-2, 1.0, 10.0)
VEL_DE0 = (-10.0, -1.0, 0.0, 1e-2, 1.0, 10.0)
K2_EY0 = (-10.0, -1.0, -0.1, -0.01, 0.01, 0.1, 1.0, 10.0)  # [m] initial e_y with e_x = e_theta = 0
K2_TIME = 30.0  # [s]
K2_TOL = 1e-2  # [m]
# the predefined times tested: those the closed-loop study sweeps (conf/study/predefined_times.yaml)
T2_GRID = tuple(float(v) for v in study_grid("predefined_times", "controller.kinematic.T2"))
T3_GRID = tuple(float(v) for v in study_grid("predefined_times", "controller.dynamic.T3"))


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


def t3_readings() -> list[dict]:
    """T3 under every combination of the search's factors that change the proposed dynamic law (the
    placement of the reaching terms, the exponents, the floor): holds when S reaches its layer before T3
    from every start, for every T3 of T3_GRID."""
    from ..running.compose import compose_all
    from .readings import FACTORS

    base = RunParams.from_cfg(compose_all([["controller=proposed"]])[0]).controller.dynamic
    steer = [
        f
        for f in FACTORS
        if RunParams.from_cfg(compose_all([["controller=proposed", *f.overrides]])[0]).controller.dynamic != base
    ]
    out = []
    for bits in itertools.product((0, 1), repeat=len(steer)):
        on = [f for f, b in zip(steer, bits) if b]
        cfg = compose_all([["controller=proposed", *(o for f in on for o in f.overrides)]])[0]
        law = RunParams.from_cfg(cfg).controller.dynamic
        fields = {f.name: getattr(law, f.name) for f in dataclasses.fields(law) if f.init and f.name != "T3"}
        worst = []
        for T3 in T3_GRID:
            p = with_dynamic(T3=T3, **fields)
            worst.append(max(r[0] for r in reach_times(p, law.sat_layer, 2 * T3 + 3.0)) / T3)
        out.append(
            {
                "flips": " ".join(f.name for f in on) or "(defaults)",
                **{f.name: int(b) for f, b in zip(steer, bits)},
                "verdict": "holds" if max(worst) <= 1 else "fails",
                "worst_over_T3": max(worst),
            }
        )
    return out


def measure() -> tuple[list[dict], dict]:
    """Rows of the theory table and the verdicts of the four theory claims of the ledger."""
    t0 = time.perf_counter()
    cases = initial_errors()
    rows, verdict = [], {}
    t2_ok = True
    for T2 in T2_GRID:
        p = with_kinematic(T2=T2)
        ts = [(settle_time(r[:, 0], r[:, 4], ZETA_TOL), e) for e in cases for r in [kinematic_run(p, e, T2 + 3.0)]]
        worst, e = max(ts, key=lambda x: x[0])
        t2_ok &= worst <= T2
        rows.append(
            {
                "bound": f"T2 (zeta to {ZETA_TOL:g} m)",
                "value": T2,
                "worst": worst,
                "lemma1": lemma1_settling_time(abs(e[0]), 0.5, T2),
                "cases": len(cases),
            }
        )
    verdict["T2"] = (
        "holds" if t2_ok else "fails",
        "worst zeta settling / T2 = " + ", ".join(f"{r['worst']:.3f}/{r['value']}" for r in rows),
    )
    _progress("T2", t0)
    # T1: |e_x|, |e_theta| at t_zeta + T1 over the grid (the proof's claim is that both are 0)
    p = with_kinematic()
    T1 = p.controller.kinematic.T1
    left = []
    for e in cases:
        r = kinematic_run(p, e, 2.0 + T1 + 1.0)
        i = min(np.searchsorted(r[:, 0], settle_time(r[:, 0], r[:, 4], ZETA_TOL) + T1), len(r) - 1)
        left.append(max(abs(r[i, 1]), abs(r[i, 3])))
    bad = int(np.sum(np.array(left) > 1e-2))
    rows.append(
        {
            "bound": "T1 (e_x, e_theta to 1e-2 after zeta = 0)",
            "value": T1,
            "worst": float("nan"),
            "lemma1": float("nan"),
            "cases": len(cases),
        }
    )
    verdict["T1"] = (
        "fails" if bad else "holds",
        f"max(|e_x|, |e_theta|) > 1e-2 at t_zeta + T1 in {bad}/{len(cases)} cases (largest {max(left):.3g})",
    )
    _progress("T1", t0)
    t3_ok = True
    for T3 in T3_GRID:
        for reach in ("proof", "nonsingular"):
            p = with_dynamic(T3=T3, reaching=reach)
            res = reach_times(p, p.controller.dynamic.sat_layer, 2 * T3 + 3.0)
            worst = max(r[0] for r in res)
            if reach == "proof":
                t3_ok &= worst <= T3
            rows.append(
                {
                    "bound": f"T3 (S to the {p.controller.dynamic.sat_layer} layer, reaching={reach})",
                    "value": T3,
                    "worst": worst,
                    "lemma1": float("nan"),
                    "cases": len(res),
                }
            )
    verdict["T3"] = (
        "holds" if t3_ok else "fails",
        "reaching = proof: worst / T3 = "
        + ", ".join(f"{r['worst']:.3f}/{r['value']}" for r in rows if "proof" in r["bound"])
        + "; reaching = nonsingular exceeds T3",
    )
    _progress("T3", t0)
    verdict["T3_readings"] = t3_readings()
    _progress("T3_readings", t0)
    # K2 (abstract, introduction): without k2 atan(e_y) in omega_c, e_y persists once e_x, e_theta are 0
    left = {
        k2: [abs(kinematic_run(with_kinematic(k2=k2), (0.0, ey, 0.0), K2_TIME)[-1, 2]) for ey in K2_EY0]
        for k2 in (8.0, 0.0)
    }
    kept = [abs(a / ey) for a, ey in zip(left[0.0], K2_EY0)]
    verdict["K2"] = (
        "holds" if max(left[8.0]) < K2_TOL and min(kept) > 0.99 else "fails",
        f"from e_y(0) = +-0.01..10 m (e_x = e_theta = 0), |e_y| after {K2_TIME:g} s: "
        f"k2 = 8: at most {max(left[8.0]):.2g} m; "
        f"k2 = 0: {100 * min(kept):.1f}-{100 * max(kept):.1f} % of e_y(0) remain",
    )
    _progress("K2", t0)
    from ..model.observer import error_matrix, lyapunov_P

    o = RunParams().observer
    A = error_matrix(o.kappa1, o.kappa2, o.kappa3)
    hurwitz = bool(np.all(np.linalg.eigvals(A).real < 0))
    pd_ = bool(np.linalg.eigvalsh(lyapunov_P(A)).min() > 0)
    verdict["NESO"] = (
        "holds" if hurwitz and pd_ else "fails",
        f"eigenvalues of (27) all at -w0 = -{RunParams().observer.omega0:g}; P > 0: {pd_}",
    )
    _progress("NESO", t0)
    return rows, verdict


def _progress(claim: str, t0: float) -> None:
    """A progress line on stderr as each claim's measurement ends (the whole takes about a minute)."""
    print(f"[theory] {claim} measured, {time.perf_counter() - t0:.1f} s elapsed", file=sys.stderr, flush=True)


def markdown(rows: list[dict]) -> str:
    lines = [
        "| bound | value [s] | measured worst [s] | Lemma 1 for the worst case [s] | cases |",
        "|---|---|---|---|---|",
    ]
    fmt = lambda x: "-" if x != x else ("never in the record" if x == float("inf") else f"{x:.3f}")  # noqa: E731
    lines += [f"| {r['bound']} | {r['value']} | {fmt(r['worst'])} | {fmt(r['lemma1'])} | {r['cases']} |" for r in rows]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/theory")
    a = ap.parse_args(argv)
    rows, verdict = measure()
    write_text(a.out + ".md", markdown(rows))
    write_text(a.out + ".json", json.dumps(verdict, indent=1, sort_keys=True) + "\n")
    print(markdown(rows))
    for k, v in verdict.items():
        if k.endswith("_readings"):
            print(f"{k}: " + "; ".join(f"{r['flips']} {r['verdict']}" for r in v))
            continue
        v, ev = v
        print(f"{k}: {v} -- {ev}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
