"""Benchmark (``make bench``): prints its figures; never a timed unit test.

1. compilation (or cache load) of the compiled loop, reported on its own;
   the compiled loop against a plain numba port of the same equations (bench_port.py, the baseline of
   issue 20: target <= 0.4x) on the same 18 circle runs in this process, best of 3, ns per RK4 step; and
   the digital reading's circle runs with RK4 at 0.1 ms against the exponential integrator at 1 ms;
2. the compiled loop alone: ns per RK4 step and per closed-loop evaluation (4 per step), per strategy;
3. the 54 runs of Tables 3-8 at the default step on 1 and on 2 threads: wall time, time per RK4 step;
4. composition: a full Hydra compose against the fast composer (compose.py), per config, and the
   validation into RunParams; the per-job overhead of the batch and joblib launchers (a sweep of tiny
   jobs, wall time over job count); the Monte Carlo study's wall time with the batch launcher;
5. one of the same closed-loop runs with a straightforward ``scipy.integrate.solve_ivp`` (RK45) on the
   same equations as plain Python (a subprocess with NUMBA_DISABLE_JIT=1, so no code is duplicated),
   at matched accuracy: rtol is tightened until its RMS error against a fine-step reference is no
   larger than ours; the ratio of wall times is printed;
6. each make stage's wall time from the log the Makefile's recipes write (stages.py; ``--stages``: only that).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import stages
from .outputs import write_text
from .reporting.speed import RECORD
from .running.batch import run_many
from .running.compose import compose_all, table_overrides

REF_RUN = ["trajectory=circle", "controller=proposed", "speed=1.0", "neso=true"]
PORT_TARGET = 0.4  # issue 20: ns per step of the compiled loop at most this fraction of the plain port's
DIGITAL_TARGET = 5.0  # issue 20: the digital runs at least this much faster at their sample period


def _solve_ivp_run(rtol: float) -> dict:
    """(In a NUMBA_DISABLE_JIT=1 process) the REF_RUN closed loop with solve_ivp RK45; returns RMS and time."""
    from scipy.integrate import solve_ivp

    from .engine.closed_loop import closed_loop, inputs
    from .engine.params import RunParams
    from .engine.simulation import initial_state
    from .model.disturbance import noise_sequence
    from .model.metrics import rms_of_signal
    from .model.state import N_OUT, N_STATE, Y

    params = RunParams.from_cfg(compose_all([REF_RUN])[0])
    k = params.kernel()
    T = params.duration
    noise = noise_sequence(params, T)
    Ts = params.disturbance.sample_time
    dx, out = np.empty(N_STATE), np.empty(N_OUT)

    def f(t, x):
        j = min(int(t / Ts + 1e-9), noise.shape[0] - 1)
        closed_loop(t, x, inputs(t, noise[j, 0], noise[j, 1], k), k, dx, out)
        return dx.copy()

    x0 = initial_state(params, k)
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, T), x0, method="RK45", rtol=rtol, atol=rtol * 1e-2, dense_output=True)
    wall = time.perf_counter() - t0
    tt = np.linspace(0.0, T, 20001)
    e = np.empty((tt.size, 3))
    for i, (ti, xi) in enumerate(zip(tt, sol.sol(tt).T)):
        j = min(int(ti / Ts + 1e-9), noise.shape[0] - 1)
        closed_loop(ti, xi, inputs(ti, noise[j, 0], noise[j, 1], k), k, dx, out)
        e[i] = out[Y.e_x], out[Y.e_y], out[Y.e_theta]
    rms_xy, rms_th = rms_of_signal(tt, e[:, 0], e[:, 1]), rms_of_signal(tt, e[:, 2])
    return {"wall": wall, "nfev": int(sol.nfev), "RMS_xy": rms_xy, "RMS_theta": rms_th, "status": int(sol.status)}


def _ours(extra: list[str]) -> tuple[float, dict]:
    cfg = compose_all([REF_RUN + extra])[0]
    t0 = time.perf_counter()
    res = run_many([cfg], 1)[0]
    return time.perf_counter() - t0, res.metrics


def _integrate_args(p) -> tuple[int, tuple]:
    """(steps, the arguments of integrate()) of one validated RunParams."""
    from .engine.simulation import initial_state, measurement_noise
    from .model.disturbance import noise_sequence

    k, h = p.kernel(), p.sim.step
    n = round(p.duration / h)
    args = (
        initial_state(p, k),
        k,
        noise_sequence(p, p.duration),
        round(p.disturbance.sample_time / h),
        h,
        n,
        round(p.sim.record_dt / h),
        measurement_noise(p),
        round(p.digital.sample_time / h),
    )
    return n, args


def _port_ratio(reps: int = 3) -> tuple[float, float]:
    """ns per RK4 step of integrate() and of the plain port (bench_port.simulate) on the 18 circle cells of
    Tables 3-8, each timed over all 18 runs, the two alternating within each of ``reps`` rounds (the same
    load on both); best round of each.  Prints both, their ratio and the issue's target; returns (ours, the
    port's) ns per step."""
    from . import bench_port
    from .engine.params import RunParams
    from .engine.simulation import integrate
    from .model.metrics import rms

    jobs = []
    for c in compose_all(table_overrides(experiment="circle")):
        p = RunParams.from_cfg(c)
        n, args = _integrate_args(p)
        x0, _, noise, hold, h = args[:5]
        jobs.append((n, args, (bench_port.port_state(x0), bench_port.port_params(p), noise, hold, h, n)))
    steps = sum(j[0] for j in jobs)
    integrate(*jobs[0][1][:5], 1, *jobs[0][1][6:])  # compile or load both before timing
    bench_port.simulate(*jobs[0][2][:5], 1)
    best_ours = best_port = float("inf")
    worst = 0.0
    for _ in range(reps):
        t0 = time.perf_counter()
        ours = [integrate(*a) for _, a, _ in jobs]
        best_ours = min(best_ours, time.perf_counter() - t0)
        t0 = time.perf_counter()
        port = [bench_port.simulate(*a) for _, _, a in jobs]
        best_port = min(best_port, time.perf_counter() - t0)
    for (n, a, _), o, q in zip(jobs, ours, port):
        T = n * a[4]
        for mine, theirs in ((o[4], q[0]), (o[5], q[1])):
            worst = max(worst, abs(rms(theirs, T) / rms(mine, T) - 1))
    ns_ours, ns_port = 1e9 * best_ours / steps, 1e9 * best_port / steps
    ratio = ns_ours / ns_port
    print(
        f"compiled loop vs plain numba port (bench_port.py), {len(jobs)} circle runs, {steps:,} RK4 steps, best of "
        f"{reps}: ours {ns_ours:.0f} ns/step, port {ns_port:.0f} ns/step, ratio {ratio:.2f} (target <= {PORT_TARGET}: "
        f"{'met' if ratio <= PORT_TARGET else 'NOT met'}); RMS agree to {worst:.1e} relative"
    )
    return ns_ours, ns_port


