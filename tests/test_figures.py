"""What Figures 4-18 measure and how they draw it, on synthetic records whose answer is known: the voltage
oscillation's frequency and amplitude per window, the corners of a reference and the spike and kick there,
the min-max envelope, the numerical floor of a group of signals on each path, the broken time axis, the zoom
sizes and the point-to-segment distance they are sized on, the symmetric log voltage axis, the failure strip
of the study figures; the slow swing a window's detrend leaves, the pairing of the windows of one run at two
steps, how far two paths are apart, and the tight zoom."""

from __future__ import annotations

import math
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from replication.analysis.studies.plotting import failure_strip  # noqa: E402
from replication.paper import STRATEGIES  # noqa: E402
from replication.reporting import floors, measure  # noqa: E402
from replication.reporting.figbase import envelope  # noqa: E402
from replication.reporting.pathplots import nice_up  # noqa: E402
from replication.reporting.timeseries import GAP, LEFT, break_time, broken_time, time_axis_text  # noqa: E402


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
    # about the one-period mean, one period clear of the window's ends; the quadratic detrend takes a little
    # of the partial cycle at the ends of a window)
    for pp in (o["pp"], o["pp_detrend"]):
        assert np.allclose(pp, 2 * (0.25 + 0.5 * (o["t"] + measure.WIN / 2) / t[-1]), rtol=0.04)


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


def test_the_numerical_floor_is_the_decade_above_the_highest_step_set_level_of_each_path():
    group = {"floor": 3.15e-8, "lowest_level": {"level": 1e-16}}
    none = {"floor": None, "lowest_level": {"level": 1.25e-10}}
    other = {"floor": None, "lowest_level": {"level": 3e-6}}
    fl = {"paths": {"circle": {"velocity": group, "pose": none}, "eight": {"pose": other}}}
    assert floors.plot_floor(fl, "velocity", "circle") == (1e-7, True)
    assert floors.plot_floor(fl, "pose", "circle") == (1e-10, False)
    assert floors.plot_floor(fl, "pose", "eight") == (1e-6, False)  # its own path's levels, not the circle's


class _Run(dict):
    """A run's signals (r["t"], r["e_x"]) and the config keys floors reads."""

    def __init__(self, step: float, record_dt: float, n: int, e: np.ndarray):
        every = round(record_dt / step)
        super().__init__(t=np.arange(n) * every * step, e_x=e)  # as simulation.run_params writes t
        self.config = {"sim": {"step": step, "record_dt": record_dt}}


def test_the_floor_reads_the_half_step_runs_at_the_table_runs_record_instants_only():
    """The runs at h/2 are recorded every 1 ms; the settled level must come from the samples on the table
    runs' 10 ms instants (the planted values between them would move the median), and a record that does not
    fall on those instants is refused."""
    e = np.arange(1.0, 12.0)  # 11 samples every 10 ms
    a = _Run(1e-3, 1e-2, 11, e)
    fine = np.full(101, 1e3)
    fine[::10] = e
    b = _Run(5e-4, 1e-3, 101, fine)
    every = floors._every(a, b)
    assert every == 10
    assert floors.settled_level(b, "e_x", every) == floors.settled_level(a, "e_x") == 10.5
    assert floors.settled_level(b, "e_x") == 1e3
    with pytest.raises(SystemExit, match="not recorded on the instants"):
        floors._every(a, _Run(5e-4, 3e-3, 34, np.ones(34)))


def test_the_time_axis_breaks_after_the_transient_or_before_the_window_and_is_linear_on_both_sides():
    r = Record(np.linspace(0, 12.2, 1221), window=(0.4, 0.6))  # the window starts at 4.88 s, before 5 s
    assert break_time(r) == pytest.approx(0.4 * 12.2)
    late = Record(np.linspace(0, 50.0, 5001), window=(0.4, 0.6))
    assert break_time(late) == measure.TRANSIENT
    fig, ax = plt.subplots()
    broken_time(ax, 50.0, measure.TRANSIENT)
    to_axes = ax.transScale + ax.transLimits  # data -> axes fraction
    x = [to_axes.transform([(t, 1)])[0, 0] for t in (0.0, 2.0, measure.TRANSIENT, 5.0 + 1e-9, 27.5, 50.0)]
    left, right = LEFT - GAP / 2, LEFT + GAP / 2
    assert x[0] == pytest.approx(0) and x[2] == pytest.approx(left) and x[3] == pytest.approx(right)
    assert x[1] == pytest.approx(left * 2 / measure.TRANSIENT)  # linear left of the break
    assert x[4] == pytest.approx((right + 1) / 2) and x[5] == pytest.approx(1)  # linear right of it
    gap = [p for p in ax.patches if p.get_width() == pytest.approx(GAP)]
    assert len(gap) == 1 and gap[0].get_zorder() > 2  # the band over the data at the break
    assert sum(len(line.get_xdata()) for line in ax.lines if line.get_label() == "_break") == 4  # its slashes
    plt.close(fig)


