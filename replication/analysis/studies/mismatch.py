"""Model mismatch (beyond the paper): mass and inertia off by +-20 %."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import Normalize
from matplotlib.patches import Rectangle

from ...paper import STRATEGIES
from ...style import DIVERGING_WORDS, INK, MUTED, ON_DARK, WIDTH, diverging, log_ratio_range, name
from .common import StudySummary, fixed_text, of_each
from .plotting import axis_label

MF, IF = "mismatch.m_factor", "mismatch.I_factor"
DARK = 0.6  # |normalised log ratio| above which a cell's text is white


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    ms, Is = sorted(df[MF].unique()), sorted(df[IF].unique())
    nom = ok[(ok[MF] == 1.0) & (ok[IF] == 1.0)].groupby("strategy").RMS_xy.mean()
    grids, fails, totals = {}, {}, {}
    for c in STRATEGIES:
        grid = np.full((len(Is), len(ms)), np.nan)
        nfail, ntot = np.zeros(grid.shape, dtype=int), np.zeros(grid.shape, dtype=int)
        for i, inertia in enumerate(Is):
            for j, m in enumerate(ms):
                cell = df[(df[MF] == m) & (df[IF] == inertia) & (df.controller == c)]
                good = cell[cell.status == "ok"]
                ntot[i, j], nfail[i, j] = len(cell), int((cell.status == "failed").sum())
                if len(good):
                    grid[i, j] = good.RMS_xy.mean() / nom[c]
        grids[c], fails[c], totals[c] = grid, nfail, ntot
    L = log_ratio_range(np.concatenate([g.ravel() for g in grids.values()]))
    norm, cmap = Normalize(-L, L), diverging()
    fig, ax = plt.subplots(1, len(STRATEGIES), figsize=(WIDTH, 2.6), layout="constrained", squeeze=False)
    for a, c in zip(ax[0], STRATEGIES):
        grid, nfail, ntot = grids[c], fails[c], totals[c]
        im = a.imshow(np.log10(grid), origin="lower", cmap=cmap, norm=norm)
        for i in range(len(Is)):
            for j in range(len(ms)):
                txt = f"{grid[i, j]:.3g}x" if np.isfinite(grid[i, j]) else ""
                if nfail[i, j]:
                    a.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="///", ec=MUTED, lw=0))
                    txt += ("\n" if txt else "") + f"{nfail[i, j]}/{ntot[i, j]}\ndiverged"
                dark = np.isfinite(grid[i, j]) and abs(norm(np.log10(grid[i, j])) - 0.5) * 2 > DARK
                a.text(j, i, txt, ha="center", va="center", fontsize=5.5, color=ON_DARK if dark else INK)
        a.set_xticks(range(len(ms)), [f"{m:g}" for m in ms])
        a.set_yticks(range(len(Is)), [f"{i:g}" for i in Is])
        a.set_xlabel(axis_label(MF, df))
        a.set_ylabel(axis_label(IF, df))
        a.set_title(name(c))
        a.grid(False)
    ticks = np.arange(-L, L + 1e-9, 0.5 if L <= 1.5 else 1.0)
    cb = fig.colorbar(im, ax=ax[0].tolist(), shrink=0.85)
    cb.set_ticks(ticks, labels=[f"{10**t:g}x" for t in ticks])
    cb.set_label("RMS$_{xy}$ / nominal (log, centred on 1)")
    fails_by = df[df.status == "failed"].groupby([MF, IF]).size()
    worst = ok.groupby(["strategy", "neso"]).apply(
        lambda g: (
            g.RMS_xy.max()
            / ok[(ok[MF] == 1) & (ok[IF] == 1) & (ok.strategy == g.name[0]) & (ok.neso == g.name[1])].RMS_xy.max()
        ),
        include_groups=False,
    )
    mismatched = df[(df[MF] != 1.0) | (df[IF] != 1.0)]
    per_strategy = mismatched.groupby("controller").size()
    failed_per = {c: int(((mismatched.status == "failed") & (mismatched.controller == c)).sum()) for c in STRATEGIES}
    text = (
        f"Diverged jobs by (m_factor, I_factor), {of_each(df.groupby([MF, IF]).size())}: "
        + (", ".join(f"({m:g}, {i:g}): {k}" for (m, i), k in fails_by.items()) or "none")
        + f". Diverged runs per strategy over the {mismatched.groupby([MF, IF]).ngroups} mismatched combinations "
        f"({of_each(per_strategy, 'runs')}): "
        + ", ".join(f"{name(c)} {failed_per[c]}" for c in STRATEGIES)
        + ". A factor < 1 (the robot lighter than the model) leaves part of the electrical pole uncancelled with "
        "the wrong sign (plant.py). Among the runs that finish, the worst RMS_xy relative to the nominal model: "
        + "; ".join(f"{name(c)} NESO {'on' if n else 'off'} {v:.3g}x" for (c, n), v in worst.items())
        + "."
    )
    top = max(float(np.nanmax(g)) for g in grids.values())
    caption = (
        "Mean RMS_xy over the paths and both NESO settings of the runs that finish, relative to the same strategy "
        "with the nominal model, for each true/model ratio of mass (x) and inertia (y); one panel per strategy; "
        f"diverging colours centred on 1x ({DIVERGING_WORDS[0]}: better, {DIVERGING_WORDS[1]}: worse) spanning "
        f"10^-{L:g} to 10^{L:g}, which covers every cell (largest {top:.3g}x); hatched: cells with diverged runs, "
        f"their count written ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
