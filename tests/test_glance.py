"""The at-a-glance figures (REPORT's Figures A-C, reporting/verdict.py) carry what their captions say, on
synthetic tables whose answer is known: "within 20 %" is 0.8-1.2 of the paper's value, counted the same way
by the figure and by the readings' summary; the ratio axis is sized on the default reading with the band and
1 inside; a best-fit cell off the axis is drawn on its edge; the scorecard groups by status, sorts by share
and prints the whole claim texts.  And what a reader of the saved picture sees: no text over the data, over
another text or outside its column; the sensitivity map names the claims it leaves out."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from replication.analysis.band import SEED_COLS  # noqa: E402
from replication.analysis.readings import CELLS, WITHIN_20, summary, within_20  # noqa: E402
from replication.analysis.scorecard import STATUSES  # noqa: E402
from replication.paper import METRICS, PATHS, STRATEGIES, cells  # noqa: E402
from replication.reporting import verdict, verdict_cells  # noqa: E402


def test_within_20_percent_is_0_8_to_1_2_of_the_papers_value():
    assert WITHIN_20 == (0.8, 1.2)
    r = np.array([0.79, 0.8, 0.81, 0.83, 1.0, 1.2, 1.21, np.nan])
    assert within_20(r).tolist() == [False, True, True, True, True, True, False, False]


def test_the_readings_summary_counts_within_20_percent_as_the_figure_does():
    """0.81 of the paper's value is within 20 % (|ln 0.81| = 0.21 > ln 1.2: a count on |log| misses it)."""
    ratios = np.full(len(CELLS), 1.5)
    ratios[:3] = [0.81, 1.19, 0.5]
    out = summary(np.zeros(36), np.zeros(36), np.log(ratios))
    assert out["within_20pct"] == pytest.approx(2 / len(CELLS))
    assert out["med_log"] == pytest.approx(math.log(1.5))  # medians of magnitudes, as before


