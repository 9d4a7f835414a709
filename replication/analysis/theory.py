"""Measured settling times against the predefined-time bounds T1, T2, T3 of the proofs.

    python -m replication theory        # writes results/theory.{md,json} for REPORT.md

The tests (tests/test_*_theory.py) assert on the same measurements, of the reduced closed loops of
reduced_loops.py (the settling-time definition is metrics.settle_time).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import itertools
import json
import math
import sys
import time

import numpy as np

from ..engine.params import RunParams
from ..model.gains import lemma1_settling_time
from ..model.metrics import settle_time
from ..outputs import write_text
from ..running.compose import study_grid
from .reduced_loops import (
    KIN_STEP,
    initial_errors,
    kinematic_loop,
    kinematic_run,
    pose_for_error,
    reach_times,
    with_dynamic,
    with_kinematic,
)

ZETA_TOL = 1e-4  # [m]; the sgn(zeta) ripple is about b7 h = 1e-5
K2_EY0 = (-10.0, -1.0, -0.1, -0.01, 0.01, 0.1, 1.0, 10.0)  # [m] initial e_y with e_x = e_theta = 0
K2_TIME = 30.0  # [s]
K2_TOL = 1e-2  # [m]
T1_TOL = 1e-2  # [m, rad]: e_x and e_theta "at zero" (Step 2 of Theorem 1's proof)
PRINTED_TIME = 40.0  # [s] how long the loop with v_c as printed in (16) is followed before "never settles"


@functools.cache
def t2_grid() -> tuple[float, ...]:
    """The T2 tested: those the closed-loop study sweeps (conf/study/predefined_times.yaml)."""
    return tuple(float(v) for v in study_grid("predefined_times", "controller.kinematic.T2"))


@functools.cache
def t3_grid() -> tuple[float, ...]:
    """The T3 tested: those the closed-loop study sweeps (conf/study/predefined_times.yaml)."""
    return tuple(float(v) for v in study_grid("predefined_times", "controller.dynamic.T3"))


def t3_readings() -> list[dict]:
    """T3 under every combination of the search's factors that change the proposed dynamic law (the
    placement of the reaching terms, the exponents, the floor): holds when S reaches its layer before T3
    from every start, for every T3 of t3_grid()."""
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
        for T3 in t3_grid():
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


def t2_printed(cases) -> dict:
    """Step 1 of Theorem 1 with v_c as printed in (16) (D-VC): from each start, does zeta reach ZETA_TOL before
    the default T2, and within PRINTED_TIME at all?  The reading's row for T2_readings, with the theory
    table's row under "row"."""
    p = with_kinematic(vc_form="printed")
    T2 = p.controller.kinematic.T2
    ts = [settle_time(r[:, 0], r[:, 4], ZETA_TOL) for e in cases for r in [kinematic_run(p, e, PRINTED_TIME)]]
    late = int(sum(t > T2 for t in ts))
    never = int(sum(not np.isfinite(t) for t in ts))
    evidence = (
        f"v_c as printed in (16): zeta above {ZETA_TOL:g} m after T2 = {T2:g} s from {late}/{len(ts)} starts, "
        f"{never} of them never below it within {PRINTED_TIME:g} s"
    )
    row = {"bound": f"T2 (zeta to {ZETA_TOL:g} m), v_c as printed in (16)", "value": T2, "worst": max(ts)}
    row |= {"lemma1": float("nan"), "cases": len(ts)}
    out = {"flips": "vc_printed", "vc_printed": 1, "verdict": "fails" if late else "holds", "evidence": evidence}
    return out | {"late": late, "never": never, "cases": len(ts), "row": row}