class _Runs:
    """A Runs stand-in: the run of every strategy and NESO setting at a speed lasts ``durations[speed]`` s."""

    def __init__(self, durations):
        self.durations = durations

    def speeds(self):
        return list(self.durations)

    def __call__(self, strategy, speed, neso):
        return Record(np.linspace(0, self.durations[speed], 101), window=(0.4, 0.6))


def test_the_caption_says_where_each_speed_s_time_axis_breaks():
    # at 1 m/s the run lasts 12.2 s: its window starts at 4.88 s, before the transient's 5 s
    text = time_axis_text(_Runs({0.25: 48.8, 0.5: 24.4, 1.0: 12.2}))
    start = f"time axes broken (slashes) at {measure.TRANSIENT:g} s"
    assert text.startswith(f"{start} (4.88 s at 1 m/s: the disturbance window's start),"), text
    assert f"{100 * LEFT:.0f} % of the width" in text and not re.search(r"\d/\d", text), text
    assert time_axis_text(_Runs({0.25: 48.8, 0.5: 24.4})).startswith(f"{start}, the left part")


def test_the_proposed_path_is_the_farthest_only_beyond_the_printed_digits():
    from replication.reporting.captions import proposed_farthest

    a, b, c = STRATEGIES  # c: This Paper
    assert c == "proposed"
    assert proposed_farthest({a: 0.0100, b: 0.0050, c: 0.0120}, 100)
    assert not proposed_farthest({a: 0.01401, b: 0.0050, c: 0.01403}, 100)  # 1.40 cm both: a tie
    assert not proposed_farthest({a: 0.0140, b: 0.0050, c: 0.0120}, 100)


def test_zoom_widths_are_round():
    assert [nice_up(x) for x in (0.0031, 0.005, 0.011, 0.3)] == [0.005, 0.005, 0.02, 0.5]


def test_the_failure_strip_puts_each_failure_in_its_strategys_row_with_its_count():
    from replication.style import colour

    fig, strip = plt.subplots()
    a, b = STRATEGIES[1], STRATEGIES[2]
    failure_strip(strip, {a: [25.0, 25.0, 50.0], b: [25.0]}, rows=list(STRATEGIES))
    drawn = [line for line in strip.get_lines() if len(line.get_xdata())]
    got = {line.get_color(): (list(line.get_xdata()), set(line.get_ydata())) for line in drawn}
    assert got == {colour(a): ([25.0, 50.0], {1}), colour(b): ([25.0], {2})}
    assert [t.get_text() for t in strip.texts] == ["2"]
    # one legend entry per kind of mark, not one per strategy
    assert [line.get_label() for line in strip.get_lines() if not line.get_label().startswith("_")] == [
        "diverged (strip above; colour: strategy)"
    ]
    empty_fig, empty = plt.subplots()
    failure_strip(empty, {})
    assert [t.get_text() for t in empty.texts] == ["none diverged"]
    plt.close(fig)
    plt.close(empty_fig)


def test_log_ticks_are_round_and_at_least_two():
    from replication.reporting.voltages import round_ticks

    assert round_ticks(8e-4, 0.07) == [1e-3, 1e-2]
    assert round_ticks(0.0018, 0.025) == pytest.approx([0.002, 0.005, 0.01, 0.02])  # 1-2-5, never 1-3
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
    """A Runs stand-in: straight paths along x at 1 m/s, strategy c at lateral offset offsets[c](t)."""

    def __init__(self, offsets, samples: int = 1001):
        self.t = np.linspace(0, 10, samples)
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


