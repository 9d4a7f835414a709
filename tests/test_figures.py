"""What Figures 4-18 measure and how they draw it, on synthetic records whose answer is known: the voltage
oscillation's frequency and amplitude per window, the corners of a reference and the spike and kick there,
the min-max envelope, the numerical floor of a group of signals, the expanded time axis, the zoom sizes,
the failure strip of the study figures; the slow swing a window's detrend leaves, the pairing of the windows
of one run at two steps, how far two paths are apart, and the tight zoom."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from replication.analysis.studies.plotting import failure_strip  # noqa: E402
from replication.reporting import floors, measure  # noqa: E402
from replication.reporting.pathplots import nice_up  # noqa: E402
from replication.reporting.timeseries import EXPANDED, expanded_time  # noqa: E402
from replication.reporting.voltages import envelope  # noqa: E402


class Record:
    """A result file's stand-in: signals by name and the config keys the measurements read."""

    def __init__(self, t, window=(0.4, 0.6), **signals):
        self.signals = {"t": t, **signals}
        self.config = {"disturbance": {"enabled": True, "t1": window[0], "t2": window[1]}}

    def __getitem__(self, name):
        return self.signals[name]


def test_the_oscillation_is_measured_per_window_at_its_own_frequency_and_amplitude():
    t = np.arange(0, 40, 1e-3)
    growing = 0.25 + 0.5 * t / t[-1]  # amplitude grows linearly over the run
    f = 23.3
    r = Record(
        t,
        u_r=1.0 + 0.1 * t + growing * np.sin(2 * np.pi * f * t),
        e_y=np.exp(-t / 10),
        theta_ref=np.full(t.size, 0.3),
    )
    o = measure.oscillation(r)
    assert o["t"].min() >= measure.TRANSIENT
    assert not ((o["t"] > 0.4 * t[-1]) & (o["t"] < 0.6 * t[-1])).any(), "a window inside the disturbance window"
    assert np.allclose(o["f"], f, atol=0.05), o["f"]
    # the trend is not the cycle; the peak-to-peak is the window's largest swing, at its end here (within 4 %:
    # the quadratic detrend takes a little of the partial cycle at the ends of a window)
    assert np.allclose(o["pp"], 2 * (0.25 + 0.5 * (o["t"] + measure.WIN / 2) / t[-1]), rtol=0.04)


def test_a_crossing_count_of_a_sparse_record_can_miss_the_frequency_the_spectrum_finds():
    t = np.arange(0, 2, 1e-2)  # 100 Hz: four samples a cycle of 24 Hz
    u = np.sin(2 * np.pi * 24.0 * t + 0.3) + 3 * t  # on a drifting mean
    r = Record(t, u_r=u)
    assert abs(measure.dominant_frequency(t, u) - 24.0) < 0.3
    assert abs(measure.crossing_count(r, at=0.0) - 24.0) > 3


def test_corners_are_steps_of_the_heading_not_its_wrap_at_pi():
    t = np.arange(0, 20, 1e-2)
    wrapped = np.angle(np.exp(1j * 0.7 * t))  # a heading that turns steadily and wraps at +-pi
    assert measure.corners(Record(t, theta_ref=wrapped)).size == 0
    steps = 0.5 * np.pi * (1 + np.floor(t / 5.0))  # the square: +pi/2 every 5 s, the last one at the end
    assert np.allclose(measure.corners(Record(t, theta_ref=steps)), [5.0, 10.0, 15.0])


def test_spike_and_kick_at_a_corner():
    t = np.arange(0, 10, 1e-3)
    tc, tz = 5.0, 5.5
    spike = 300 * np.exp(-(((t - tc - 0.005) / 0.006) ** 2))  # about 10 ms wide at half height
    kick = -6 * np.exp(-(((t - tz - 0.004) / 0.002) ** 2))
    r = Record(
        t,
        u_r=spike + kick,
        e_theta=np.where(t < tc, 0.0, np.where(t < tz, 1.0, -0.1)),
        theta_ref=np.where(t < tc, 0.0, 0.5 * np.pi),
    )
    (s,) = measure.corner_spikes(r)
    assert s["peak"] == pytest.approx(300, rel=1e-3) and s["t_peak"] == pytest.approx(0.005, abs=1e-3)
    assert s["width"] == pytest.approx(2 * 0.006 * math.sqrt(math.log(2)), abs=1.5e-3)
    assert s["t_zero"] == pytest.approx(0.5, abs=1e-3) and s["kick_dev"] == pytest.approx(-6, rel=0.05)


def test_the_envelope_keeps_every_extreme_in_time_order():
    rng = np.random.default_rng(1)
    t = np.arange(1003) * 1e-3
    u = rng.standard_normal(t.size)
    te, ue = envelope(t, u, k=10)
    assert np.all(np.diff(te) >= 0)
    bins = u[:1000].reshape(-1, 10)
    pairs = ue[:200].reshape(-1, 2)
    assert np.array_equal(np.sort(pairs, axis=1), np.column_stack([bins.min(axis=1), bins.max(axis=1)]))
    assert ue.size == 2 * 100 + 3 and np.array_equal(ue[200:], u[1000:])  # the partial last bin as it is