def _floors(ns_port: float) -> dict[str, float]:
    """The ns per step at which the stage report prints the build's simulation floor besides the measured."""
    return {f"{PORT_TARGET}x the plain port, issue 20's target": PORT_TARGET * ns_port, "the plain port": ns_port}


def _record(ns_ours: float, ns_port: float, digital_speedup: float) -> None:
    """Write RECORD: the machine, the port ratio, the digital speed-up and the last build's stage sums (the
    figures REPORT.md Appendix K prints; a file of make bench's, committed, so make all reproduces them)."""
    import platform

    import numba

    cpu = next((ln.split(":", 1)[1].strip() for ln in _cpuinfo() if ln.startswith("model name")), platform.machine())
    record = {
        "measured": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": {
            "cpu": cpu,
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "numba": numba.__version__,
        },
        "port": {"ours_ns": round(ns_ours, 1), "port_ns": round(ns_port, 1), "target": PORT_TARGET},
        "digital": {"speedup": round(digital_speedup, 2), "target": DIGITAL_TARGET},
    }
    if stages.LOG.is_file():
        table = stages.stage_table()
        record["build"] = {
            "cores": stages.BUILD_CORES,
            "span_s": round(stages.span(), 1),
            "stages": {
                name: {k: round(v, 3) for k, v in vars(st).items() if k in ("wall", "cpu", "sim")} | {"steps": st.steps}
                for name, st in table.items()
            },
        }
    write_text(RECORD, json.dumps(record, indent=1) + "\n")
    print(f"wrote {RECORD}")


def _cpuinfo() -> list[str]:
    try:
        return Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return []