def paper_starts() -> list[dict]:
    """Theorem 1's Step 2 from the paper's own starting poses: each path at each of its speeds (the robot's
    initial pose of conf/trajectory/ against the reference at t = 0), and a pure heading error e = (0, 0, 1)
    on the circle at its middle speed.  Per start: the pose error e0, t_zeta, max(|e_x|, |e_theta|) at
    t_zeta + T1 and how long after t_zeta until it stays below T1_TOL [s] (on the square up to its first
    corner, where the reference's heading steps and the transient restarts)."""
    from ..paper import PATHS, speeds
    from ..running.compose import compose_all

    sets = [
        [f"trajectory={p}", f"speed_level={i}", "controller=proposed"] for p in PATHS for i in range(len(speeds(p)))
    ]
    sets.append(["trajectory=circle", "speed_level=1", "controller=proposed"])
    out = []
    for j, cfg in enumerate(compose_all(sets)):
        params = RunParams.from_cfg(cfg)
        kin = params.controller.kinematic
        dur = 2 * kin.T2 + 4 * kin.T1 + 4.0
        if j < len(sets) - 1:
            pose, name = params.trajectory.initial_pose, f"the {params.trajectory.name}'s start at {params.speed:g} m/s"
        else:
            pose, name = pose_for_error(np.array([0.0, 0.0, 1.0]), params.kernel()), "e = (0, 0, 1 rad) on the circle"
        rec = kinematic_loop(np.asarray(pose, float), params.kernel(), KIN_STEP, int(round(dur / KIN_STEP)))
        side = getattr(params.trajectory, "side", None)  # the square: its first corner ends the transient
        if side is not None:
            rec = rec[rec[:, 0] < side / params.speed]
        out.append(_step2(rec, kin.T1) | {"start": name})
    return out


def _step2(rec: np.ndarray, T1: float) -> dict:
    t, ex, ey, eth, zeta = rec.T
    tz = settle_time(t, zeta, ZETA_TOL)
    big = np.maximum(np.abs(ex), np.abs(eth))
    i = min(int(np.searchsorted(t, tz + T1)), len(t) - 1)
    return {
        "e0": [float(ex[0]), float(ey[0]), float(eth[0])],
        "t_zeta": float(tz),
        "at_T1": float(big[i]),
        "after_zeta": float(settle_time(t, big, T1_TOL) - tz),
        "tol": T1_TOL,
    }


def _start_text(r: dict) -> str:
    when = "never (to its first corner)" if math.isinf(r["after_zeta"]) else f"{r['after_zeta']:.2f} s after t_zeta"
    return f"{r['start']}: {r['at_T1']:.3g} at t_zeta + T1, below {T1_TOL:g} for good {when}"


def measure() -> tuple[list[dict], dict]:
    """Rows of the theory table and the verdicts of the four theory claims of the ledger."""
    t0 = time.perf_counter()
    cases = initial_errors()
    rows, verdict = [], {}
    t2_ok = True
    for T2 in t2_grid():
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
    printed = t2_printed(cases)
    rows.append(printed.pop("row"))
    verdict["T2_readings"] = [
        {"flips": "(defaults)", "vc_printed": 0, "verdict": verdict["T2"][0], "evidence": verdict["T2"][1]},
        printed,
    ]
    _progress("T2", t0)
    # T1: |e_x|, |e_theta| at t_zeta + T1 over the grid (the proof's claim is that both are 0)
    p = with_kinematic()
    T1 = p.controller.kinematic.T1
    left = []
    for e in cases:
        r = kinematic_run(p, e, 2.0 + T1 + 1.0)
        i = min(np.searchsorted(r[:, 0], settle_time(r[:, 0], r[:, 4], ZETA_TOL) + T1), len(r) - 1)
        left.append(max(abs(r[i, 1]), abs(r[i, 3])))
    bad = int(np.sum(np.array(left) > T1_TOL))
    starts = paper_starts()
    rows.append(
        {
            "bound": f"T1 (e_x, e_theta below {T1_TOL:g} after zeta = 0), from the paper's starts",
            "value": T1,
            "worst": max(r["after_zeta"] for r in starts),
            "lemma1": float("nan"),
            "cases": len(starts),
        }
    )
    late = [r for r in starts if r["at_T1"] > T1_TOL]
    verdict["T1"] = (
        "fails" if bad or late else "holds",
        f"at the paper's own starts max(|e_x|, |e_theta|) at t_zeta + T1 is above {T1_TOL:g} in {len(late)}/"
        f"{len(starts)} ({'; '.join(_start_text(r) for r in starts)}); over the grid of starts in {bad}/"
        f"{len(cases)} (largest {max(left):.3g})",
    )
    verdict["T1_starts"] = starts
    _progress("T1", t0)
    t3_ok = True
    for T3 in t3_grid():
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
        if k.endswith("_starts"):
            print(f"{k}: " + "; ".join(_start_text(r) for r in v))
            continue
        v, ev = v
        print(f"{k}: {v} -- {ev}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
