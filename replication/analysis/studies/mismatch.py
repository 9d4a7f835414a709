"""Model mismatch (beyond the paper): mass and inertia off by +-20 %."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import TwoSlopeNorm
from matplotlib.patches import Rectangle

from ...style import DIVERGING_WORDS, INK, MUTED, ON_DARK, WIDTH, diverging, log_ratio_range, name
from .common import StudySummary, fixed_text, of_each, strategies
from .plotting import axis_label

MF, IF = "mismatch.m_factor", "mismatch.I_factor"
DARK = 0.6  # |normalised log ratio| above which a cell's text is white
LEAST = 0.1  # [decades] each half of the map spans at least this much (a half the data do not reach stays short)


RUN = ["controller", "trajectory", "neso"]  # a mismatched run is compared with the nominal run of these


def ratios(df: pd.DataFrame) -> pd.DataFrame:
    """The finished runs with ``ratio`` = RMS_xy / RMS_xy of the nominal-model run of the same strategy, path
    and NESO setting (a run whose nominal counterpart did not finish has none)."""
    ok = df[df.status == "ok"]
    nom = ok[(ok[MF] == 1.0) & (ok[IF] == 1.0)].set_index(RUN).RMS_xy.rename("nominal")
    out = ok.join(nom, on=RUN)
    return out.assign(ratio=out.RMS_xy / out.nominal).dropna(subset=["ratio"])


def summarize(df: pd.DataFrame) -> StudySummary:
    ms, Is = sorted(df[MF].unique()), sorted(df[IF].unique())
    R = ratios(df)
    grids, fails, totals = {}, {}, {}
    present = strategies(df)
    for c in present:
        grid = np.full((len(Is), len(ms)), np.nan)
        nfail, ntot = np.zeros(grid.shape, dtype=int), np.zeros(grid.shape, dtype=int)
        for i, inertia in enumerate(Is):
            for j, m in enumerate(ms):
                cell = df[(df[MF] == m) & (df[IF] == inertia) & (df.controller == c)]
                r = R[(R[MF] == m) & (R[IF] == inertia) & (R.controller == c)].ratio
                ntot[i, j], nfail[i, j] = len(cell), int((cell.status == "failed").sum())
                if len(r):  # the geometric mean of the matched ratios
                    grid[i, j] = float(np.exp(np.log(r).mean()))
        grids[c], fails[c], totals[c] = grid, nfail, ntot
    values = np.concatenate([g.ravel() for g in grids.values()])
    values = values[np.isfinite(values)]
    # each half of the map spans the data on its side of 1x: the better (green) half as far as the best cell,
    # the worse (pink) half as far as the worst, so that neither half is spent on values no cell has
    lo = -max(LEAST, log_ratio_range(values[values < 1], 0.1)) if (values < 1).any() else -LEAST
    hi = max(LEAST, log_ratio_range(values[values > 1], 0.5)) if (values > 1).any() else LEAST
    norm, cmap = TwoSlopeNorm(0.0, lo, hi), diverging()
    fig, ax = plt.subplots(1, len(present), figsize=(WIDTH, 2.6), layout="constrained", squeeze=False)
    for a, c in zip(ax[0], present):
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
    ticks = [lo, 0.0, *np.arange(0.5 if hi <= 1.5 else 1.0, hi + 1e-9, 0.5 if hi <= 1.5 else 1.0)]
    cb = fig.colorbar(im, ax=ax[0].tolist(), shrink=0.85)
    cb.set_ticks(ticks, labels=[f"{10**t:.3g}x" if t < 0 else f"{10**t:,.0f}x" for t in ticks])
    cb.set_label("RMS$_{xy}$ / nominal (log; each side of 1x\nscaled to the data on that side)")
    fails_by = df[df.status == "failed"].groupby([MF, IF]).size()
    mismatched = df[(df[MF] != 1.0) | (df[IF] != 1.0)]
    per_strategy = mismatched.groupby("controller").size()
    failed_per = {c: int(((mismatched.status == "failed") & (mismatched.controller == c)).sum()) for c in present}
    text = (
        f"Diverged jobs by (m_factor, I_factor), {of_each(df.groupby([MF, IF]).size())}: "
        + (", ".join(f"({m:g}, {i:g}): {k}" for (m, i), k in fails_by.items()) or "none")
        + f". Diverged runs per strategy over the {mismatched.groupby([MF, IF]).ngroups} mismatched combinations "
        f"({of_each(per_strategy, 'runs')}): "
        + ", ".join(f"{name(c)} {failed_per[c]}" for c in present)
        + ". A factor < 1 (the robot lighter than the model) leaves part of the electrical pole uncancelled with "
        "the wrong sign (plant.py). The worst finished run, RMS_xy relative to the same strategy, path and NESO "
        "setting with the nominal model: "
        + "; ".join(_worst(R, mismatched, c, n) for c in present for n in sorted(df.neso.unique()))
        + "."
    )
    top = max(float(np.nanmax(g)) for g in grids.values())
    caption = (
        "Geometric mean over the paths and both NESO settings of RMS_xy relative to the same strategy, path and "
        "NESO setting with the nominal model (the runs that finish), for each true/model ratio of mass (x) and "
        "inertia (y); one panel per strategy; "
        f"diverging colours centred on 1x ({DIVERGING_WORDS[0]}: better, {DIVERGING_WORDS[1]}: worse), each side "
        f"scaled to the cells on it: {10**lo:.3g}x to {10**hi:.3g}x (largest {top:.3g}x, smallest "
        f"{np.nanmin(values):.3g}x); hatched: cells with diverged runs, "
        f"their count written ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)


def _worst(R: pd.DataFrame, mismatched: pd.DataFrame, strategy: str, neso: bool) -> str:
    """'<strategy> NESO on|off <worst ratio>x (<path> m, I)', or that every mismatched run diverged."""
    who = f"{name(strategy)} NESO {'on' if neso else 'off'}"
    r = R[(R.controller == strategy) & (R.neso == neso) & ((R[MF] != 1.0) | (R[IF] != 1.0))]
    if r.empty:
        n = int(((mismatched.controller == strategy) & (mismatched.neso == neso)).sum())
        return f"{who} n/a (all {n} mismatched runs diverged)"
    w = r.loc[r.ratio.idxmax()]
    return f"{who} {w.ratio:.3g}x ({w.trajectory}, m {w[MF]:g}, I {w[IF]:g})"