def _digital_ratio(reps: int = 2) -> float:
    """The 18 circle cells of reading=digital_1khz (1 kHz controller): RK4 at the 0.1 ms step it needs against
    the exponential integrator at the 1 ms sample period (the reading's own: sim.integrator=exponential), the
    compiled loops alone, best of ``reps``; prints both, the speed-up and the largest relative change of RMS."""
    from .engine.exponential import step_table
    from .engine.params import RunParams
    from .engine.simulation import integrate, integrate_exponential
    from .model.metrics import rms

    ov = table_overrides(["reading=digital_1khz"], experiment="circle")
    jobs = {"rk4": [], "exponential": []}
    for tag, extra in (
        ("rk4", ["sim.step=1e-4", "sim.integrator=rk4"]),
        ("exponential", ["sim.step=1e-3", "sim.integrator=exponential"]),
    ):
        for c in compose_all([o + extra for o in ov]):
            p = RunParams.from_cfg(c)
            n, args = _integrate_args(p)
            jobs[tag].append((n * p.sim.step, args + (step_table(p) if tag == "exponential" else ())))
    best = {tag: float("inf") for tag in jobs}
    out: dict[str, list] = {}
    for _ in range(reps):
        for tag, loop in (("rk4", integrate), ("exponential", integrate_exponential)):
            loop(*jobs[tag][0][1][:5], 1, *jobs[tag][0][1][6:])  # compiled or loaded before timing
            t0 = time.perf_counter()
            out[tag] = [loop(*a) for _, a in jobs[tag]]
            best[tag] = min(best[tag], time.perf_counter() - t0)
    change = 0.0
    for (T, _), a, b in zip(jobs["rk4"], out["rk4"], out["exponential"]):
        if a[0] == 0 and b[0] == 0:
            change = max(change, *(abs(rms(y, T) / rms(x, T) - 1) for x, y in ((a[4], b[4]), (a[5], b[5]))))
    ratio = best["rk4"] / best["exponential"]
    print(
        f"digital runs ({len(ov)} circle cells of reading=digital_1khz, loops alone, best of {reps}): RK4 at 0.1 ms "
        f"{best['rk4']:.2f} s, exponential at 1 ms {best['exponential']:.2f} s, speed-up {ratio:.1f}x (target >= "
        f"{DIGITAL_TARGET:g}x: {'met' if ratio >= DIGITAL_TARGET else 'NOT met'}); largest relative RMS change "
        f"{change:.2e}"
    )
    return ratio


def _kernel_only(cfgs) -> None:
    """ns per RK4 step of integrate() alone (no Python around it), best of 3, per strategy."""
    from .engine.params import RunParams
    from .engine.simulation import integrate

    best: dict[str, float] = {}
    jobs = []
    for c in cfgs:
        p = RunParams.from_cfg(c)
        n, args = _integrate_args(p)
        jobs.append((p.controller.name, n, args))
    for _ in range(3):
        for name in sorted({j[0] for j in jobs}):
            t = steps = 0
            for who, n, args in jobs:
                if who == name:
                    t0 = time.perf_counter()
                    integrate(*args)
                    t += time.perf_counter() - t0
                    steps += n
            best[name] = min(best.get(name, float("inf")), 1e9 * t / steps)
    mean = sum(best.values()) / len(best)
    print(
        "compiled loop alone (best of 3): "
        + ", ".join(f"{k} {v:.0f} ns/step" for k, v in best.items())
        + f"; mean {mean:.0f} ns per step, {mean / 4:.0f} ns per closed-loop evaluation"
    )


def _composition() -> None:
    from .engine.params import RunParams
    from .layout import studies  # noqa: F401  (the study files are what is composed)
    from .running.compose import Composer, experiment_overrides, hydra_compose

    jobs = experiment_overrides("montecarlo", group="study")[:1000]
    t0 = time.perf_counter()
    for o in jobs[:20]:
        hydra_compose(o)
    full = (time.perf_counter() - t0) / 20
    fast = Composer()
    t0 = time.perf_counter()
    cfgs = [fast(o) for o in jobs]
    t_fast = time.perf_counter() - t0
    t0 = time.perf_counter()
    for c in cfgs:
        RunParams.from_cfg(c)
    t_val = time.perf_counter() - t0
    print(
        f"composition: Hydra compose {1e3 * full:.0f} ms per config; fast composer {len(jobs)} configs in "
        f"{t_fast:.2f} s ({1e3 * t_fast / len(jobs):.2f} ms each, {full / (t_fast / len(jobs)):.0f}x); "
        f"validation {1e3 * t_val / len(jobs):.2f} ms each; compose + validate 1,000 configs: {t_fast + t_val:.2f} s"
    )


def _sweep(launcher: str, n: int, out: Path, study: str | None = None) -> float:
    """Wall time of a sweep: the study, or n tiny jobs (the Monte Carlo study's seeds of one cell)."""
    # 0.03 s of simulated time: record at 0.01 s (the Monte Carlo study's 0.5 s would be longer than the run)
    one_cell = ["trajectory=circle", "controller=proposed", "speed_level=0", "neso=false", "sim.laps=0.0005"]
    one_cell += ["sim.record_dt=0.01"]
    args = [f"+study={study}"] if study else ["+study=montecarlo", f"seed=range(0,{n})", *one_cell]
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        *args,
        f"hydra/launcher={launcher}",
        f"hydra.sweep.dir={out}",
    ]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return time.perf_counter() - t0


