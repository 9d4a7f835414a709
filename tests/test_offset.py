"""The candidates of the systematic offset (analysis/offset.py, REPORT.md section 9.4) do what they say.

Each RMS definition of eq. (44) (model/metrics.py RMSParams) on signals whose RMS is known in closed form;
each new config choice (rms.*, sim.stop_time, trajectory.corner_radius, the initial pose on the path)
changes what it should and nothing else, and its defaults are the formula and the runs as before; the
offset statistics on synthetic tables whose answers are known."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from replication.analysis import offset
from replication.engine.params import ConfigError, RunParams
from replication.engine.simulation import run_params
from replication.model.metrics import RMSParams, rms, rms_metrics
from replication.model.paths import reference_at
from replication.model.paths.square import SquareParams
from replication.paper import METRICS, STRATEGIES

T, N = 10.0, 20000  # [s] record length, record intervals of the synthetic signals


def _signals(ex, ey=None, th=None, thr=None, t=None):
    """A synthetic record: errors e_x, e_y [m] (world errors equal, heading 0), heading error and the
    running integrals by the trapezoid rule (what the simulation records); (signals, sq_xy, sq_th)."""
    t = np.linspace(0.0, T, N + 1) if t is None else t
    ey = np.zeros_like(t) if ey is None else ey
    thr = np.zeros_like(t) if thr is None else thr
    th = np.zeros_like(t) if th is None else th
    eth = np.arctan2(np.sin(thr - th), np.cos(thr - th))
    run = lambda q: np.r_[0.0, np.cumsum(0.5 * np.diff(t) * (q[1:] + q[:-1]))]  # noqa: E731
    s = {
        "t": t,
        "e_x": ex,
        "e_y": ey,
        "x": np.zeros_like(t),
        "y": np.zeros_like(t),
        "x_ref": ex,
        "y_ref": ey,
        "theta": th,
        "theta_ref": np.arctan2(np.sin(thr), np.cos(thr)),  # as a path's atan2 would give it
        "e_theta": eth,
        "int_e_xy2": run(ex**2 + ey**2),
        "int_e_th2": run(eth**2),
    }
    return s, s["int_e_xy2"][-1], s["int_e_th2"][-1]


def _rms(s, sq_xy, sq_th, **kw):
    return rms_metrics(s, float(s["t"][-1]), sq_xy, sq_th, RMSParams(**kw))


# ------------------------------------------------------------------------------ RMS definitions, known answers
def test_defaults_are_the_step_level_integral_whatever_the_record():
    s, _, _ = _signals(np.full(N + 1, np.nan))  # a record that would poison any other definition
    assert _rms(s, 2.0, 8.0) == (rms(2.0, T), rms(8.0, T)) == (math.sqrt(0.2), math.sqrt(0.8))


def test_ramp_integral_record_and_mean_norm():
    """e_x = A t / T: RMS = A / sqrt(3) (integral), A sqrt((2N + 1) / (6N)) over the N + 1 samples, mean |e| = A / 2."""
    A = 0.3
    t = np.linspace(0.0, T, N + 1)
    s, sq, _ = _signals(A * t / T)
    assert _rms(s, sq, 0.0)[0] == pytest.approx(A / math.sqrt(3), rel=1e-8)
    assert _rms(s, sq, 0.0, source="record")[0] == pytest.approx(A * math.sqrt((2 * N + 1) / (6 * N)), rel=1e-12)
    for source in ("integral", "record"):
        assert _rms(s, sq, 0.0, position="mean_norm", source=source)[0] == pytest.approx(A / 2, rel=1e-12)


def test_start_up_interval_on_a_decay():
    """e = A exp(-t / tau) over [s, T]: RMS^2 = A^2 tau (exp(-2s/tau) - exp(-2T/tau)) / (2 (T - s)), from the
    recorded running integral (norm) and from the record's trapezoid (sum, e_y = 0)."""
    A, tau = 1.5, 0.7
    t = np.linspace(0.0, T, N + 1)
    s, sq, _ = _signals(A * np.exp(-t / tau))
    for start in (0.0, 0.5, 2.0):
        want = A * math.sqrt(tau * (math.exp(-2 * start / tau) - math.exp(-2 * T / tau)) / (2 * (T - start)))
        assert _rms(s, sq, 0.0, start=start)[0] == pytest.approx(want, rel=1e-6)
        assert _rms(s, sq, 0.0, start=start, position="sum")[0] == pytest.approx(want, rel=1e-6)
    assert _rms(s, sq, 0.0, start=2.0)[0] < _rms(s, sq, 0.0)[0] / 10  # the transient is gone


