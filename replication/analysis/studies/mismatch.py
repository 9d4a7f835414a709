"""Model mismatch (beyond the paper): mass and inertia off by +-20 %."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.patches import Rectangle

from ...paper import STRATEGIES
from ...style import LINES
from .common import StudySummary, axis_label, of_each, panels


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    mf, If = "mismatch.m_factor", "mismatch.I_factor"
    fig, ax = panels(3, height=2.5)
    ms, Is = sorted(df[mf].unique()), sorted(df[If].unique())
    nom = ok[(ok[mf] == 1.0) & (ok[If] == 1.0)].groupby("strategy").RMS_xy.mean()
    for a, c in zip(ax, STRATEGIES):
        grid = np.full((len(Is), len(ms)), np.nan)
        nfail = np.zeros_like(grid, dtype=int)
        ntot = np.zeros_like(nfail)
        for i, I in enumerate(Is):
            for j, m in enumerate(ms):
                cell = df[(df[mf] == m) & (df[If] == I) & (df.controller == c)]
                good = cell[cell.status == "ok"]
                ntot[i, j], nfail[i, j] = len(cell), int((cell.status == "failed").sum())
                if len(good):
                    grid[i, j] = good.RMS_xy.mean() / nom[c]
        im = a.imshow(np.log10(grid), origin="lower", cmap="magma_r", vmin=-0.5, vmax=2.0)
        for i in range(len(Is)):
            for j in range(len(ms)):
                txt = f"{grid[i, j]:.2g}x" if np.isfinite(grid[i, j]) else ""
                if nfail[i, j]:
                    a.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="///", ec="0.4", lw=0))
                    txt += f"\n{nfail[i, j]}/{ntot[i, j]} failed"
                a.text(
                    j,
                    i,
                    txt,
                    ha="center",
                    va="center",
                    fontsize=5.5,
                    color="white" if np.isfinite(grid[i, j]) and np.log10(grid[i, j]) > 1.2 else "black",
                )
        a.set_xticks(range(len(ms)), [f"{m:g}" for m in ms])
        a.set_yticks(range(len(Is)), [f"{i:g}" for i in Is])
        a.set_xlabel(axis_label(mf, df))
        a.set_ylabel(axis_label(If, df))
        a.set_title(f"{LINES[c][0]}")
        a.grid(False)
    fig.colorbar(im, ax=ax, shrink=0.8, label="log10 (RMS$_{xy}$ / nominal)")
    fig.suptitle(
        "mean over circle and square, NESO off and on, finished runs; hatched: runs that diverged (count shown)",
        fontsize=7,
    )
    nominal = ok[(ok["mismatch.m_factor"] == 1.0) & (ok["mismatch.I_factor"] == 1.0)]
    fails = df[df.status == "failed"].groupby(["mismatch.m_factor", "mismatch.I_factor"]).size()
    worst = ok.groupby(["strategy", "neso"]).apply(
        lambda g: g.RMS_xy.max() / nominal[(nominal.strategy == g.name[0]) & (nominal.neso == g.name[1])].RMS_xy.max(),
        include_groups=False,
    )
    factors = ["mismatch.m_factor", "mismatch.I_factor"]
    per_combo = df.groupby(factors).size()
    mismatched = df[(df[factors[0]] != 1.0) | (df[factors[1]] != 1.0)]
    n_combos = mismatched.groupby(factors).ngroups
    per_strategy = mismatched.groupby("controller").size()
    text = (
        f"Failed (diverged) jobs by (m_factor, I_factor), {of_each(per_combo)}: "
        + (", ".join(f"({m:g}, {i:g}): {k}" for (m, i), k in fails.items()) or "none")
        + f". Failed runs per strategy over the {n_combos} mismatched combinations ({of_each(per_strategy, 'runs')}): "
        + ", ".join(f"{c} {int(((df.status == 'failed') & (df.controller == c)).sum())}" for c in STRATEGIES)
        + ". A factor < 1 (the robot lighter than the model) leaves part of the electrical pole uncancelled with "
        "the wrong sign (plant.py). Among the runs that finish, the worst RMS_xy relative to the nominal model: "
        + "; ".join(f"{c} NESO {'on' if n else 'off'} {v:.2f}x" for (c, n), v in worst.items())
        + "."
    )
    return StudySummary(fig, text)
