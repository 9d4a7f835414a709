"""Monte Carlo over the disturbance seed: does the ranking of Tables 3-8 survive the noise?"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ...paper import STRATEGIES
from ...style import LINES, top_legend
from .common import StudySummary, panels


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    rows = []
    for (traj, speed, neso), g in ok.groupby(["trajectory_name", "speed", "neso_on"]):
        for m in ("RMS_xy", "RMS_theta"):
            piv = g.pivot_table(index="seed", columns="strategy", values=m)
            winners = piv.idxmin(axis=1)
            stats = {c: (piv[c].mean(), 1.96 * piv[c].std(ddof=1) / math.sqrt(len(piv))) for c in STRATEGIES}
            rows.append(
                {
                    "trajectory": traj,
                    "speed": speed,
                    "neso": neso,
                    "metric": m,
                    "seeds": len(piv),
                    **{f"{c}_mean": stats[c][0] for c in STRATEGIES},
                    **{f"{c}_ci95": stats[c][1] for c in STRATEGIES},
                    "proposed_wins_share": float((winners == "proposed").mean()),
                    "best_by_mean": min(STRATEGIES, key=lambda c: stats[c][0]),
                }
            )
    S = pd.DataFrame(rows)
    spread = ok.groupby(["trajectory_name", "speed", "neso_on", "strategy"])[["RMS_xy", "RMS_theta"]].std(ddof=1)
    fig, ax = panels(3, height=2.5)
    for a, traj in zip(ax, ("circle", "eight", "square")):
        d = S[(S.trajectory == traj) & (S.metric == "RMS_xy")]
        for neso, mk in ((False, "o"), (True, "s")):
            dn = d[d.neso == neso].sort_values("speed")
            means = dn[[f"{c}_mean" for c in STRATEGIES]].to_numpy()
            srt = np.sort(means, axis=1)
            x = np.arange(len(dn)) + (0.12 if neso else -0.12)
            a.plot(
                x,
                srt[:, 1] - srt[:, 0],
                ls="",
                marker=mk,
                ms=4,
                color="black",
                label=f"gap between the two best, NESO {'on' if neso else 'off'}",
            )
            for c in STRATEGIES:
                sd = [2 * spread.loc[(traj, v, neso, c), "RMS_xy"] for v in dn.speed]
                a.plot(
                    x,
                    np.maximum(sd, 1e-12),
                    ls="",
                    marker=mk,
                    ms=3,
                    mfc="none",
                    color=LINES[c][1],
                    label=f"{LINES[c][0].split(' (')[0]}: 2 sd over seeds" if not neso else None,
                )
        a.set_yscale("log")
        a.set_xticks(range(3), [f"{v:g}" for v in sorted(d.speed.unique())])
        a.set_xlabel("speed [m/s]")
        a.set_title(f"{traj}: RMS$_{{xy}}$, 30 seeds per cell")
    ax[0].set_ylabel("[m] (log)")
    top_legend(fig, list(ax), ncol=3)
    fig.suptitle(
        "filled: the gap the ranking rests on; hollow: the seed spread (circles NESO off, squares NESO on)",
        fontsize=7,
        y=-0.02,
        va="top",
    )
    seeds = int(S.seeds.min()) if len(S) else 0
    stable = int((S.proposed_wins_share.isin([0.0, 1.0])).sum())
    best = int((S.best_by_mean == "proposed").sum())
    ci = max(float(S[[f"{c}_ci95" for c in STRATEGIES]].max().max()), 0.0) if len(S) else float("nan")
    text = (
        f"{seeds} seeds per cell, {len(ok)} runs ({int((df.status == 'failed').sum())} failed). The proposed "
        f"strategy has the lowest mean in {best}/{len(S)} cell-metrics; in {stable}/{len(S)} the winner is the same "
        f"for every seed; the largest 95 % half-interval is {ci:.2e} (m or rad). The ranking of Tables 3-8 "
        f"{'survives' if stable == len(S) else 'does not fully survive'} the disturbance noise."
    )
    return StudySummary(fig, text, S)