def test_separate_components_in_the_robot_and_the_world_frame():
    """Heading pi/4, world error (A, 0): robot frame (A cos, -A sin); norm A, sum_world A, sum sqrt(2) A."""
    A = 0.2
    t = np.linspace(0.0, T, N + 1)
    s, sq, sq_th = _signals(np.full_like(t, A * math.cos(math.pi / 4)), np.full_like(t, -A * math.sin(math.pi / 4)))
    s = s | {"x_ref": np.full_like(t, A), "y_ref": np.zeros_like(t)}
    assert _rms(s, sq, sq_th)[0] == pytest.approx(A, rel=1e-12)
    assert _rms(s, sq, sq_th, position="sum_world")[0] == pytest.approx(A, rel=1e-12)
    assert _rms(s, sq, sq_th, position="sum")[0] == pytest.approx(math.sqrt(2) * A, rel=1e-12)


@pytest.mark.parametrize("c", [1.0, -2.5, 4.0, -5.0])
def test_heading_unwrapped_only_differs_beyond_pi(c):
    """theta_ref = w t (recorded through atan2, so it jumps by 2 pi), theta = w t - c: the wrapped error is c
    wrapped to (-pi, pi], the unwrapped one c itself; equal while |c| <= pi."""
    t = np.linspace(0.0, T, N + 1)
    w = 1.3
    s, sq, sq_th = _signals(np.zeros_like(t), th=w * t - c, thr=w * t)
    wrapped = math.atan2(math.sin(c), math.cos(c))
    assert _rms(s, sq, sq_th)[1] == pytest.approx(abs(wrapped), rel=1e-9)
    got = _rms(s, sq, sq_th, heading="unwrapped")[1]
    assert got == pytest.approx(abs(c), rel=1e-9)
    if abs(c) <= math.pi:  # equal but for the rounding of unwrap's 2 pi k
        assert got == pytest.approx(_rms(s, sq, sq_th)[1], rel=1e-14)


# ------------------------------------------------------------------------------ the config choices in runs
SQUARE = dict(trajectory=SquareParams(), speed=0.6, sim=dataclasses.replace(RunParams().sim, laps=0.4))


@pytest.fixture(scope="module")
def square_run():
    return run_params(RunParams(**SQUARE))


def _same_signals(a, b) -> bool:
    return a.signals.keys() == b.signals.keys() and all(np.array_equal(a[k], b[k]) for k in a.signals)


@pytest.mark.parametrize(
    "choice",
    [
        dict(source="record"),
        dict(start=2.0),
        dict(position="sum"),
        dict(position="mean_norm"),
        dict(heading="unwrapped"),
    ],
    ids=lambda d: ",".join(f"{k}={v}" for k, v in d.items()),
)
def test_rms_choices_change_the_metrics_only(square_run, choice):
    """The signals are the default run's, bit for bit; the metrics are the definition's on its record."""
    res = run_params(RunParams(**SQUARE, rms=RMSParams(**choice)))
    assert _same_signals(res, square_run)
    T_sim = square_run.metrics["T_sim"]
    sq_xy, sq_th = (square_run.metrics[m] ** 2 * T_sim for m in METRICS)  # the default's step integrals
    want = rms_metrics(square_run.signals, T_sim, sq_xy, sq_th, RMSParams(**choice))
    assert (res.metrics["RMS_xy"], res.metrics["RMS_theta"]) == pytest.approx(want, rel=1e-12)
    assert want != pytest.approx((square_run.metrics["RMS_xy"], square_run.metrics["RMS_theta"]), rel=1e-6) or (
        choice == dict(heading="unwrapped")
    )
    if choice == dict(heading="unwrapped"):  # the square's heading error stays within pi: no change at all
        assert res.metrics == square_run.metrics


