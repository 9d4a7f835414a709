"""How the study figures draw (the visual language of style.py): panels, each with a failure strip above it
where the runs that diverged (or never settled) are crosses in their strategy's colour, one row per
strategy, the count beside a cross that stands for several runs; lines by strategy, every controller the
study ran; the tested values as ticks; the default dotted; a value a log axis cannot hold (0, "none") in a
narrow panel of its own beside it, the break marked (``side_panel``)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter, NullLocator  # noqa: E402

from ...style import (  # noqa: E402
    DEFAULT,
    FAILED,
    INK,
    LOST,
    MUTED,
    NESO_MARKER,
    WIDTH,
    break_marks,
    colour,
    ordered,
    plot,
    top_legend,
)
from .seeds import seed_means  # noqa: E402

METRIC_LABEL = {"RMS_xy": "RMS$_{xy}$ [m]", "RMS_theta": r"RMS$_\theta$ [rad]"}


def axis_label(key: str, df: pd.DataFrame) -> str:
    """The swept key's axis name with its unit, from its declaration (as the sweep recorded it)."""
    e = df.attrs.get("swept", {}).get(key, {})
    unit = e.get("unit", "")
    return e.get("label", key.split(".")[-1]) + (f" [{unit}]" if unit else "")


def default_of(key: str, df: pd.DataFrame):
    """The swept key's default (the config without overrides), None if it has none."""
    return df.attrs.get("swept", {}).get(key, {}).get("default")


STRIP = 0.2  # height of a failure strip relative to its panel
MARK = "."  # the marker of a study's data points where no factor has the shape (circles and squares: NESO)


def readable_log(ax, axis: str = "y") -> None:
    """Labelled ticks on a log axis that spans less than two decades (1, 2, 5 x 10^k, plain numbers), so that
    a narrow range still reads; wider ranges keep matplotlib's decades."""
    lo, hi = ax.get_ylim() if axis == "y" else ax.get_xlim()
    if hi / lo < 100:
        which = ax.yaxis if axis == "y" else ax.xaxis
        which.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        which.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        which.set_minor_formatter(NullFormatter())


def grid(nrows: int, ncols: int, height: float, sharey: bool = False, **kw):
    """(figure, panels[nrows, ncols], strips[nrows, ncols]): every panel with its failure strip above it,
    sharing its x axis."""
    fig = plt.figure(figsize=(WIDTH, height), layout="constrained")
    gs = fig.add_gridspec(2 * nrows, ncols, height_ratios=[STRIP, 1] * nrows, **kw)
    axes = np.empty((nrows, ncols), dtype=object)
    strips = np.empty((nrows, ncols), dtype=object)
    for i in range(nrows):
        for j in range(ncols):
            share = axes[i, 0] if sharey and j else None
            axes[i, j] = fig.add_subplot(gs[2 * i + 1, j], sharey=share)
            strips[i, j] = fig.add_subplot(gs[2 * i, j], sharex=axes[i, j])
    return fig, axes, strips


NONE = {"diverged": "none diverged", "never settled": "every run settled", "rejected": "none rejected"}
LOST_WHAT = "left the path"


def failure_strip(
    strip, failed: dict[str, list], what: str = "diverged", first: bool = True, rows=None, lost=None
) -> None:
    """Crosses at the x of each failed run, in the strip's row of its strategy (``rows``: the study's
    strategies, default those of ``failed`` and ``lost``); a number beside a mark that stands for more than
    one run; NONE[what] when the panel has none.  ``lost``: runs that finished but left the path (LOST_WHAT),
    as pentagons half a row above the crosses, so that a cross and a pentagon at one x stay apart.  The
    legend has one entry per kind of mark (in black: the colour is the strategy's), given by the first
    strip."""
    rows = list(rows or ordered([*failed, *(lost or {})]))
    lift = 0.22 if lost is not None else 0.0
    marks = [(failed, FAILED, what, -lift)] + ([(lost, LOST, LOST_WHAT, lift)] if lost is not None else [])
    for k, c in enumerate(rows):
        for runs, style, _, dy in marks:
            xs = pd.Series(runs.get(c, []), dtype=float)
            if not len(xs):
                continue
            counts = xs.value_counts().sort_index()
            strip.plot(counts.index, np.full(len(counts), k + dy), color=colour(c), **style, label="_")
            for x, n in counts.items():
                if n > 1:
                    strip.annotate(
                        f"{n}",
                        (x, k + dy),
                        xytext=(3.5, 0),
                        textcoords="offset points",
                        fontsize=5,
                        va="center",
                        color=MUTED,
                    )
    if not any(len(v) for runs, *_ in marks for v in runs.values()):
        empty = NONE.get(what, f"none {what}") + (f", none {LOST_WHAT}" if lost is not None else "")
        strip.text(0.5, 0.5, empty, transform=strip.transAxes, ha="center", va="center", fontsize=5.5, color=MUTED)
    strip.set_ylim(-0.7, len(rows) - 0.3)
    strip.yaxis.set_major_locator(NullLocator())
    strip.tick_params(axis="x", which="both", labelbottom=False, length=0)
    strip.grid(False)
    for side in ("top", "right", "left", "bottom"):
        strip.spines[side].set_color(MUTED)
        strip.spines[side].set_linewidth(0.4)
    if first:
        label = what if lost is None else f"{what} (x)\n{LOST_WHAT} (\u2b1f)"  # \u2b1f: style.LOST's pentagon
        strip.set_ylabel(label, rotation=0, ha="right", va="center", fontsize=6, color=MUTED)
        strip.plot([], [], color=INK, **FAILED, label=f"{what} (strip above; colour: strategy)")
        if lost is not None:
            strip.plot([], [], color=INK, **LOST, label=f"{LOST_WHAT} (strip above; not drawn as data)")


