"""Integration step: RMS against h; unstable steps as failed jobs."""

from __future__ import annotations

import pandas as pd

from .common import StudySummary, by_param


def summarize(df: pd.DataFrame) -> StudySummary:
    fig = by_param(df, "sim.step", logx=True, fixed="top speed, NESO on")
    failed = df[df.status == "failed"]
    text = (
        f"{len(failed)} of {len(df)} jobs failed (listed with their reason in the table); "
        + (
            "; ".join(
                f"{r['controller'] if 'controller' in r else '?'} {r.get('trajectory', '')} at h = {r['sim.step']:g}"
                for _, r in failed.iterrows()
            )
            or "none"
        )
        + "."
    )
    return StudySummary(fig, text)