def test_the_numerical_floor_is_the_decade_above_the_highest_step_set_level():
    group = {"floor": 3.15e-8, "lowest_level": {"level": 1e-16}}
    assert floors.plot_floor({"groups": {"velocity": group}}, "velocity") == (1e-7, True)
    none = {"floor": None, "lowest_level": {"level": 1.25e-10}}
    assert floors.plot_floor({"groups": {"pose": none}}, "pose") == (1e-10, False)


def test_the_expanded_time_axis_gives_the_transient_its_share_of_the_width():
    fig, ax = plt.subplots()
    T = 63.0
    expanded_time(ax, T)
    to_axes = ax.transScale + ax.transLimits  # data -> axes fraction
    assert to_axes.transform([(measure.TRANSIENT, 1)])[0, 0] == pytest.approx(EXPANDED)
    assert to_axes.transform([(T, 1)])[0, 0] == pytest.approx(1.0)
    plt.close(fig)


def test_zoom_widths_are_round():
    assert [nice_up(x) for x in (0.0031, 0.005, 0.011, 0.3)] == [0.005, 0.005, 0.02, 0.5]


def test_the_failure_strip_puts_each_failure_in_its_strategys_row_with_its_count():
    fig, strip = plt.subplots()
    failure_strip(strip, {"group1": [25.0, 25.0, 50.0], "proposed": [25.0]})
    lines = [line for line in strip.get_lines() if not line.get_label().startswith("_")]
    got = {line.get_label(): (list(line.get_xdata()), set(line.get_ydata())) for line in lines}
    assert got == {"Group 1: diverged": ([25.0, 50.0], {1}), "This Paper: diverged": ([25.0], {2})}
    assert [t.get_text() for t in strip.texts] == ["2"]
    empty_fig, empty = plt.subplots()
    failure_strip(empty, {})
    assert [t.get_text() for t in empty.texts] == ["none diverged"]
    plt.close(fig)
    plt.close(empty_fig)


def test_log_ticks_are_round_and_at_least_two():
    from replication.reporting.voltages import round_ticks

    assert round_ticks(8e-4, 0.07) == [1e-3, 1e-2]
    assert round_ticks(0.0018, 0.025) == [0.003, 0.01]
    ticks = round_ticks(0.011, 0.031)  # no round value twice: two values inside the range
    assert len(ticks) == 2 and all(0.011 < t < 0.031 for t in ticks)


def test_the_one_period_mean_removes_the_bend_a_quadratic_detrend_leaves():
    t = np.arange(0, 1, 1e-3)
    f = 25.0
    cycle = 0.5 * np.sin(2 * np.pi * f * t)
    bend = 0.6 * np.sin(2 * np.pi * 1.5 * t)  # the path's own, slower swing: not a quadratic over the window
    slow, pp_cycle = measure.slow_left(t, cycle + bend, f)
    assert slow > 0.5, slow
    assert pp_cycle == pytest.approx(1.0, rel=0.05)
    # a quadratic trend: next to nothing left of it (the fit itself takes a little of the partial cycles)
    flat_slow, flat_pp = measure.slow_left(t, cycle + 0.3 * t**2, f)
    assert flat_slow < 0.05 and flat_pp == pytest.approx(1.0, rel=0.05)


def test_windows_are_paired_by_their_mid_time():
    a = {"t": np.array([5.5, 6.5, 8.5, 9.5])}
    b = {"t": np.array([5.5, 7.5, 8.5, 9.5])}
    ia, ib = measure.paired(a, b)
    assert list(a["t"][ia]) == [5.5, 8.5, 9.5] and list(b["t"][ib]) == [5.5, 8.5, 9.5]


class Paths:
    """A Runs stand-in: straight paths along x, strategy c at lateral offset offsets[c](t)."""

    def __init__(self, offsets):
        self.t = np.linspace(0, 10, 1001)
        self.offsets = offsets

    def __call__(self, c, v, neso):
        t = self.t
        zero = np.zeros_like(t)
        return Record(t, x=t, y=self.offsets[c](t), x_ref=t, y_ref=zero)


def test_two_paths_are_apart_where_they_part_and_one_line_elsewhere():
    runs = Paths({"a": lambda t: 0 * t, "b": lambda t: np.where((t >= 2) & (t < 4), 0.02, 0.0)})
    got = measure.apart(runs, 1.0, False, "a", "b", within=0.01)
    assert got["max"] == pytest.approx(0.02) and 0.2 <= got["at"] < 0.4
    assert got["share"] == pytest.approx(0.8, abs=0.01)
    assert len(got["stretches"]) == 1 and got["stretches"][0] == pytest.approx([0.2, 0.4], abs=0.01)


def test_a_tight_zoom_is_sized_on_the_robots_but_the_farthest():
    from replication.reporting import pathplots

    offsets = {"group2": lambda t: 0 * t + 3e-4, "group1": lambda t: 0 * t - 2e-4, "proposed": lambda t: 0 * t + 0.02}
    runs = Paths(offsets)
    assert pathplots.zoom_half_width(runs, 1.0, False, 0.5) == 0.05  # 1.6 x 2 cm, rounded up
    assert pathplots.zoom_half_width(runs, 1.0, False, 0.5, tight=True) == 0.0005  # 1.6 x 0.3 mm, rounded up
    assert pathplots.tight_drawn(runs, 1.0, False, 0.5) and pathplots.farthest(runs, 1.0, False, 0.5) == "proposed"
    assert pathplots.width_text(0.0005) == "1 mm" and pathplots.width_text(0.05) == "10 cm"
