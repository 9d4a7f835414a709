"""Disturbance amplitude, window and entry level, over several disturbance seeds (under the force reading one
seed's RMS moves by more than most of the differences the study looks for: section 4's seed spread)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...style import FACTOR_MARKERS, INK, colour, name, plot, top_legend
from .common import StudySummary, fixed_text, left_path, strategies
from .plotting import METRIC_LABEL, failure_strip, grid, readable_log, side_panel
from .seeds import BEYOND, seed_means

MEAN, T1, ENTRY = "disturbance.mean", "disturbance.t1", "disturbance.entry"
# the units of f = (f1, f2) at each entry level (model/disturbance.py): a generalised force, or F_m of (7)
UNIT = {"force": "N, N m", "wheel_torque": "N, N m", "lumped": "m/s^3, rad/s^3"}
BACK = 0.1  # [m] a run that left the path is back on it when its final position error is below this
OFFSET = 1.12  # the windows' points side by side at a mean: x times OFFSET^(k - 1) on the log axis


def span_of(df: pd.DataFrame) -> str:
    return "/".join(f"{w:g}" for w in sorted(df[df.status == "ok"].window_length.unique()))


def _span(v: pd.Series) -> str:
    lo, hi = f"{v.min():.3g}", f"{v.max():.3g}"
    return lo if lo == hi else f"{lo}-{hi}"


def _lost_text(lost: pd.DataFrame, R: float) -> str:
    """The runs that left the path, grouped by strategy, entry, mean and NESO: how many, how far, how fast,
    how hard the law pushed, and whether they came back."""
    if not len(lost):
        return f"No finished run left the path (largest position error above R = {R:g} m)."
    groups = []
    for (c, e, m, n), d in lost.groupby(["strategy", ENTRY, MEAN, "neso"], sort=False):
        back = int((d.e_end < BACK).sum())
        groups.append(
            f"{name(c)} {e} mean {m:g} NESO {'on' if n else 'off'}: {len(d)} runs, largest error {d.e_max.max():.3g} "
            f"m, |v| up to {d.v_peak.max():.3g} m/s, |u| up to {d.u_peak.max():.3g} V, back within {BACK:g} m at the "
            f"end in {back} (RMS_xy {_span(d.RMS_xy)} m)"
        )
    return (
        f"Left the path (largest position error above R = {R:g} m, the path's half extent; pentagons in the strip, "
        "not drawn as data, since their RMS measures the excursion): " + "; ".join(groups) + "."
    )


def _cell_text(d: pd.DataFrame, present: list[str]) -> str:
    """One (entry, mean, NESO) cell: each strategy's mean RMS_xy +- 2 sd over its windows and seeds on the
    path, and whether the lowest strategy is lowest beyond the seed band (per window: the lowest two
    strategies' seed means BEYOND standard errors apart)."""
    on = d[(d.status == "ok") & ~d.lost]
    if not len(on):
        return "every run diverged or left the path"
    parts = []
    for c in present:
        x = on[on.strategy == c].RMS_xy
        lost = int((d.lost & (d.strategy == c)).sum())
        if not len(x):
            parts.append(f"{name(c)} {'lost' if lost else 'n/a'}")
            continue
        sd = f" +-{2 * x.std(ddof=1):.2g}" if len(x) > 1 else ""
        parts.append(f"{name(c)} {x.mean():.3g}{sd}" + (f" (lost {lost})" if lost else ""))
    means = seed_means(on, [T1, "strategy"], "RMS_xy")
    apart = total = 0
    for _, w in means.groupby(T1):
        if w.strategy.nunique() < 2:
            continue
        a, b = w.sort_values("mean").iloc[:2].itertuples()
        total += 1
        apart += bool(np.isfinite(a.se) and np.isfinite(b.se) and b.mean - a.mean > BEYOND * np.hypot(a.se, b.se))
    verdict = f"; the lowest is lowest beyond the seed band in {apart} of {total} windows" if total else ""
    return ", ".join(parts) + verdict


def summarize(df: pd.DataFrame) -> StudySummary:
    """RMS_xy against the disturbance mean: one panel per (entry, NESO), strategies by colour and line, the
    window position by marker, the mean over the seeds with whiskers of +-2 sd; a mean of 0 in a narrow panel
    on the left; a strip above each panel for the runs that diverged (crosses) or left the path (pentagons),
    the count beside a mark."""
    df = df.assign(lost=left_path(df))
    present = strategies(df)
    entries = [e for e in ("lumped", "force") if e in set(df[ENTRY])]
    windows = sorted(df[T1].unique())
    fig, ax, strips = grid(len(entries), 2, 2.6 * len(entries) + 0.4)
    means = sorted(df[MEAN].unique())
    positive = [m for m in means if m > 0]
    seeds = int(df.groupby([ENTRY, MEAN, "neso", T1, "strategy"]).size().max())
    for i, entry in enumerate(entries):
        for j, neso in enumerate((False, True)):
            a, cell = ax[i, j], df[(df[ENTRY] == entry) & (df.neso == neso)]
            a.set_xscale("log")
            a.set_yscale("log")
            zero = side_panel(a, "left") if 0.0 in means else None
            drawn = cell[(cell.status == "ok") & ~cell.lost]
            for k, t1 in enumerate(windows):
                for c in present:
                    d = seed_means(drawn[(drawn.strategy == c) & (drawn[T1] == t1)], [MEAN], "RMS_xy")
                    kw = dict(marker=FACTOR_MARKERS[k], ms=3.2, lw=0.7)
                    pos, nil = d[d[MEAN] > 0], d[d[MEAN] == 0]
                    x = pos[MEAN] * OFFSET ** (k - (len(windows) - 1) / 2)
                    plot(a, x, pos["mean"], c, **kw)
                    _whiskers(a, x, pos, c)
                    if zero is not None and len(nil):
                        xz = np.full(len(nil), 0.25 * (k - (len(windows) - 1) / 2))
                        plot(zero, xz, nil["mean"], c, ls="", **kw)
                        _whiskers(zero, xz, nil, c)
                a.plot([], [], ls="", marker=FACTOR_MARKERS[k], ms=3.2, color=INK, label=f"window from {t1:g} T")
            shown = {m: (0.0 if m == 0 else m) for m in means}
            at = {
                which: {c: list(rows[rows.strategy == c][MEAN].map(shown)) for c in present}
                for which, rows in (("failed", cell[cell.status == "failed"]), ("lost", cell[cell.lost]))
            }
            # a failure at mean 0 sits at the left end of the strip (the strip's x axis is the log one)
            for which in at.values():
                for c in which:
                    which[c] = [m if m > 0 else positive[0] / OFFSET**3 for m in which[c]]
            failure_strip(strips[i, j], at["failed"], first=j == 0, lost=at["lost"], rows=present)
            a.set_xticks(positive, [f"{m:g}" for m in positive])
            a.set_xlim(positive[0] / OFFSET**4, positive[-1] * OFFSET**4)
            a.minorticks_off()
            readable_log(a)
            if zero is not None:
                zero.set_xticks([0.0], ["0"])
            a.set_xlabel(f"disturbance mean of (f$_1$, f$_2$) [{UNIT[entry].replace('^3', '$^3$')}]")
            (zero if zero is not None else a).set_ylabel(METRIC_LABEL["RMS_xy"])
            strips[i, j].set_title(f"entry = {entry}, NESO {'on' if neso else 'off'}")
    a = ax[0, 0]
    a.plot([], [], color=INK, ls="", marker="|", ms=6, label=f"whiskers: +-2 sd over {seeds} seeds")
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    fails = df[df.status == "failed"].groupby([ENTRY, MEAN, "neso"]).size()
    per_cell = df.groupby([ENTRY, MEAN, "neso"]).size()
    R = df[df.status == "ok"].path_R.max()
    text = (
        "Mean RMS_xy [m] +- 2 sd over the windows and seeds a strategy stayed on the path in: "
        + "; ".join(
            f"{e} {m:g} NESO {'on' if n else 'off'}: " + _cell_text(d, present)
            for (e, m, n), d in df.groupby([ENTRY, MEAN, "neso"])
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
        f"RMS_xy against the mean of the disturbance f ({units}; log axes, a mean of 0 in the narrow panel on the "
        f"left, the break marked) for both entry readings (rows) without and with NESO (columns); strategies by "
        f"colour and line, the window's start by marker ({', '.join(f'{t:g} T' for t in windows)}, each "
        f"{span_of(df)} T long, side by side at each mean); each point the mean over {seeds} disturbance seeds, "
        f"whiskers +-2 sd; in the strip above each panel the runs that diverged (crosses) and those that finished "
        "but left the path (pentagons), the number beside a mark counting the runs, a mark left of the lowest mean "
        f"one at a mean of 0 ({fixed_text(df)}). "
        f"Finding: {text}"
    )
    return StudySummary(fig, caption)


def _whiskers(ax, x, d: pd.DataFrame, c: str) -> None:
    """+-2 sd over the seeds (clipped above zero on the log axis)."""
    if not len(d) or not (d.n > 1).any():
        return
    sd = 2 * d.sd.fillna(0).to_numpy()
    m = d["mean"].to_numpy()
    lower = np.minimum(sd, 0.9 * m)
    ax.errorbar(np.asarray(x), m, yerr=[lower, sd], fmt="none", ecolor=colour(c), elinewidth=0.5, capsize=1.5)
