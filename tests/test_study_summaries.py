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