def marker_of(df: pd.DataFrame) -> str:
    """The data marker of a study table's runs: NESO's (circle off, square on) when every run has the same
    setting, else MARK."""
    neso = set(df.neso_on.dropna()) if "neso_on" in df else set()
    return NESO_MARKER[bool(neso.pop())] if len(neso) == 1 else MARK


def lines(ax, strip, df, x, y, by="strategy", logx=False, first=True):
    """One line per strategy over the ok rows of df (the mean over the seeds, whiskers +-2 sd where there are
    several); failed runs in the strip at their x; the tested values as ticks; the default value dotted."""
    ok = df[df.status == "ok"] if "status" in df else df
    failed = df[df.status == "failed"] if "status" in df else df.iloc[:0]
    present = ordered(df[by].dropna().unique())
    marker = marker_of(ok)
    for c in present:
        d = seed_means(ok[ok[by] == c], [x], y).sort_values(x)
        if len(d):
            plot(ax, d[x], d["mean"], c, marker=marker, ms=3)
            if (d.n > 1).any():
                sd = 2 * d.sd.fillna(0).to_numpy()
                lower = np.minimum(sd, d["mean"].to_numpy())  # an RMS is not negative: the whisker stops at 0
                ax.errorbar(
                    d[x],
                    d["mean"],
                    yerr=[lower, sd],
                    fmt="none",
                    ecolor=colour(c),
                    elinewidth=0.6,
                    capsize=2,
                    capthick=0.6,
                )
    seeds = int(ok.groupby([by, x]).size().max()) if len(ok) else 0
    if seeds > 1:
        ax.errorbar(
            [],
            [],
            yerr=[],
            fmt="none",
            ecolor=INK,
            elinewidth=0.6,
            capsize=2,
            label=f"whiskers: +-2 sd over {seeds} seeds",
        )
    bad = {c: list(failed[failed[by] == c][x].dropna()) for c in present} if by in failed else {}
    failure_strip(strip, bad, first=first, rows=present)
    if logx:
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
    tested = sorted(v for v in df[x].dropna().unique() if np.isfinite(v))
    if 1 < len(tested) <= 8:
        ax.set_xticks(tested, [f"{v:g}" for v in tested])
    d0 = default_of(x, df)
    if isinstance(d0, (int, float)) and np.isfinite(d0):
        ax.axvline(d0, **DEFAULT, label="default")
    ax.set_xlabel(axis_label(x, df))
    ax.set_ylabel(METRIC_LABEL.get(y, y))


def by_param(df, param, label=None, logx=False, metric="RMS_xy", height=2.6):
    """(figure, panels): one panel per path (a failure strip above each), ``metric`` against ``param`` by
    strategy."""
    trajs = sorted(df.trajectory_name.dropna().unique())
    fig, ax, strips = grid(1, len(trajs), height)
    for j, traj in enumerate(trajs):
        lines(ax[0, j], strips[0, j], df[df.trajectory_name == traj], param, metric, logx=logx, first=j == 0)
        strips[0, j].set_title(traj)
        if label:
            ax[0, j].set_xlabel(label)
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    return fig, ax[0]


def side_panel(ax, where: str = "left", width: float = 0.13):
    """A narrow panel beside ``ax`` sharing its y axis, for a value its log x axis cannot hold (a 0 on the
    left, "none" on the right), the break between them marked; the y label moves to the outer panel."""
    box = (-width - 0.04, 0, width, 1) if where == "left" else (1.04, 0, width, 1)
    side = ax.inset_axes(box, sharey=ax)
    side.set_xlim(-1, 1)
    side.xaxis.set_major_locator(FixedLocator([0.0]))
    side.xaxis.set_minor_locator(NullLocator())
    side.grid(axis="x", visible=False)
    left, right = (side, ax) if where == "left" else (ax, side)
    break_marks(left, right)
    if where == "left":
        side.set_ylabel(ax.get_ylabel())
        ax.set_ylabel("")
        ax.tick_params(axis="y", which="both", labelleft=False)
    else:
        side.tick_params(axis="y", which="both", labelleft=False)
    return side
