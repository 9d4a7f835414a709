"""The fixed-step integrators of the closed loop (closed_loop.py) and one run of it (run_params).

Integrator (deviation D-STEP): classical RK4 with a fixed step h (a sampled run may use ETDRK4 instead,
``sim.integrator = exponential``: exponential.py).  Adaptive solvers step over the switching of sat/sign
and crawl near it; a fixed step keeps every run's cost known, matches Simulink's fixed-step solvers, and
its error is measured by ``analysis/convergence.py`` (halving h).  The held noise switches on step
boundaries (sample_time is a whole multiple of h), so RK4 never straddles a jump.
RMS integrals are accumulated at every step (trapezoid rule); signals are recorded every
``record_dt``.  A run whose state leaves [-divergence_limit, divergence_limit] or turns non-finite
stops and raises ``SimulationDiverged`` with the time and state; the accumulators (UNBOUNDED: the heading
and the wheel angles, which grow with the distance travelled in a run that tracks) count only when they
turn non-finite, so a long run is never called diverged for having driven far.  The loops work on borrowed views of
their arrays and call closed_loop's right-hand side rhs() with data pointers (views.py): numba's reference
counting of the arrays took a large share of each step.
"""

from __future__ import annotations

import threading

import numpy as np

from ..jit import njit
from ..model.disturbance import noise_sequence
from ..model.metrics import rms_metrics
from ..model.paths import reference
from ..model.state import N_OUT, N_STATE, OUT_NAMES, STATE_NAMES, X, Y
from .closed_loop import closed_loop, digital_update, inputs, rhs
from .exponential import E2, E, P, Q, exact_block, held_input, step_table
from .views import borrowed, pointer
from .watch import NS_PER_STEP, _progress, interruptible_compilation  # noqa: F401  (also imported from here)


class SimulationDiverged(RuntimeError):
    """The state became non-finite or exceeded sim.divergence_limit; carries time [s] and state."""

    def __init__(self, t: float, state: dict[str, float], label: str = ""):
        self.t, self.state = t, state
        shown = ", ".join(f"{k}={v:.4g}" for k, v in state.items())
        super().__init__(f"simulation {label} diverged at t = {t:.6g} s; state: {shown}")


# Classical RK4 (one definition for the whole package; the theory loops of theory.py use it too):
#   k1 = f(t, x), k_i = f(t + c_i h, x + c_i h k_(i-1)) for i = 2, 3, 4, x+ = x + h (k1 + 2 k2 + 2 k3 + k4) / 6.
# The stage sequence is written out in each loop (numba cannot cache a step that takes the right-hand
# side as an argument); the nodes and weights live here once.  tests/test_simulation.py measures order 4.
RK4_C2, RK4_C3, RK4_C4 = 0.5, 0.5, 1.0  # integrate() relies on c3 = c2 and c4 = 1 (shared inputs)


@njit(nogil=True, inline="always")
def rk4_stage(x, k, c, h, xs):
    """xs = x + c h k: the state at which the next RK4 stage is evaluated."""
    for q in range(x.shape[0]):
        xs[q] = x[q] + c * h * k[q]


@njit(nogil=True, inline="always")
def rk4_update(x, k1, k2, k3, k4, h):
    """x += h (k1 + 2 k2 + 2 k3 + k4) / 6, in place."""
    for q in range(x.shape[0]):
        x[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])


# States that grow without bound in a run that tracks: the heading and the wheel angles (and their encoder
# counts) integrate the distance travelled (a circle's heading is omega t, a wheel turns v / r per second).
UNBOUNDED = ("theta", "phi_r", "phi_l", "enc_r", "enc_l")
# 1 for a state the divergence limit applies to, 0 for an accumulator (a numba compile-time constant)
BOUNDED = np.array([0.0 if n in UNBOUNDED else 1.0 for n in STATE_NAMES])


@njit(nogil=True)
def _unsafe(x, limit):
    """True if any bounded |x_i| > limit or any x_i is not finite (0 * inf and 0 * NaN are NaN, so an
    accumulator counts then only); no early exit, so the loop vectorises (it runs every step)."""
    bad = False
    for q in range(x.shape[0]):
        bad |= not (abs(x[q]) * BOUNDED[q] <= limit)  # also true for NaN
    return bad


