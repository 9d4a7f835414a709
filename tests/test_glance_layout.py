"""The sample-rate figure (reporting/deployment.py) and the readings figure (reporting/readings_plot.py) as a
reader of the saved picture sees them, on synthetic result tables: the legend and every label inside the
saved box, each panel's RMS axis holding its own curves, every strategy's lost runs in a row of their own,
the caption's counts those of the files; no header over a title, no tick label over another."""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from replication.analysis.readings import NAMES  # noqa: E402
from replication.reporting import deployment, readings_plot  # noqa: E402
from replication.style import LOST, STYLE, WIDTH  # noqa: E402

WHO = ["group2", "group1", "proposed", "proposed_dt", "proposed_sp"]
PATHS = {"circle": (0.5, 1.0), "square": (0.3, 0.01)}  # speed, RMS scale: two decades apart
RATES = (100, 1000, 10000)


def _rates() -> pd.DataFrame:
    """Every strategy diverges at 100 Hz; This Paper leaves the square at 1 kHz; the rest finish."""
    rows = []
    for (p, (v, scale)), (k, c), r in itertools.product(PATHS.items(), enumerate(WHO), RATES):
        status, lost, rms = ("diverged", True, np.nan) if r == RATES[0] else ("ok", False, scale * (1 + k / 10))
        if (p, c, r) == ("square", "proposed", RATES[1]):
            lost, rms = True, 5.0
        rows.append(dict(controller=c, sensing="qbot2", trajectory=p, speed=v, rate=r, status=status, lost=lost))
        rows[-1] |= dict(RMS_xy=rms, t_zeta=np.nan, T2=np.nan, t_S=np.nan, T3=np.nan)
    rows.append(rows[-1] | dict(sensing="exact", controller="proposed_dt"))
    return pd.DataFrame(rows)


def _cells() -> pd.DataFrame:
    return pd.DataFrame(
        [dict(strategy="continuous", trajectory=p, speed=v, neso=True, RMS_xy=0.9 * s) for p, (v, s) in PATHS.items()]
        + [dict(strategy="proposed_dt", trajectory=p, speed=v, neso=True, RMS_xy=s) for p, (v, s) in PATHS.items()]
    )


def _extents(fig, artists):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    return [a.get_window_extent(r) for a in artists]


def test_each_panel_holds_its_own_curves_and_each_strategy_its_own_strip_row():
    D = _rates()
    with plt.rc_context(STYLE):
        fig = deployment.rates_figure(D, _cells())
    panels = [a for a in fig.axes if a.get_xlabel()]
    strips = [a for a in fig.axes if a not in panels]
    assert len(panels) == len(PATHS) == len(strips)
    for a, (p, _) in zip(panels, PATHS.items()):
        ok = D[(D.trajectory == p) & (D.sensing == "qbot2") & ~D.lost]
        lo, hi = a.get_ylim()
        assert lo < ok.RMS_xy.min() and ok.RMS_xy.max() < hi, (p, lo, hi)
    assert panels[0].get_ylim()[0] > panels[1].get_ylim()[1]  # not shared: the square's curves are not squeezed
    for s in strips:
        at_100 = [
            (line.get_color(), y)
            for line in s.get_lines()
            for x, y in zip(line.get_xdata(), line.get_ydata())
            if np.isclose(x, RATES[0] / deployment.KHZ)
        ]
        assert len(at_100) == len(WHO) and len({y for _, y in at_100}) == len(WHO)  # one row each, none hidden
    lost = [line for line in strips[1].get_lines() if line.get_marker() == LOST["marker"] and len(line.get_xdata())]
    assert [list(line.get_xdata()) for line in lost] == [[RATES[1] / deployment.KHZ]]
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("discrete-time" in t for t in legend) and any("target" in t for t in legend), legend
    plt.close(fig)


def test_the_saved_picture_holds_the_legend_and_the_labels(tmp_path, monkeypatch):
    """main saves with STYLE's tight box, so the legend above the panels and the x labels below them are in
    the PNG (without it the legend was cut off and the x label clipped)."""
    (tmp_path / "results" / "deployed").mkdir(parents=True)
    _rates().to_csv(tmp_path / deployment.RATES, index=False)
    _cells().to_csv(tmp_path / deployment.ROOT / "cells.csv", index=False)
    monkeypatch.chdir(tmp_path)
    seen = {}

    def save(fig, stem):
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        seen["bbox"] = matplotlib.rcParams["savefig.bbox"]
        box = fig.get_tightbbox(r).transformed(fig.dpi_scale_trans)  # what savefig keeps [px]
        inside = [fig.legends[0], *(a.xaxis.label for a in fig.axes if a.get_xlabel())]
        seen["inside"] = all(
            box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1
            for e in (a.get_window_extent(r) for a in inside)
        )
        seen["width"] = box.width / fig.dpi

    monkeypatch.setattr("replication.outputs.save_figure", save)
    assert deployment.main([]) == 0
    assert seen["bbox"] == "tight" and seen["inside"] and seen["width"] <= WIDTH + 0.3, seen


def test_the_caption_counts_what_the_files_hold(tmp_path, monkeypatch):
    (tmp_path / "results" / "deployed").mkdir(parents=True)
    D = _rates()
    D.to_csv(tmp_path / deployment.RATES, index=False)
    _cells().to_csv(tmp_path / deployment.ROOT / "cells.csv", index=False)
    monkeypatch.chdir(tmp_path)
    text = deployment.rates_caption()
    q = D[D.sensing == "qbot2"]
    assert f"{len(RATES)} rates from {max(RATES)} Hz down to {min(RATES)} Hz" in text
    assert f"a cross where a run diverged ({len(WHO) * len(PATHS)} of the {len(q)} runs)" in text
    assert "a pentagon where it finished off the path (1)" in text
    assert f"The {len(D) - len(q)} runs with exact sensing" in text
    assert "proposed_dt: This Paper, discrete-time" in text and "circle 0.5 m/s, square 0.3 m/s" in text
    assert "figures/deployed_rates.png" in deployment.rates_block()


def _readings() -> pd.DataFrame:
    """The full factorial of the factors, with made-up responses and a diverged run in every eighth reading."""
    X = pd.DataFrame(list(itertools.product((0, 1), repeat=len(NAMES))), columns=NAMES)
    rng = np.random.default_rng(0)
    return X.assign(
        changes=X.sum(axis=1),
        agree=rng.integers(0, 37, len(X)),
        best=rng.integers(0, 37, len(X)),
        diverged=(np.arange(len(X)) % 8 == 0).astype(int),
    )


def test_readings_header_stays_under_its_title_and_the_factor_numbers_apart():
    with plt.rc_context(STYLE):
        fig = readings_plot.draw(_readings())
    bars = [a for a in fig.axes if a.get_xlabel().startswith("main effect")]
    maps = [a for a in fig.axes if a.get_xlabel().startswith("factor")]
    assert len(bars) == len(maps) == 2
    for a in bars:
        (head,) = [t for t in a.texts if t.get_text().startswith("diverged")]
        h, title = _extents(fig, [head, a.title])
        assert not h.overlaps(title) and h.y1 <= title.y0 and fig.bbox.contains(h.x1, h.y1)
    for a in maps:
        ticks = _extents(fig, a.get_xticklabels())
        assert len(ticks) == len(NAMES)
        assert not [(i, j) for i in range(len(ticks)) for j in range(i) if ticks[i].overlaps(ticks[j])]
    plt.close(fig)
