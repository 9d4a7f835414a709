"""Study summaries compute what their captions say (on synthetic study tables where the answer is known)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from replication.analysis.studies.mismatch import IF, MF, _worst, ratios


def _runs(rows):
    return pd.DataFrame(
        [
            {"controller": c, "trajectory": p, "neso": n, MF: m, IF: i, "status": st, "RMS_xy": v}
            for c, p, n, m, i, st, v in rows
        ]
    )


def test_mismatch_ratios_are_matched_by_path_and_neso_not_max_over_max():
    # nominal: circle 1 m, square 10 m; mismatched: circle 5 m (5x), square 20 m (2x).  The largest over
    # the largest (20/10 = 2x) would hide the circle's 5x.
    df = _runs(
        [
            ("proposed", "circle", False, 1.0, 1.0, "ok", 1.0),
            ("proposed", "square", False, 1.0, 1.0, "ok", 10.0),
            ("proposed", "circle", False, 1.2, 1.0, "ok", 5.0),
            ("proposed", "square", False, 1.2, 1.0, "ok", 20.0),
            ("proposed", "circle", True, 1.0, 1.0, "ok", 1.0),
            ("proposed", "circle", True, 1.2, 1.0, "failed", np.nan),
        ]
    )
    R = ratios(df)
    mism = R[R[MF] != 1.0].set_index("trajectory").ratio
    assert mism.to_dict() == {"circle": 5.0, "square": 2.0}, mism
    mismatched = df[(df[MF] != 1.0) | (df[IF] != 1.0)]
    assert _worst(R, mismatched, "proposed", False).endswith("5x (circle, m 1.2, I 1)"), _worst(
        R, mismatched, "proposed", False
    )
    assert "n/a (all 1 mismatched runs diverged)" in _worst(R, mismatched, "proposed", True)


def test_a_run_that_left_the_path_is_marked_not_drawn_as_data():
    """excursion/left_path on signals where the answer is known: a circle of radius 2.5 m, one run whose
    error peaks at 3 m and comes back (left the path), one whose error stays at 2 m (did not), one that
    failed (not 'left': it has no excursion).  The disturbance study then draws the first in the strip."""
    from replication.analysis.studies.common import excursion, left_path
    from replication.analysis.studies.disturbance import summarize

    t = np.linspace(0.0, 10.0, 1001)
    ref = {"x_ref": 2.5 * np.sin(t), "y_ref": 3.5 - 2.5 * np.cos(t), "v": np.ones_like(t)}
    bump = np.exp(-((t - 5.0) ** 2))
    out = excursion({**ref, "e_x": 3.0 * bump, "e_y": 0 * t})
    assert abs(out["path_R"] - 2.5) < 1e-3 and abs(out["e_max"] - 3.0) < 1e-9 and out["e_end"] < 1e-9, out
    stay = excursion({**ref, "e_x": 2.0 * bump, "e_y": 0 * t})
    rows = []
    for c, ex in (("group2", out), ("group1", stay)):
        rows.append({"strategy": c, "status": "ok", "RMS_xy": 1.0, "u_peak": 9.0, **ex})
    rows.append({"strategy": "proposed", "status": "failed", "RMS_xy": np.nan})
    df = pd.DataFrame(rows)
    assert left_path(df).tolist() == [True, False, False], df
    study = df.assign(
        **{"disturbance.mean": 5.0, "disturbance.t1": 0.4, "disturbance.entry": "force", "neso": False},
        neso_on=False,
        trajectory_name="circle",
        speed=1.0,
        h=1e-3,
        entry="force",
        window_length=0.2,
    )
    caption = summarize(study).caption
    assert "Left the path (largest position error above R = 2.5 m" in caption, caption
    assert "Group 2 force mean 5 NESO off, window from 0.4 T: largest error 3 m" in caption, caption
    assert "back within 0.1 m at the end in 1 of 1" in caption, caption
    assert "force 5 NESO off: lost/1/n/a" in caption, caption