def test_rounded_corner_changes_the_square_only_from_its_first_arc(square_run):
    rho = 0.25
    res = run_params(RunParams(**SQUARE | dict(trajectory=SquareParams(corner_radius=rho))))
    t = res["t"]
    arc = (SquareParams().side - rho) / SQUARE["speed"]  # [s] where the first arc begins
    before, after = t < arc - 0.01, t > arc + 0.05
    assert all(np.array_equal(res[k][before], square_run[k][before]) for k in res.signals)
    assert not np.allclose(res["theta_ref"][after], square_run["theta_ref"][after])
    turn = SQUARE["speed"] / rho * res.params.sim.record_dt  # [rad] per record on the arc
    assert np.abs(np.diff(res["theta_ref"])).max() == pytest.approx(turn)  # no heading step: the arc turns it
    assert np.abs(np.diff(square_run["theta_ref"])).max() == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("rho", [0.1, 0.5, 1.0])
def test_rounded_reference_is_a_tangent_quarter_circle(rho):
    """v_ref, omega_ref are the pose's derivatives (central differences), |omega_ref| = speed / rho on an arc
    and 0 on a side, theta_ref is continuous, and the path keeps within rho (1 - 1/sqrt 2) of the square."""
    speed, dt = 0.3, 1e-5
    sq = SquareParams(corner_radius=rho)
    k = RunParams(trajectory=sq, speed=speed).kernel()
    lap = 4 * sq.side / speed
    unit = math.pi * rho / 2 + sq.side - 2 * rho  # an arc and the straight after it
    joints = [(sq.side - rho + j * unit + a) / speed for j in range(8) for a in (0.0, math.pi * rho / 2)]
    arcs = 0
    for t in np.linspace(0.001, 2 * lap, 601):
        if min(abs(t - tj) for tj in joints) < 3 * dt:  # an arc's end between t - dt and t + dt
            continue
        x0, y0, th0, v, w = reference_at(t, k)
        xm, ym, thm, _, _ = reference_at(t - dt, k)
        xp, yp, thp, _, _ = reference_at(t + dt, k)
        assert math.hypot(xp - xm, yp - ym) / (2 * dt) == pytest.approx(v, rel=1e-6) and v == speed
        assert math.atan2(yp - ym, xp - xm) == pytest.approx(math.atan2(math.sin(th0), math.cos(th0)), abs=1e-5)
        assert (thp - thm) / (2 * dt) == pytest.approx(w, abs=1e-4 * speed / rho)
        assert w in (0.0, speed / rho)
        arcs += w > 0
        gap = min(abs(x0), abs(x0 - 2), abs(y0), abs(y0 - 2))  # distance to the nearest side's line
        assert gap <= rho * (1 - 1 / math.sqrt(2)) + 1e-9 and -1e-9 <= x0 <= 2 + 1e-9 and -1e-9 <= y0 <= 2 + 1e-9
    assert arcs > 0


def test_tiny_corner_radius_is_the_sharp_square_away_from_the_corners():
    sharp, tiny = (RunParams(trajectory=SquareParams(corner_radius=r), speed=0.3).kernel() for r in (0.0, 1e-9))
    for t in np.linspace(0.0, 26.0, 263):
        if min(abs(t - j * 2 / 0.3) for j in range(5)) > 1e-3:
            assert reference_at(t, tiny) == pytest.approx(reference_at(t, sharp), abs=1e-8)


@pytest.mark.parametrize(
    "override,key",
    [
        ("trajectory.corner_radius=1.5", "trajectory.corner_radius"),
        ("trajectory.corner_radius=-0.1", "trajectory.corner_radius"),
        ("rms.start=100", "rms.start"),
        ("rms.position=max", "rms.position"),
        ("rms.heading=none", "rms.heading"),
        ("sim.stop_time=-1", "sim.stop_time"),
    ],
)
def test_bad_values_are_refused_naming_the_key(params_of, override, key):
    with pytest.raises(ConfigError, match=f"'{key}'"):
        params_of("trajectory=square", override)


def test_corner_radius_is_the_squares_own_key(params_of):
    with pytest.raises(ConfigError, match="trajectory.corner_radius"):
        params_of("trajectory=circle", "+trajectory.corner_radius=0.1")