def test_a_tight_zoom_is_sized_on_the_robots_but_the_farthest_and_never_below_the_records_steps():
    from replication.reporting import pathplots

    near, far = STRATEGIES[0], STRATEGIES[-1]
    offsets = {c: (lambda t: 0 * t + 3e-4) for c in STRATEGIES} | {far: lambda t: 0 * t + 0.02}
    fine = Paths(offsets, samples=100001)  # steps of 0.1 mm
    assert pathplots.zoom_half_width(fine, 1.0, False, 0.5) == 0.05  # 1.6 x 2 cm, rounded up
    assert pathplots.zoom_half_width(fine, 1.0, False, 0.5, tight=True) == 0.0005  # 1.6 x 0.3 mm, rounded up
    assert pathplots.tight_drawn(fine, 1.0, False, 0.5) and pathplots.farthest(fine, 1.0, False, 0.5) == far
    assert pathplots.width_text(0.0005) == "1 mm" and pathplots.width_text(0.05) == "10 cm"
    coarse = Paths(offsets)  # steps of 1 cm: a zoom narrower than ZOOM_STEPS of them would show chords only
    h = pathplots.zoom_half_width(coarse, 1.0, False, 0.5, tight=True)
    assert h >= pathplots.ZOOM_STEPS * 0.01 and h == nice_up(h), h
    assert measure.distances(fine, 1.0, False, 0.5)[near] == pytest.approx(3e-4)


def test_the_distance_from_a_path_is_to_its_segments_not_its_samples():
    x, y = np.array([0.0, 1.0]), np.array([0.0, 0.0])  # two samples 1 m apart
    assert measure.point_to_path(0.5, 0.004, x, y) == pytest.approx(0.004)  # between them, 4 mm off
    assert measure.point_to_path(2.0, 0.0, x, y) == pytest.approx(1.0)  # beyond the last: to its end
    assert measure.point_to_path(0.5, 0.0, np.array([0.0, 0.0]), np.array([0.0, 0.0])) == pytest.approx(0.5)


def test_the_voltage_axis_is_linear_within_the_settled_range_and_logarithmic_beyond():
    from replication.reporting.voltages import LABEL_GAP, symlog_axis

    fig, ax = plt.subplots()
    symlog_axis(ax, 2.0, 300.0, mark=12.0)
    assert ax.get_yscale() == "symlog" and ax.get_ylim() == (-300.0, 300.0)
    to = ax.transScale + ax.transLimits
    y = [to.transform([(0, v)])[0, 1] for v in (0.0, 1.0, 2.0)]
    assert y[1] - y[0] == pytest.approx(y[2] - y[1])  # linear inside +-2 V
    # Figure 8's: the supply too close to the linear part's edge, whose tick gives way to it (unlabelled)
    symlog_axis(ax, 5.0, 28.6, mark=12.0)
    assert list(ax.yaxis.get_major_locator()()) == [-12.0, 0.0, 12.0]
    assert list(ax.yaxis.get_minor_locator()()) == [-5.0, 5.0]
    symlog_axis(ax, 5.0, 9.0, mark=12.0)  # the supply off the axis: no tick for it
    assert list(ax.yaxis.get_major_locator()()) == [-5.0, 0.0, 5.0]
    for linear in (0.5, 1.0, 2.0, 5.0, 10.0):
        for top in (15.0, 40.0, 400.0, 4000.0):
            symlog_axis(ax, linear, top, mark=12.0)
            major = list(ax.yaxis.get_major_locator()())
            at = sorted(to.transform([(0, v)])[0, 1] for v in major)
            assert min(np.diff(at)) >= LABEL_GAP - 1e-9, (linear, top, major)  # no two labels touch
            assert (12.0 in major) == (linear < 12.0 <= top), (linear, top, major)  # the supply labelled
            assert linear in major or linear in list(ax.yaxis.get_minor_locator()()), (linear, top)
    plt.close(fig)


def test_a_zoom_is_as_wide_with_neso_as_without_so_that_the_two_figures_compare():
    from replication.reporting import pathplots

    class ByNeso(Paths):
        def __call__(self, c, v, neso):
            r = super().__call__(c, v, neso)
            r.signals["y"] = r.signals["y"] * (10.0 if not neso else 1.0)  # ten times farther without NESO
            return r

    runs = ByNeso({c: (lambda t: 0 * t + 0.002) for c in STRATEGIES}, samples=100001)
    widths = {n: pathplots.zoom_half_width(runs, 1.0, n, 0.5) for n in (False, True)}
    assert widths[False] == widths[True] == nice_up(pathplots.ZOOM_FILL * 0.02)
    assert pathplots.zoom_half_width(runs, 1.0, True, 0.5, tight=True) < widths[True]  # its own figure's robots