def _launchers() -> None:
    """Per-job overhead: (wall of 80 tiny jobs - wall of 8) / 72, per launcher; Monte Carlo wall time."""
    with tempfile.TemporaryDirectory() as tmp:
        for launcher in ("batch", "local"):
            small, big = (_sweep(launcher, n, Path(tmp) / f"{launcher}{n}") for n in (8, 80))
            print(
                f"launcher {launcher:5s}: {1e3 * (big - small) / 72:6.1f} ms per job "
                f"(80 tiny jobs {big:.1f} s, 8 jobs {small:.1f} s, start-up included)"
            )
        mc = _sweep("batch", 0, Path(tmp) / "mc", study="montecarlo")
        print(f"Monte Carlo study (1,620 runs) with hydra/launcher=batch: {mc:.1f} s wall")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--solve-ivp-child", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--skip-solve-ivp", action="store_true")
    ap.add_argument("--port", action="store_true", help="only the port ratio and the digital speed-up")
    ap.add_argument("--stages", action="store_true", help="only each make stage's wall time (stages.py)")
    a = ap.parse_args(argv)
    if a.solve_ivp_child is not None:
        print(json.dumps(_solve_ivp_run(a.solve_ivp_child)))
        return 0
    if a.stages:
        return stages.report()
    if a.port:
        ns_ours, ns_port = _port_ratio()
        _record(ns_ours, ns_port, _digital_ratio())
        return stages.report(ns_per_step=_floors(ns_port))

    print(f"machine: {os.cpu_count()} cores; numpy {np.__version__}")
    t0 = time.perf_counter()
    cfgs = compose_all(table_overrides())
    tiny = compose_all([REF_RUN + ["sim.laps=0.001"]])
    t_compose = time.perf_counter() - t0
    t0 = time.perf_counter()
    run_many(tiny, 1)
    t_compile = time.perf_counter() - t0
    print(f"compose 54 configs: {t_compose:.2f} s; first call (compile or cache load): {t_compile:.2f} s")

    ns_ours, ns_port = _port_ratio()
    _record(ns_ours, ns_port, _digital_ratio())
    _kernel_only(cfgs)
    _composition()
    _launchers()

    steps = None
    walls = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        results = run_many(cfgs, workers)
        walls[workers] = time.perf_counter() - t0
        steps = sum(r.metrics["steps"] for r in results)
    print(f"54 table runs, {steps:,} RK4 steps (4 closed-loop evaluations each):")
    for w, s in walls.items():
        print(f"  {w} thread(s): {s:6.2f} s wall, {1e9 * s * w / steps:6.0f} ns per step per core")
    print(
        f"  parallel speed-up 2 vs 1 thread: {walls[1] / walls[2]:.2f}x; target <= 10 s: "
        f"{'met' if walls[2] <= 10 else 'NOT met'}"
    )

    if a.skip_solve_ivp:
        return stages.report(ns_per_step=_floors(ns_port))
    wall_ours, m_ours = _ours([])
    _, m_ref = _ours(["sim.step=6.25e-5"])
    err = lambda m: max(
        abs(m["RMS_xy"] - m_ref["RMS_xy"]) / m_ref["RMS_xy"],  # noqa: E731
        abs(m["RMS_theta"] - m_ref["RMS_theta"]) / m_ref["RMS_theta"],
    )
    e_ours = err(m_ours)
    print(
        f"reference run {' '.join(REF_RUN)}: ours {wall_ours * 1e3:.1f} ms at the default step, "
        f"relative RMS error {100 * e_ours:.3f} % against h = 6.25e-5 s"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    for rtol in (1e-3, 1e-4, 1e-5, 1e-6):
        out = subprocess.run(
            [sys.executable, "-m", "replication.bench", "--solve-ivp-child", str(rtol)],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
        s = json.loads(out.stdout.strip().splitlines()[-1])
        e_ivp = err(s)
        print(
            f"  solve_ivp RK45 rtol={rtol:g}: {s['wall']:8.2f} s, {s['nfev']:,} evaluations, "
            f"relative RMS error {100 * e_ivp:.3f} %"
        )
        if e_ivp <= e_ours:
            print(f"  matched accuracy at rtol={rtol:g}: speed-up {s['wall'] / wall_ours:,.0f}x (target >= 100x)")
            break
    else:
        print(f"  solve_ivp did not reach our accuracy; speed-up at rtol=1e-6 is {s['wall'] / wall_ours:,.0f}x")
    # The other direction: our step that is at least as accurate as that solve_ivp run.
    for h in (5e-4, 2.5e-4, 1.25e-4):
        wall_h, m_h = _ours([f"sim.step={h}"])
        if err(m_h) <= e_ivp:
            break
    print(
        f"  ours at h = {h:g} s: {wall_h * 1e3:.1f} ms, relative RMS error {100 * err(m_h):.3f} % "
        f"(<= solve_ivp's {100 * e_ivp:.3f} %: {'yes' if err(m_h) <= e_ivp else 'no'}): "
        f"speed-up {s['wall'] / wall_h:,.0f}x"
    )
    return stages.report(ns_per_step=_floors(ns_port))


if __name__ == "__main__":
    sys.exit(main())