@pytest.mark.parametrize("path,speed_level", [("circle", 0), ("eight", 2), ("square", 1)])
def test_stop_time_fixes_T_sim_at_every_speed(params_of, path, speed_level):
    p = params_of(f"trajectory={path}", f"speed_level={speed_level}", "sim.stop_time=30")
    assert p.duration == pytest.approx(30.0, abs=1e-9)
    q = params_of(f"trajectory={path}", f"speed_level={speed_level}")
    assert q.duration == round(q.lap_time / q.sim.step) * q.sim.step  # the default: one lap, as before
    with pytest.raises(ConfigError, match="'sim.laps'"):
        params_of(f"trajectory={path}", "sim.stop_time=30", "sim.laps=2")


@pytest.mark.parametrize("path,want", [("circle", (0.0, 1.0, 0.0)), ("square", (2.0, 0.0, math.pi / 2))])
def test_initial_pose_on_the_path_is_the_reference_at_zero(params_of, path, want):
    p = offset.apply(params_of(f"trajectory={path}"), [("trajectory.initial_pose", offset.ON_PATH)])
    assert p.trajectory.initial_pose == pytest.approx(want, abs=1e-12)


def test_initial_pose_on_the_eight_heads_along_it(params_of):
    p = offset.apply(params_of("trajectory=eight"), [("trajectory.initial_pose", offset.ON_PATH)])
    tr = p.trajectory
    assert tr.initial_pose == pytest.approx((0.0, 0.0, math.atan2(2 * tr.amp_y, tr.amp_x)), abs=1e-12)


def test_a_path_key_leaves_the_other_paths_unchanged(params_of):
    for path in ("circle", "eight"):
        p = params_of(f"trajectory={path}")
        assert offset.apply(p, [("trajectory.corner_radius", 0.3)]) == p
    q = offset.apply(params_of("trajectory=square"), [("trajectory.corner_radius", 0.3)])
    assert q.trajectory == dataclasses.replace(params_of("trajectory=square").trajectory, corner_radius=0.3)
    with pytest.raises(ConfigError, match="corner_radius"):
        offset.apply(params_of("trajectory=square"), [("trajectory.corner_radius", 5.0)])


# ------------------------------------------------------------------------------ the offset statistics
def _ours(factor) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The paper's tables and ours = paper x factor(strategy, metric)."""
    P = offset.paper_features()
    O = P.copy()
    for m in METRICS:
        O[m] = [v * factor(s, m) for v, s in zip(P[m], P.strategy)]
    return O, P


def test_statistics_of_a_synthetic_table():
    """ours / paper = 1.1 for RMS_xy, 0.5 for RMS_theta (54 cells each): the median of 108 ratios is the mean of
    the middle two, 0.8; half lie below, half within [0.8, 1.2]."""
    O, P = _ours(lambda s, m: 1.1 if m == "RMS_xy" else 0.5)
    row = offset.statistics(offset.ratios(O, P), default_log=math.log(0.5))
    assert row["cells"] == 108
    assert row["median_ratio"] == pytest.approx(0.8)
    assert row["below"] == 0.5 and row["in_band"] == 0.5
    assert row["median_ratio_RMS_xy"] == pytest.approx(1.1) and row["median_ratio_RMS_theta"] == pytest.approx(0.5)
    assert row["median_log"] == pytest.approx((math.log(1.1) + math.log(0.5)) / 2)
    assert row["removed"] == pytest.approx(1 - row["median_log"] / math.log(0.5))
    for s in STRATEGIES:
        assert row[f"median_ratio_{s}"] == pytest.approx(0.8)
        assert row[f"median_ratio_{s}_RMS_theta"] == pytest.approx(0.5)


