"""Disturbance amplitude, window and entry level."""

from __future__ import annotations

import pandas as pd

from ...paper import STRATEGIES
from ...style import LINES, top_legend
from .common import METRIC_LABEL, StudySummary, mark_failed, panels


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[(df.status == "ok") & (df["disturbance.t1"] == 0.4)]
    fig, ax = panels(2)
    for a, entry in zip(ax, ("lumped", "force")):
        for neso, ls in ((False, ":"), (True, "-")):
            for c in STRATEGIES:
                d = ok[(ok["disturbance.entry"] == entry) & (ok.neso == neso) & (ok.strategy == c)].sort_values(
                    "disturbance.mean"
                )
                x = d["disturbance.mean"].replace(0.0, 0.5)
                a.plot(
                    x,
                    d.RMS_xy,
                    color=LINES[c][1],
                    ls=ls,
                    marker="o",
                    ms=3,
                    label=f"{LINES[c][0].split(' (')[0]}, NESO {'on' if neso else 'off'}",
                )
                bad = df[
                    (df.status == "failed")
                    & (df["disturbance.t1"] == 0.4)
                    & (df["disturbance.entry"] == entry)
                    & (df.neso == neso)
                    & (df.strategy == c)
                ]["disturbance.mean"].replace(0.0, 0.5)
                label_failed = f"{LINES[c][0].split(' (')[0]}, NESO {'on' if neso else 'off'}: diverged"
                mark_failed(
                    a, bad, LINES[c][1], label_failed, row=STRATEGIES.index(c) + len(STRATEGIES) * neso, spacing=0.04
                )
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xticks([0.5, 5, 50, 500], ["0", "5", "50", "500"])
        a.set_xlabel("disturbance mean (as drawn, in the units of the entry)")
        a.set_ylabel(METRIC_LABEL["RMS_xy"])
        a.set_title(f"entry = {entry}, window [0.4, 0.6]")
    top_legend(fig, list(ax), ncol=4, fontsize=6)
    fig.suptitle("fixed: top speed; crosses on the top edge: diverged runs", fontsize=7, y=-0.02, va="top")
    okall = df[df.status == "ok"]
    g = okall.groupby(["disturbance.entry", "disturbance.mean", "neso", "strategy"]).RMS_xy.mean().unstack()
    fails = df[df.status == "failed"].groupby(["disturbance.entry", "disturbance.mean"]).size()
    text = (
        "Mean RMS_xy over the three windows: "
        + "; ".join(
            f"{e} {m:g} NESO {'on' if n else 'off'}: "
            + "/".join(f"{g.loc[(e, m, n)].get(c, float('nan')):.3g}" for c in STRATEGIES)
            for (e, m, n) in g.index
            if m in (5.0, 500.0)
        )
        + f" ({'/'.join(STRATEGIES)}). Failed (diverged) jobs: "
        + (", ".join(f"{e} mean {m:g}: {k}" for (e, m), k in fails.items()) or "none")
        + "."
    )
    return StudySummary(fig, text)