@njit(nogil=True, inline="always")
def step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc):
    """The start of step i, shared by both integrators: the held disturbance draw, the controller sample
    (sampled runs, every sample_steps steps; k4 is its scratch), closed_loop at (t, x) into k1 and out, the
    trapezoid of the squared errors and the record.  rec = (rec_every, rec_state, rec_out); acc = (Int e_xy^2,
    Int e_th^2, e_xy^2 and e_th^2 at the step's start).  Returns (f1, f2, acc)."""
    sq_xy, sq_th, prev_xy, prev_th = acc
    rec_every, rec_state, rec_out = rec
    t = i * h
    j = min(i // hold_steps, noise.shape[0] - 1)
    f1, f2 = noise[j, 0], noise[j, 1]
    u = (f1, f2, ref[0], ref[1], ref[2], ref[3], ref[4])
    if sample_steps > 0 and i % sample_steps == 0:
        digital_update(t, x, u, meas_noise[min(i // sample_steps, meas_noise.shape[0] - 1)], p, k4, out)
    rhs(t, pointer(x), u, p, pointer(k1), pointer(out))
    cur_xy = out[Y.e_x] * out[Y.e_x] + out[Y.e_y] * out[Y.e_y]
    cur_th = out[Y.e_theta] * out[Y.e_theta]
    if i > 0:
        sq_xy += 0.5 * h * (prev_xy + cur_xy)
        sq_th += 0.5 * h * (prev_th + cur_th)
    if i % rec_every == 0:
        r = i // rec_every
        rec_state[r, :] = x
        rec_out[r, :] = out
        rec_out[r, Y.int_e_xy2], rec_out[r, Y.int_e_th2] = sq_xy, sq_th
    return f1, f2, (sq_xy, sq_th, cur_xy, cur_th)


@njit(nogil=True, inline="always")
def _buffers(x0, n_steps, rec_every):
    """One run's arrays: the records (rows at steps 0, rec_every, ...), the state, 8 work rows (RK4's k1..k4,
    stage states) and the signal rows (out, scratch; zeros: a sampled run leaves the controller's entries to
    digital_update and never reads them unset)."""
    n, n_rec = x0.shape[0], n_steps // rec_every + 1
    return np.empty((n_rec, n)), np.empty((n_rec, N_OUT)), x0.copy(), np.empty((8, n)), np.zeros((2, N_OUT))


@njit(nogil=True, inline="always")
def _borrow(bufs, noise, meas_noise):
    """Borrowed views (views.py) of a run's arrays, alive while the loop that borrows them runs: they are its
    arguments.  (rec, x, work, out, scratch, noise, meas_noise); rec = (rec_state, rec_out)."""
    rec_state, rec_out, x, work, outs = bufs
    o = borrowed(outs)
    rec = (borrowed(rec_state), borrowed(rec_out))
    return rec, borrowed(x), borrowed(work), o[0], o[1], borrowed(noise), borrowed(meas_noise)


@njit(nogil=True)
def integrate(x0, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps):
    """Fixed-step RK4 of closed_loop; with sample_steps > 0 a digital_update every sample_steps steps
    (at the start of the step, so the held voltages stay constant over whole RK4 steps), meas_noise
    holding one row of pose-noise draws per sample.

    Returns (status, n_done, rec_state, rec_out, sq_xy, sq_th, x): status 0 = finished, 1 = diverged
    at step n_done with state x; rec_* hold the samples at steps 0, rec_every, ...; sq_* are
    Int (e_x^2 + e_y^2) dt and Int e_theta^2 dt (trapezoid rule at the integration step).
    """
    bufs = _buffers(x0, n_steps, rec_every)
    status, n_done, sq_xy, sq_th = _rk4_loop(
        bufs, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps
    )
    return status, n_done, bufs[0], bufs[1], sq_xy, sq_th, bufs[2]


@njit(nogil=True)
def _rk4_loop(bufs, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps):
    """integrate()'s steps on borrowed views of its arrays ``bufs`` (_buffers), advanced in place; returns
    (status, n_done, sq_xy, sq_th)."""
    (rec_state, rec_out), x, w, out, scratch, noise, meas_noise = _borrow(bufs, noise, meas_noise)
    k1, k2, k3, k4, xs = w[0], w[1], w[2], w[3], w[4]
    rec, acc = (rec_every, rec_state, rec_out), (0.0, 0.0, 0.0, 0.0)
    ref = reference(0.0, p)
    for i in range(n_steps + 1):
        t = i * h
        f1, f2, acc = step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc)
        if i == n_steps:
            break
        um = inputs(t + RK4_C2 * h, f1, f2, p)  # RK4_C3 == RK4_C2: one reference for both
        rk4_stage(x, k1, RK4_C2, h, xs)
        rhs(t + RK4_C2 * h, pointer(xs), um, p, pointer(k2), pointer(scratch))
        rk4_stage(x, k2, RK4_C3, h, xs)
        rhs(t + RK4_C3 * h, pointer(xs), um, p, pointer(k3), pointer(scratch))
        t1 = (i + 1) * h  # RK4_C4 == 1: the end of the step is the next step's start
        u1 = inputs(t1, f1, f2, p)
        rk4_stage(x, k3, RK4_C4, h, xs)
        rhs(t1, pointer(xs), u1, p, pointer(k4), pointer(scratch))
        rk4_update(x, k1, k2, k3, k4, h)
        ref = (u1[2], u1[3], u1[4], u1[5], u1[6])
        if _unsafe(x, p.sim.divergence_limit):
            return 1, i + 1, acc[0], acc[1]
    return 0, n_steps, acc[0], acc[1]


@njit(nogil=True)
def integrate_exponential(x0, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps, blk, A, co):
    """integrate() of a sampled run (same arguments, records, returns) with the linear part A on the states blk
    solved exactly over each step, the rest by RK4 (exponential.py); (blk, A, co) = step_table(params)."""
    bufs = _buffers(x0, n_steps, rec_every)
    status, n_done, sq_xy, sq_th = _exponential_loop(
        bufs, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps, (blk, A, co)
    )
    return status, n_done, bufs[0], bufs[1], sq_xy, sq_th, bufs[2]


@njit(nogil=True)
def _exponential_loop(bufs, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps, table):
    """integrate_exponential()'s steps on borrowed views of its arrays (as _rk4_loop)."""
    (rec_state, rec_out), x, w, out, scratch, noise, meas_noise = _borrow(bufs, noise, meas_noise)
    blk, A, co = borrowed(table[0]), borrowed(table[1]), borrowed(table[2])
    k1, k2, k3, k4, xa, xb, xc, nh = w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7, : blk.shape[0]]
    rec, acc = (rec_every, rec_state, rec_out), (0.0, 0.0, 0.0, 0.0)
    ref = reference(0.0, p)
    for i in range(n_steps + 1):
        t = i * h
        f1, f2, acc = step_start(i, h, x, ref, p, noise, hold_steps, meas_noise, sample_steps, rec, k1, k4, out, acc)
        if i == n_steps:
            break
        held_input(k1, blk, A, x, nh)
        um = inputs(t + 0.5 * h, f1, f2, p)
        rk4_stage(x, k1, RK4_C2, h, xa)
        exact_block(co, E2, Q, x, blk, nh, xa)
        rhs(t + 0.5 * h, pointer(xa), um, p, pointer(k2), pointer(scratch))
        rk4_stage(x, k2, RK4_C3, h, xb)
        for q in blk:
            xb[q] = xa[q]
        rhs(t + 0.5 * h, pointer(xb), um, p, pointer(k3), pointer(scratch))
        rk4_stage(x, k3, RK4_C4, h, xc)
        exact_block(co, E, P, x, blk, nh, xc)
        u1 = inputs((i + 1) * h, f1, f2, p)
        rhs((i + 1) * h, pointer(xc), u1, p, pointer(k4), pointer(scratch))
        rk4_update(x, k1, k2, k3, k4, h)
        for q in blk:
            x[q] = xc[q]
        ref = (u1[2], u1[3], u1[4], u1[5], u1[6])
        if _unsafe(x, p.sim.divergence_limit):
            return 1, i + 1, acc[0], acc[1]
    return 0, n_steps, acc[0], acc[1]


def measurement_noise(params) -> np.ndarray:
    """Standard-normal pose-noise draws, one row (x, y, theta) per controller sample, from numpy's PCG64
    seeded with (seed, 1): a stream of its own, so the disturbance draws do not change with it."""
    d = params.digital
    if not d.sampled or (d.pose_noise_xy == 0.0 and d.pose_noise_theta == 0.0):
        return np.zeros((1, 3))
    n = int(np.ceil(params.duration / d.sample_time + 1e-9)) + 1
    return np.random.default_rng([params.seed, 1]).standard_normal((n, 3))


def initial_state(params, kernel) -> np.ndarray:
    """Robot at rest at the trajectory's initial pose; the command filter starts on V_c^raw(0)
    (``command_filter.start = command``) or at rest (``rest``), D-INIT."""
    x0 = np.zeros(N_STATE)
    x0[X.x : X.theta + 1] = params.trajectory.initial_pose
    x0[X.gamma_v] = x0[X.gamma_w] = kernel.aitsmc.gamma0
    if params.command_filter.start == "command":
        # V_c^raw(0) of the law on the true state: evaluated as a continuous controller whatever
        # digital.sample_time is (a sampled closed_loop does not run the law, and out would stay unset)
        continuous = kernel._replace(digital=kernel.digital._replace(sample_time=0.0))
        dx, out = np.zeros(N_STATE), np.zeros(N_OUT)
        closed_loop(0.0, x0, inputs(0.0, 0.0, 0.0, continuous), continuous, dx, out)
        x0[X.v_c], x0[X.omega_c] = out[Y.v_c_raw], out[Y.omega_c_raw]
    return x0


def compile_loop(params) -> None:
    """Compile (or load from the cache) the closed loop and its integrators for ``params``' kernel type
    (RK4 always, the exponential one if ``params`` use it); interruptible (see interruptible_compilation).
    Call it in the main thread before running threads.  Every kernel has the same type, so once an
    integrator has a signature there is nothing to do for it."""
    loops = [integrate] + ([integrate_exponential] if params.sim.integrator == "exponential" else [])
    if all(f.signatures for f in loops):
        return
    with interruptible_compilation(*loops):
        for f in loops:
            compile_entry(f.__name__, params)


# What warm() (running/batch.py) compiles, stage by stage, the entries of a stage in parallel processes: the
# closed loop's two halves (rhs, through closed_loop, which Python calls; the sampled controller), then the
# integrators, which call them and load them from the cache.
COMPILE_STAGES = (("closed_loop", "digital_update"), ("integrate", "integrate_exponential"))


def compile_entry(name: str, params) -> None:
    """Compile (or load from the cache) the entry ``name`` of COMPILE_STAGES for ``params``' kernel type,
    for the argument types its callers pass (a different type would compile it again, at the call)."""
    from numba import typeof

    kernel, x, out, u = params.kernel(), np.zeros(N_STATE), np.zeros(N_OUT), (0.0,) * 7  # u: inputs()
    # the integrators' (x0, p, noise, hold_steps, h, n_steps, rec_every, meas_noise, sample_steps)
    loop = (x, kernel, np.zeros((1, 2)), 1, params.sim.step, 0, 1, np.zeros((1, 3)), 0)
    if name == "closed_loop":  # and inputs(), which initial_state calls from Python too
        calls = [(closed_loop, (0.0, x, u, kernel, x, out)), (inputs, (0.0, 0.0, 0.0, kernel))]
    elif name == "digital_update":
        calls = [(digital_update, (0.0, x, u, np.zeros(3), kernel, x, out))]
    elif name == "integrate":
        calls = [(integrate, loop)]
    elif name == "integrate_exponential":
        calls = [(integrate_exponential, (*loop, *step_table(params)))]
    else:
        raise ValueError(f"no compiled entry {name!r}: one of {COMPILE_STAGES}")
    for function, values in calls:
        function.compile(tuple(typeof(v) for v in values))


def run_params(params, label: str = "", progress: bool = False):
    """Simulate one validated RunParams; returns a SimResult (see result.py).  With ``progress`` a run
    estimated at over 5 s shows its elapsed time on stderr."""
    from .result import SimResult

    compile_loop(params)
    kernel = params.kernel()
    h = params.sim.step
    n_steps = round(params.duration / h)
    hold = round(params.disturbance.sample_time / h)
    rec_every = round(params.sim.record_dt / h)
    noise = noise_sequence(params, params.duration)
    meas_noise, sample_steps = measurement_noise(params), round(params.digital.sample_time / h)
    x0 = initial_state(params, kernel)
    done = threading.Event()
    if progress and n_steps * NS_PER_STEP * 1e-9 > 5.0:
        threading.Thread(target=_progress, args=(n_steps, done), daemon=True).start()
    loop, table = (
        (integrate_exponential, step_table(params)) if params.sim.integrator == "exponential" else (integrate, ())
    )
    try:
        status, n_done, rec_state, rec_out, sq_xy, sq_th, x_end = loop(
            x0, kernel, noise, hold, h, n_steps, rec_every, meas_noise, sample_steps, *table
        )
    finally:
        done.set()
    if status != 0:
        raise SimulationDiverged(n_done * h, dict(zip(STATE_NAMES, x_end)), label)
    T = n_steps * h
    t = np.arange(rec_state.shape[0]) * rec_every * h
    signals = {"t": t}
    signals.update({n: rec_state[:, i] for i, n in enumerate(STATE_NAMES)})
    signals.update({n: rec_out[:, i] for i, n in enumerate(OUT_NAMES)})
    rms_xy, rms_th = rms_metrics(signals, T, sq_xy, sq_th, params.rms)
    metrics = {"RMS_xy": rms_xy, "RMS_theta": rms_th, "T_sim": T, "steps": n_steps}
    return SimResult(signals=signals, metrics=metrics, config=params.as_dict())
