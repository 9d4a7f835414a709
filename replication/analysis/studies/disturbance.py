"""Disturbance amplitude, window and entry level."""

from __future__ import annotations

import pandas as pd

from ...paper import STRATEGIES
from ...style import FACTOR_MARKERS, INK, name, plot, top_legend
from .common import StudySummary, fixed_text
from .plotting import METRIC_LABEL, failure_strip, grid, readable_log

MEAN, T1, ENTRY = "disturbance.mean", "disturbance.t1", "disturbance.entry"
ZERO_AT = 0.5  # where a mean of 0 is drawn on the log axis


def span_of(df: pd.DataFrame) -> str:
    return "/".join(f"{w:g}" for w in sorted(df[df.status == "ok"].window_length.unique()))


def summarize(df: pd.DataFrame) -> StudySummary:
    """RMS_xy against the disturbance mean: one panel per (entry, NESO), strategies by colour and line, the
    window position by marker; a failure strip above each panel (the count: windows that diverged)."""
    entries = [e for e in ("lumped", "force") if e in set(df[ENTRY])]
    windows = sorted(df[T1].unique())
    fig, ax, strips = grid(len(entries), 2, 2.45 * len(entries) + 0.4)
    means = sorted(df[MEAN].unique())
    shown = [ZERO_AT if m == 0 else m for m in means]
    for i, entry in enumerate(entries):
        for j, neso in enumerate((False, True)):
            a, cell = ax[i, j], df[(df[ENTRY] == entry) & (df.neso == neso)]
            ok = cell[cell.status == "ok"]
            for k, t1 in enumerate(windows):
                for c in STRATEGIES:
                    d = ok[(ok.strategy == c) & (ok[T1] == t1)].sort_values(MEAN)
                    x = d[MEAN].replace(0.0, ZERO_AT)
                    plot(a, x, d.RMS_xy, c, marker=FACTOR_MARKERS[k], ms=3.5, mfc="none", lw=0.8)
                a.plot([], [], ls="", marker=FACTOR_MARKERS[k], mfc="none", color=INK, label=f"window from {t1:g} T")
            bad = cell[cell.status == "failed"]
            failure_strip(
                strips[i, j],
                {c: list(bad[bad.strategy == c][MEAN].replace(0.0, ZERO_AT)) for c in STRATEGIES},
                first=j == 0,
            )
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_xticks(shown, [f"{m:g}" for m in means])
            a.minorticks_off()
            readable_log(a)
            a.set_xlabel("disturbance mean (in the units of the entry)")
            a.set_ylabel(METRIC_LABEL["RMS_xy"])
            strips[i, j].set_title(f"entry = {entry}, NESO {'on' if neso else 'off'}")
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    okall = df[df.status == "ok"]
    g = okall.groupby([ENTRY, MEAN, "neso", "strategy"]).RMS_xy.mean().unstack()
    fails = df[df.status == "failed"].groupby([ENTRY, MEAN, "neso"]).size()
    per_cell = df.groupby([ENTRY, MEAN, "neso"]).size()
    text = (
        f"Mean RMS_xy [m] over the {len(windows)} windows, {'/'.join(name(c) for c in STRATEGIES)}: "
        + "; ".join(
            f"{e} {m:g} NESO {'on' if n else 'off'}: "
            + "/".join(f"{g.loc[(e, m, n)].get(c, float('nan')):.3g}" for c in STRATEGIES)
            for (e, m, n) in g.index
            if m in (5.0, max(means))
        )
        + ". Diverged: "
        + (
            ", ".join(
                f"{e} mean {m:g} NESO {'on' if n else 'off'} {k} of {per_cell[(e, m, n)]}"
                for (e, m, n), k in fails.items()
            )
            or "none"
        )
        + "."
    )
    caption = (
        f"RMS_xy against the mean of the disturbance (log axes; 0 drawn at {ZERO_AT:g}) for both entry readings "
        f"(rows) without and with NESO (columns); strategies by colour and line, the window's start by marker "
        f"({', '.join(f'{t:g} T' for t in windows)}, each {span_of(df)} T long); diverged runs in the strip above "
        f"each panel, the number beside a cross counting the windows ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
