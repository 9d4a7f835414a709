"""Disturbance amplitude, window and entry level."""

from __future__ import annotations

import pandas as pd

from ...paper import STRATEGIES
from ...style import FACTOR_MARKERS, INK, name, plot, top_legend
from .common import StudySummary, fixed_text, left_path
from .plotting import METRIC_LABEL, failure_strip, grid, readable_log

MEAN, T1, ENTRY = "disturbance.mean", "disturbance.t1", "disturbance.entry"
ZERO_AT = 0.5  # where a mean of 0 is drawn on the log axis
# the units of f = (f1, f2) at each entry level (model/disturbance.py): a generalised force, or F_m of (7)
UNIT = {"force": "N, N m", "wheel_torque": "N, N m", "lumped": "m/s^3, rad/s^3"}
BACK = 0.1  # [m] a run that left the path is back on it when its final position error is below this


def span_of(df: pd.DataFrame) -> str:
    return "/".join(f"{w:g}" for w in sorted(df[df.status == "ok"].window_length.unique()))


def _cell_mean(d: pd.DataFrame, c: str) -> str:
    """The mean RMS_xy of one strategy over the windows it stayed on the path in; the windows it left it in."""
    d = d[d.strategy == c]
    on, off = d[~d.lost], d[d.lost]
    if not len(on):
        return "lost" if len(off) else "n/a"
    return f"{on.RMS_xy.mean():.3g}" + (f" (lost in {len(off)} of {len(d)})" if len(off) else "")


def _span(v: pd.Series) -> str:
    lo, hi = f"{v.min():.3g}", f"{v.max():.3g}"
    return lo if lo == hi else f"{lo}-{hi}"


def _lost_text(lost: pd.DataFrame, R: float) -> str:
    """The runs that left the path, grouped by strategy, entry, mean and NESO: how far, how fast, how hard
    the law pushed, and whether they came back."""
    if not len(lost):
        return f"No finished run left the path (largest position error above R = {R:g} m)."
    groups = []
    for (c, e, m, n), d in lost.groupby(["strategy", ENTRY, MEAN, "neso"], sort=False):
        back = int((d.e_end < BACK).sum())
        groups.append(
            f"{name(c)} {e} mean {m:g} NESO {'on' if n else 'off'}, window from "
            f"{'/'.join(f'{t:g}' for t in sorted(d[T1]))} T: largest error {d.e_max.max():.3g} m, |v| up to "
            f"{d.v_peak.max():.3g} m/s, |u| up to {d.u_peak.max():.3g} V, back within {BACK:g} m at the end in "
            f"{back} of {len(d)} (RMS_xy {_span(d.RMS_xy)} m)"
        )
    return (
        f"Left the path (largest position error above R = {R:g} m, the path's half extent; hollow circles in the "
        f"strip, not drawn as data, since their RMS measures the excursion): " + "; ".join(groups) + "."
    )


def summarize(df: pd.DataFrame) -> StudySummary:
    """RMS_xy against the disturbance mean: one panel per (entry, NESO), strategies by colour and line, the
    window position by marker; a strip above each panel for the runs that diverged (crosses) or left the
    path (hollow circles), the count beside a mark counting the windows."""
    df = df.assign(lost=left_path(df))
    entries = [e for e in ("lumped", "force") if e in set(df[ENTRY])]
    windows = sorted(df[T1].unique())
    fig, ax, strips = grid(len(entries), 2, 2.45 * len(entries) + 0.4)
    means = sorted(df[MEAN].unique())
    shown = [ZERO_AT if m == 0 else m for m in means]
    for i, entry in enumerate(entries):
        for j, neso in enumerate((False, True)):
            a, cell = ax[i, j], df[(df[ENTRY] == entry) & (df.neso == neso)]
            drawn = cell[(cell.status == "ok") & ~cell.lost]
            for k, t1 in enumerate(windows):
                for c in STRATEGIES:
                    d = drawn[(drawn.strategy == c) & (drawn[T1] == t1)].sort_values(MEAN)
                    x = d[MEAN].replace(0.0, ZERO_AT)
                    plot(a, x, d.RMS_xy, c, marker=FACTOR_MARKERS[k], ms=3.5, mfc="none", lw=0.8)
                a.plot([], [], ls="", marker=FACTOR_MARKERS[k], mfc="none", color=INK, label=f"window from {t1:g} T")
            at = {
                which: {c: list(rows[rows.strategy == c][MEAN].replace(0.0, ZERO_AT)) for c in STRATEGIES}
                for which, rows in (("failed", cell[cell.status == "failed"]), ("lost", cell[cell.lost]))
            }
            failure_strip(strips[i, j], at["failed"], first=j == 0, lost=at["lost"])
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_xticks(shown, [f"{m:g}" for m in means])
            a.minorticks_off()
            readable_log(a)
            a.set_xlabel(f"disturbance mean of (f$_1$, f$_2$) [{UNIT[entry].replace('^3', '$^3$')}]")
            a.set_ylabel(METRIC_LABEL["RMS_xy"])
            strips[i, j].set_title(f"entry = {entry}, NESO {'on' if neso else 'off'}")
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    g = df[df.status == "ok"].groupby([ENTRY, MEAN, "neso"])
    fails = df[df.status == "failed"].groupby([ENTRY, MEAN, "neso"]).size()
    per_cell = df.groupby([ENTRY, MEAN, "neso"]).size()
    R = df[df.status == "ok"].path_R.max()
    text = (
        f"Mean RMS_xy [m] over the windows a strategy stayed on the path in, "
        f"{'/'.join(name(c) for c in STRATEGIES)}: "
        + "; ".join(
            f"{e} {m:g} NESO {'on' if n else 'off'}: " + "/".join(_cell_mean(d, c) for c in STRATEGIES)
            for (e, m, n), d in g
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
        + ". "
        + _lost_text(df[df.lost], R)
    )
    units = "; ".join(f"{e}: [{UNIT[e]}]" for e in entries)
    caption = (
        f"RMS_xy against the mean of the disturbance f ({units}; log axes, 0 drawn at {ZERO_AT:g}) for both entry "
        f"readings (rows) without and with NESO (columns); strategies by colour and line, the window's start by "
        f"marker ({', '.join(f'{t:g} T' for t in windows)}, each {span_of(df)} T long); in the strip above each "
        f"panel, the runs that diverged (crosses) and those that finished but left the path (hollow circles), the "
        f"number beside a mark counting the windows ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