def test_statistics_per_strategy_and_a_diverged_run():
    f = dict(zip(STRATEGIES, (0.5, 1.0, 2.0)))
    O, P = _ours(lambda s, m: f[s])
    O.loc[0, "RMS_xy"] = math.nan  # a diverged run's cell is left out
    row = offset.statistics(offset.ratios(O, P), default_log=math.log(0.5))
    assert row["cells"] == 107
    assert row["median_ratio"] == pytest.approx(1.0) and row["removed"] == pytest.approx(1.0)
    assert [row[f"median_ratio_{s}"] for s in STRATEGIES] == pytest.approx([0.5, 1.0, 2.0])
    assert O.strategy[0] == STRATEGIES[0]  # the removed cell was one of the 36 below
    assert row["below"] == pytest.approx(35 / 107) and row["in_band"] == pytest.approx(36 / 107)
    assert not offset.explains(row) and offset.explains({c: 1.05 for c in row if c.startswith("median_ratio")})


def test_moved_is_the_largest_relative_change_of_a_median():
    d = {"median_ratio": 0.8, **{f"median_ratio_{s}": 0.8 for s in STRATEGIES}}
    r = d | {f"median_ratio_{STRATEGIES[1]}": 0.88}
    assert offset.moved(d, d) == 0 and offset.moved(r, d) == pytest.approx(0.1)


def test_combination_takes_per_family_the_active_value_closest_to_the_paper():
    log = math.log(0.8)
    rows = [  # family, candidate, moved, median log
        ("a", "a1", 0.05, 0.5 * log),
        ("a", "a2", 0.10, 0.1 * log),  # the closest of family a
        ("a", "a3", 0.30, -2.5 * log),  # overshoots the paper by more than the offset: further away
        ("b", "b1", 0.001, 0.2 * log),  # inactive
        ("c", "c1", 0.05, 1.5 * log),  # adds offset
        ("d", "d1", 0.05, -0.3 * log),  # past the paper, but closer
    ]
    T = pd.DataFrame(rows, columns=["family", "candidate", "moved", "median_log"])
    T = T.assign(kind="candidate", removed=1 - T.median_log / log)
    assert offset.combination(T, threshold=0.01) == ["a2", "d1"]


def _table(factors: dict[str, tuple[str, str, float]]) -> pd.DataFrame:
    """An offset table of synthetic rows: {label: (kind, family, ours / paper in every cell)}."""
    P = offset.paper_features()
    rows = []
    D = None
    for label, (kind, family, f) in factors.items():
        O, _ = _ours(lambda s, m, f=f: f)
        row = offset.statistics(offset.ratios(O, P), D["median_log"] if D else math.nan)
        D = D or row
        rows.append({"kind": kind, "family": family, "deviation": "-", "candidate": label, **row})
    return pd.DataFrame(rows).assign(moved=[offset.moved(r, D) for r in rows])


@pytest.mark.parametrize("explained", [True, False])
def test_the_report_block_says_what_the_table_says(tmp_path, explained):
    rows = {
        "defaults": ("default", "-", 0.8),
        "seed = 1": ("numerical", "numerical", 0.8 * 1.0001),
        "x = 1": ("candidate", "x", 1.0 if explained else 0.85),
        "y = 1": ("candidate", "y", 0.8 * 1.005),  # moves 0.5 %: below the 1 % floor
        "z = 1": ("candidate", "z", 0.5),  # away from the paper
    }
    T = _table(rows)
    assert offset.combination(T, offset.ACTIVE_FLOOR) == ["x = 1"]
    f = tmp_path / "offset.csv"
    T.to_csv(f, index=False)
    text = offset.offset_block(str(f))
    assert "| **x = 1** |" in text and "| y = 1 |" in text and "| **z = 1** |" in text
    assert "Inactive: y = 1." in text and "towards the paper: x = 1;" in text and "away from it: z = 1." in text
    assert "at most 0.01 %" in text and "more than 1 %" in text
    assert ("Explained" in text and "by: x = 1" in text) != ("None explains the offset" in text) == (not explained)
    assert "0.800 and 100 % lie below" in text


@pytest.mark.parametrize(
    "override,key,want",
    [("reading.laps=0.5", ("sim", "laps"), 0.5), ("reading.rms_position=sum_world", ("rms", "position"), "sum_world")],
)
def test_reading_keys_of_the_active_candidates_reach_their_fields(params_of, override, key, want):
    """The search's factors are reading keys: D-TSIM's laps and D-RMS's position arrive in the run's blocks."""
    got = params_of("trajectory=square", override)
    for k in key:
        got = getattr(got, k)
    assert got == want