def _tables(ratio) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(ours, paper): the paper 1.0 everywhere, ours ratio(path, strategy, speed, neso, metric)."""
    rows_o, rows_p = [], []
    for p, s, v, n in cells():
        key = dict(trajectory=p, strategy=s, speed=v, neso=n)
        rows_o.append(key | {m: ratio(p, s, v, n, m) for m in METRICS})
        rows_p.append(key | dict.fromkeys(METRICS, 1.0))
    return pd.DataFrame(rows_o), pd.DataFrame(rows_p)


def test_cell_summary_gives_each_panels_median_and_counts():
    # circle: every cell at 0.7 (below, outside 20 %); the others at 0.9 except the proposed law at 1.1
    F, P = _tables(lambda p, s, v, n, m: 0.7 if p == PATHS[0] else (1.1 if s == "proposed" else 0.9))
    summ = verdict_cells.cell_summary(F, P)
    k = summ[(PATHS[0], METRICS[0])]
    assert k == {"n": 18, "median": pytest.approx(0.7), "below": 18, "within": 0}
    k = summ[(PATHS[1], METRICS[1])]
    assert k["below"] == 12 and k["within"] == 18 and k["median"] == pytest.approx(0.9)
    assert summ["all"]["n"] == 108 and summ["all"]["below"] == 36 + 48 and summ["all"]["within"] == 72


def test_the_ratio_axis_holds_the_default_cells_the_band_and_one():
    lo, hi = verdict_cells.ratio_range([0.9, 0.95, 1.05])
    assert lo < WITHIN_20[0] and hi > WITHIN_20[1]
    lo, hi = verdict_cells.ratio_range([0.3, 2.5])
    assert lo < 0.3 < 2.5 < hi and hi / 2.5 == pytest.approx(verdict_cells.MARGIN)


def _errors(F: pd.DataFrame, rel: float = 0.01) -> pd.DataFrame:
    """Error rows of table F (errors.py's columns): each value with a step error of ``rel`` and no seed spread."""
    key = ["trajectory", "strategy", "speed", "neso"]
    long = F.melt(id_vars=key, var_name="feature", value_name="value")
    return long.assign(ref=long.value, step_err=rel * long.value, record_dt=0.01, **{c: long.value for c in SEED_COLS})


def test_figure_a_sizes_on_the_default_and_puts_an_off_scale_best_fit_cell_on_the_edge():
    F, P = _tables(lambda p, s, v, n, m: 0.9)
    B, _ = _tables(lambda p, s, v, n, m: 10.0 if (s, n) == (STRATEGIES[0], False) else 0.9)
    with plt.rc_context(verdict.style.STYLE):
        fig = verdict_cells.cells_figure(F, B, P, _errors(F))
    ax = fig.axes[0]
    lo, hi = ax.get_ylim()
    assert lo < 0.8 and 1.2 < hi < 2.0  # sized on the default reading, not on the best fit's 10x
    edge = [line for line in ax.get_lines() if line.get_marker() == "^" and len(line.get_xdata())]
    assert len(edge) == 3 and all(line.get_ydata()[0] == 1.0 for line in edge)  # one per speed, on the top edge
    texts = " ".join(t.get_text() for t in ax.texts)
    assert "below the paper 18/18" in texts and "best fit off the scale: 3, up to 10.00" in texts, texts
    plt.close(fig)


def _scorecard() -> pd.DataFrame:
    long = "The proposed strategy keeps the lowest RMS in every case at all three speeds and on all three paths"
    rows = [
        ("C1", long, STATUSES[2], "fails", 10, 100),
        ("C2", "Claim two holds", STATUSES[0], "holds", 100, 100),
        ("C3", "Claim three", STATUSES[2], "holds", 90, 100),
        ("T1", "A theory claim", STATUSES[1], "fails", 0, 1),
    ]
    return pd.DataFrame(
        [
            dict(id=i, claim=c, status=st, default=d, readings_holds=h, readings_judged=j, readings_searched=j)
            | dict(paper="-", paper_clean="-", digital="tie")
            for i, c, st, d, h, j in rows
        ]
    )


def test_figure_b_groups_by_status_sorts_by_share_and_keeps_whole_claims():
    S = _scorecard()
    assert list(verdict._status_order(S).id) == ["C2", "T1", "C3", "C1"]
    with plt.rc_context(verdict.style.STYLE):
        fig = verdict.claims_figure(S)
    texts = [t.get_text() for t in fig.axes[0].texts]
    joined = " ".join(t.replace("\n", " ") for t in texts)
    assert "C1  " + S.claim[0] in joined and not any(t.rstrip().endswith("...") for t in texts)
    assert f"{STATUSES[2]}: 2 of 4" in texts and f"{STATUSES[0]}: 1 of 4" in texts
    assert "90/100" in texts and "10/100" in texts
    plt.close(fig)


# ---- layout: what a reader of the saved PNG sees (text off the data, nothing outside the picture) ----------


def _boxes(fig, artists):
    """Window extents of ``artists`` after a full draw (constrained layout runs in the draw)."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    return [a.get_window_extent(r) for a in artists]


def _apart(boxes) -> list[tuple[int, int]]:
    """The index pairs of boxes that overlap."""
    return [(i, j) for i in range(len(boxes)) for j in range(i) if boxes[i].overlaps(boxes[j])]


def test_figure_a_counts_sit_above_each_panel_clear_of_the_data_and_of_each_other():
    """A default cell at 0.41x (Group 2, right angle, top speed) stays on the axis; the panels' counts are
    drawn outside every data area, none over another or over a title; the crosses lie above the triangles;
    the panels share the width instead of leaving gaps."""
    low = (PATHS[2], STRATEGIES[0], max(s for p, _, s, _ in cells() if p == PATHS[2]))
    F, P = _tables(lambda p, s, v, n, m: 0.41 if (p, s, v) == low else 0.9 if s == STRATEGIES[0] else 1.1)
    P.loc[P.strategy == STRATEGIES[-1], METRICS] = 0.5  # the paper's lowest is not ours: a cross on every cell
    B, _ = _tables(lambda p, s, v, n, m: 10.0 if s == STRATEGIES[1] else 0.9)  # off the scale: triangles
    with plt.rc_context(verdict.style.STYLE):
        fig = verdict_cells.cells_figure(F, B, P, _errors(F))
        panels = list(fig.axes)
        notes = [t for a in panels for t in a.texts]
        titles = [a.title for a in panels]
        boxes = _boxes(fig, [*notes, *titles, *panels])
    lo, hi = panels[0].get_ylim()
    assert lo < 0.41 < hi
    k = len(notes) + len(titles)
    texts, areas = boxes[:k], boxes[k:]
    assert len(notes) == len(panels) and not _apart(texts), _apart(texts)
    assert not any(t.overlaps(a) for t in texts for a in areas)
    assert all(a.width > 0.25 * fig.bbox.width for a in areas)  # three panels a row, no wide gaps
    for a in panels:
        z = {line.get_marker(): line.get_zorder() for line in a.get_lines() if len(line.get_xdata())}
        assert z["x"] > z["^"], z
    plt.close(fig)


def test_figure_b_keeps_every_status_inside_its_column():
    S = _scorecard().assign(status=[STATUSES[3], STATUSES[0], STATUSES[3], STATUSES[1]])
    with plt.rc_context(verdict.style.STYLE):
        fig = verdict.claims_figure(S)
    ax = fig.axes[0]
    status = [t for t in ax.texts if t.get_text().replace("\n", " ") in STATUSES]
    others = [t for t in ax.texts if t not in status]
    boxes = _boxes(fig, [*status, *others])
    claim_x = ax.transData.transform((verdict.WIDTHS["status"], 0))[0]
    assert len(status) == len(S)
    assert all(b.x1 < claim_x for b in boxes[: len(status)])
    assert not any(b.overlaps(o) for b in boxes[: len(status)] for o in boxes[len(status) :])
    plt.close(fig)


def test_figure_c_row_labels_break_outside_brackets():
    text = "D-RMS: RMS position error as RMS(x_ref - x) + RMS(y_ref - y) over [0.4, 0.6) of the run"
    for width in (20, 30, 46, 58):
        lines = verdict._row_label(text, width).split("\n")
        assert " ".join(lines) == text
        for group in ("RMS(x_ref - x)", "RMS(y_ref - y)", "[0.4, 0.6)"):
            assert any(group in line for line in lines), (width, lines)


def test_figure_c_names_the_claims_it_does_not_re_evaluate_and_what_judges_them():
    from replication.analysis.claims import CLAIMS, LEDGER, STUDY_CLAIMS, THEORY_CLAIMS

    S = pd.DataFrame(
        [dict(id=c.id, status=STATUSES[0], readings_holds=1, readings_judged=1) for c in LEDGER],
    )
    ids = [c.id for c in CLAIMS]
    V = pd.DataFrame(
        [
            dict(deviation=d, choice=ch, claim=c, verdict="holds")
            for d, ch in (("-", "defaults"), ("D-X", "x"))
            for c in ids
        ]
    )
    note = verdict.left_out(ids, S)
    theory, study = [c.id for c in THEORY_CLAIMS], STUDY_CLAIMS[0]
    assert f"{', '.join(theory)} (judged by the theory checks" in note
    assert f"{study.id} (judged by the {study.judged_by} study" in note
    assert not any(f" {c} " in f" {note.replace(',', ' ')} " for c in ids)
    assert verdict.left_out([c.id for c in LEDGER], S) == ""
    with plt.rc_context(verdict.style.STYLE):
        fig = verdict.sensitivity_figure(V, S)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ids
    below = fig._supxlabel
    assert below.get_text().replace("\n", " ") == note
    box, grid = _boxes(fig, [below, ax])
    assert not box.overlaps(grid) and fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1
    plt.close(fig)
