"""Monte Carlo over the disturbance seed: does the ranking of Tables 3-8 survive the noise?  The study sweeps
the paper's three strategies by name (conf/study/montecarlo.yaml; tests/test_study_summaries.py holds the
list to paper.STRATEGIES): it is the default reading's seed band (analysis/errors.py), which a controller
added to conf/ must not enter.  Its cells and seeds are counted from the table, never typed."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ...style import INK, MUTED, NESO_MARKER, colour, name, ordered, top_legend
from .common import StudySummary, fixed_text, strategies
from .plotting import failure_strip, grid

METRICS = {"RMS_xy": ("RMS$_{xy}$", "m"), "RMS_theta": (r"RMS$_\theta$", "rad")}
OFFSET = 0.14  # horizontal offset of the NESO-on points from the NESO-off ones (speed index units)


def cell_stats(ok: pd.DataFrame) -> pd.DataFrame:
    """Per cell (path, speed, NESO) and metric: each strategy's mean, 95 % half-interval and 2 sd over the
    seeds, the share of seeds the proposed law wins, the two lowest means and their gap."""
    rows = []
    present = ordered(ok.strategy.unique())
    for (traj, speed, neso), g in ok.groupby(["trajectory_name", "speed", "neso_on"]):
        for m in METRICS:
            piv = g.pivot_table(index="seed", columns="strategy", values=m)
            winners = piv.idxmin(axis=1)
            stats = {c: (piv[c].mean(), 1.96 * piv[c].std(ddof=1) / math.sqrt(len(piv))) for c in present}
            ranked = sorted(present, key=lambda c: stats[c][0])
            rows.append(
                {
                    "trajectory": traj,
                    "speed": speed,
                    "neso": neso,
                    "metric": m,
                    "seeds": len(piv),
                    **{f"{c}_mean": stats[c][0] for c in present},
                    **{f"{c}_ci95": stats[c][1] for c in present},
                    **{f"{c}_2sd": 2 * piv[c].std(ddof=1) for c in present},
                    "proposed_wins_share": float((winners == "proposed").mean()),
                    "best_by_mean": ranked[0],
                    "second_by_mean": ranked[1],
                    "gap": stats[ranked[1]][0] - stats[ranked[0]][0],
                }
            )
    return pd.DataFrame(rows)


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    present = strategies(df)
    S = cell_stats(ok)
    trajs = sorted(S.trajectory.unique())
    fig, ax, strips = grid(len(METRICS), len(trajs), 5.2)
    for i, (m, (label, unit)) in enumerate(METRICS.items()):
        for j, traj in enumerate(trajs):
            a, d = ax[i, j], S[(S.trajectory == traj) & (S.metric == m)]
            speeds = sorted(d.speed.unique())
            for neso in (False, True):
                dn = d[d.neso == neso].sort_values("speed")
                x = np.array([speeds.index(v) for v in dn.speed]) + (OFFSET if neso else -OFFSET)
                for xi, r in zip(x, dn.itertuples()):  # the gap: left half the best's colour, right the second's
                    a.plot(
                        xi,
                        r.gap,
                        marker=NESO_MARKER[neso],
                        ms=6.5,
                        fillstyle="left",
                        color=colour(r.best_by_mean),
                        markerfacecoloralt=colour(r.second_by_mean),
                        mec=INK,
                        mew=0.6,
                        ls="",
                        label="_gap",
                    )
                for c in present:
                    a.plot(
                        x,
                        np.maximum(dn[f"{c}_2sd"], 1e-16),
                        ls="",
                        marker=NESO_MARKER[neso],
                        ms=2.6,
                        mew=0,
                        color=colour(c),
                        label=f"{name(c)}: 2 sd over the seeds",
                    )
            a.set_yscale("log")
            a.set_xticks(range(len(speeds)), [f"{v:g}" for v in speeds])
            a.set_xlim(-0.5, len(speeds) - 0.5)
            a.set_xlabel("speed [m/s]")
            a.set_ylabel(f"{label}: gap, 2 sd [{unit}]")
            bad = df[(df.status == "failed") & (df.trajectory_name == traj)] if "trajectory_name" in df else df.iloc[:0]
            failure_strip(strips[i, j], {c: list(bad[bad.strategy == c].speed_level) for c in present}, first=j == 0)
            strips[i, j].set_title(f"{traj}: {label}")
    a = ax[0, 0]
    a.plot(
        [],
        [],
        ls="",
        marker="o",
        ms=6.5,
        fillstyle="left",
        color=MUTED,
        markerfacecoloralt=INK,
        mec=INK,
        mew=0.6,
        label="gap between the two lowest means (left half: the lowest's colour; shape: NESO)",
    )
    for neso in (False, True):
        a.plot([], [], ls="", marker=NESO_MARKER[neso], ms=4, color=MUTED, label=f"NESO {'on' if neso else 'off'}")
    top_legend(fig, list(ax.flat), ncol=3)
    seeds = int(S.seeds.min()) if len(S) else 0
    stable = int((S.proposed_wins_share.isin([0.0, 1.0])).sum())
    best = int((S.best_by_mean == "proposed").sum())
    ci = float(S[[f"{c}_ci95" for c in present]].max().max())
    spread = {m: S[S.metric == m][[f"{c}_2sd" for c in present]].to_numpy() for m in METRICS}
    gaps = {m: S[S.metric == m].gap for m in METRICS}
    cells = ok.groupby(["trajectory_name", "strategy", "speed", "neso_on"]).ngroups
    text = (
        f"{seeds} seeds x {cells} cells, {len(ok)} runs ({int((df.status == 'failed').sum())} failed). The proposed "
        f"strategy has the lowest mean in {best}/{len(S)} cell-metrics; in {stable}/{len(S)} the winner is the same "
        f"for every seed; the largest 95 % half-interval is {ci:.2e} (m or rad). The ranking of Tables 3-8 "
        f"{'survives' if stable == len(S) else 'does not fully survive'} the disturbance noise."
    )
    detail = "; ".join(
        f"{m}: seed spread (2 sd) {spread[m].min():.1e} to {spread[m].max():.1e} {METRICS[m][1]}, gap between the two "
        f"best {gaps[m].min():.1e} to {gaps[m].max():.1e} {METRICS[m][1]}"
        for m in METRICS
    )
    all_spread = np.concatenate([v.ravel() for v in spread.values()])
    all_gaps = np.concatenate([g.to_numpy() for g in gaps.values()])

    def below(of_spread, of_gap) -> float:
        return float(np.log10(of_gap(all_gaps) / of_spread(all_spread)))

    caption = (
        f"Over {seeds} disturbance seeds for each of {cells} cells of Tables 3-8: the gap between the two lowest "
        "mean RMS values of a cell (large split markers: left half the best strategy's colour, right half the "
        "second's) against each strategy's spread over the seeds (2 sd, small markers in its colour), RMS_xy (top) "
        "and RMS_theta (bottom), one panel per path; circles NESO off, squares NESO on; failed "
        f"runs in the strip above each panel ({fixed_text(df)}). Finding: {text} {detail}: the largest seed spread "
        "lies "
        f"{below(np.max, np.min):.1f} decades below the smallest gap, the median one {below(np.median, np.median):.1f} "
        f"decades below the median gap, so under the {'/'.join(sorted(ok.entry.unique()))} reading the seed barely "
        "moves the RMS values and the study can show little beyond that"
    )
    return StudySummary(fig, caption, S)
