"""Tabulate a sweep folder: every job's swept values, status and metrics, as a CSV and a printed table;
optionally one metric against one swept key, a line per controller and a panel per path.

    python -m replication simulate -m controller.kinematic.T2=0.5,1,2,4 trajectory=circle,square out_dir=results/t2
    python -m replication summarize results/t2                        # table; results/t2/summary.csv
    python -m replication summarize results/t2 --plot RMS_xy controller.kinematic.T2
                                                                      # + results/t2/summary_RMS_xy.{pdf,png}

Reads every job folder (``result.npz`` or ``failed.json``; a folder with neither is listed as a job that
did not finish) as the study aggregation does (analysis/studies/common.py collect): the CSV has every
feature of the claims ledger; the printed table the swept keys, path, strategy, RMS_xy, RMS_theta and,
for a failed job, its reason.  The folder is checked against what its last sweep asked (the sweep's
record, jobs.json, engine/result.py): jobs without an outcome, folders that are no job of that sweep (an
earlier sweep into the same out_dir, a single run) are warned about, and the jobs' column ``asked`` says
which is which.  A key is "set for every job" only if every job sets it to one value; a key only some jobs
set is a column.  The plot draws a line per controller found (and, when another key than the plotted one
varies, a line per value of it, by marker), a panel per path.  Reads files only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..analysis.studies.common import collect  # noqa: E402
from ..analysis.studies.plotting import METRIC_LABEL, axis_label, default_of, failure_strip, grid  # noqa: E402
from ..engine.result import asked, recorded_overrides  # noqa: E402
from ..outputs import exit_status, save_figure, write_text  # noqa: E402
from ..paper import STRATEGIES  # noqa: E402
from ..style import DEFAULT, FACTOR_MARKERS, INK, LINES, STYLE, top_legend  # noqa: E402
from ..style import plot as line  # noqa: E402

SHOWN = ["trajectory_name", "strategy", "status", "RMS_xy", "RMS_theta"]
GROUPS = ("trajectory", "controller")  # swept groups shown as the columns trajectory_name and strategy


def table(folder: str | Path) -> pd.DataFrame:
    """One row per job of ``folder``: its swept values first, then what collect() reads, then ``asked``
    (whether the job is one of the folder's last sweep; all True without a sweep record).
    ``df.attrs["asked"]`` is the folder's check against its record (engine/result.py Asked), or None."""
    folder = Path(folder)
    if not folder.is_dir():
        raise SystemExit(f"error: {folder} is not a folder (give a sweep's folder, e.g. results/ablations/eps)")
    df = collect(folder)
    if df.empty:
        raise SystemExit(f"error: {folder} holds no job folders (result.npz or failed.json in a sub-folder)")
    check = asked(folder)
    if check is not None:
        want = {frozenset(j) for j in check.record["jobs"]}
        df["asked"] = [recorded_overrides(folder / job) in want for job in df.job]
    else:
        df["asked"] = True
    keys = [k for k in df.attrs.get("swept", {}) if k in df]
    out = df[keys + [c for c in df.columns if c not in keys]]
    out.attrs = {**df.attrs, "asked": check}
    return out


def fixed_keys(df: pd.DataFrame) -> list[str]:
    """The swept keys every job sets, to one value (a key a job lacks is not fixed: NaN is a value here)."""
    keys = [k for k in df.attrs.get("swept", {}) if k in df]
    return [k for k in keys if df[k].notna().all() and df[k].astype(str).nunique(dropna=False) == 1]


def varying_keys(df: pd.DataFrame) -> list[str]:
    """The swept keys that are not fixed, the groups shown as path and strategy left out."""
    fixed = fixed_keys(df)
    return [k for k in df.attrs.get("swept", {}) if k in df and k not in fixed and k not in GROUPS]


def printed(df: pd.DataFrame) -> str:
    """The table as text: the keys that vary (path and controller as the columns trajectory_name and
    strategy), status, the two RMS metrics, a failure's reason, whether the job was asked (when not every
    one was); the keys set alike for all jobs above it."""
    fixed = fixed_keys(df)
    out = df[varying_keys(df) + [c for c in SHOWN if c in df]].copy()
    if (df.status != "ok").any():
        out["reason"] = df["reason"].fillna("").astype(str).str.slice(0, 60)
    if not df.asked.all():
        out["asked"] = df.asked
    head = f"set for every job: {', '.join(f'{k}={df[k].iloc[0]}' for k in fixed)}\n" if fixed else ""
    return head + out.to_string(index=False, float_format=lambda v: f"{v:.5g}", na_rep="-")


def controllers(df: pd.DataFrame) -> list[str]:
    """The controllers of the table: the paper's first, in its order, then the others by name."""
    found = set(df.strategy.dropna()) if "strategy" in df else set()
    return [c for c in STRATEGIES if c in found] + sorted(found - set(STRATEGIES))


def plot(df: pd.DataFrame, metric: str, key: str):
    """``metric`` against swept ``key``: a panel per path, a line per controller found and per value of the
    other varying keys (by marker, named in the legend), failed jobs as crosses in the strip above."""
    for name, what in ((metric, "metric"), (key, "swept key")):
        if name not in df:
            choices = [c for c in df.columns if c not in ("job", "status", "reason", "asked")]
            raise SystemExit(f"error: no {what} {name!r} in the table; columns: {', '.join(choices)}")
    if not pd.api.types.is_numeric_dtype(df[key]):
        raise SystemExit(f"error: the swept key {key!r} is not numeric; plot against a numeric key")
    who = controllers(df)
    unknown = [c for c in who if c not in LINES]
    if unknown:
        raise SystemExit(
            f"error: controller {unknown[0]} of the table is not in conf/controller/ (no line style): summarize "
            "the folder from the tree that ran it"
        )
    others = [k for k in varying_keys(df) if k != key]
    levels = (
        list(df[others].drop_duplicates().sort_values(others).itertuples(index=False, name=None)) if others else [()]
    )
    paths = sorted(df.trajectory_name.dropna().unique())
    fig, ax, strips = grid(1, len(paths), 2.6)
    for j, path in enumerate(paths):
        d = df[df.trajectory_name == path]
        ok, failed = d[d.status == "ok"], d[d.status != "ok"]
        for c in who:
            for m, level in enumerate(levels):
                sel = ok[ok.strategy == c]
                for k, v in zip(others, level):
                    sel = sel[sel[k].isna()] if pd.isna(v) else sel[sel[k] == v]
                if len(sel):
                    sel = sel.sort_values(key)
                    line(ax[0, j], sel[key], sel[metric], c, marker=FACTOR_MARKERS[m % len(FACTOR_MARKERS)], ms=3)
        failure_strip(
            strips[0, j], {c: list(failed[failed.strategy == c][key].dropna()) for c in who}, first=j == 0, rows=who
        )
        strips[0, j].set_title(path)
        tested = sorted(v for v in d[key].dropna().unique() if np.isfinite(v))
        if 1 < len(tested) <= 8:
            ax[0, j].set_xticks(tested, [f"{v:g}" for v in tested])
        d0 = default_of(key, df)
        if isinstance(d0, (int, float)) and np.isfinite(d0):
            ax[0, j].axvline(d0, **DEFAULT, label="default")
        ax[0, j].set_xlabel(axis_label(key, df))
        ax[0, j].set_ylabel(METRIC_LABEL.get(metric, metric))
    if others:  # the other keys' values by marker, in ink: a key is never a colour
        for m, level in enumerate(levels):
            text = ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(others, level))
            ax[0, 0].plot([], [], ls="", color=INK, marker=FACTOR_MARKERS[m % len(FACTOR_MARKERS)], ms=3, label=text)
    top_legend(fig, list(ax.flat) + list(strips.flat), ncol=4)
    return fig


def warnings(df: pd.DataFrame, folder: Path) -> list[str]:
    """What the table does not show by itself: the folder against what its last sweep asked."""
    check = df.attrs.get("asked")
    if check is None:
        return [f"{folder} has no sweep record (jobs.json): not checked against what was asked"]
    return check.problems()


def main(argv: list[str] | None = None) -> int:
    """Exit status 0, or 2 with one line on bad input (README: exit statuses)."""
    return exit_status(lambda: _main(argv), "use --csv and --out in a writable folder")


def _main(argv: list[str] | None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="a sweep's folder (hydra.sweep.dir), e.g. results/ablations/eps")
    ap.add_argument("--csv", help="the table's file (default: <folder>/summary.csv)")
    ap.add_argument("--plot", nargs=2, metavar=("METRIC", "KEY"), help="draw METRIC against the swept KEY")
    ap.add_argument("--out", help="the figure's stem (default: <folder>/summary_<METRIC>)")
    a = ap.parse_args(argv)
    df = table(a.folder)
    fig = None
    if a.plot:
        with plt.rc_context(STYLE):
            fig = plot(df, *a.plot)  # bad arguments stop here, before any file is written
    csv = Path(a.csv or Path(a.folder) / "summary.csv")
    write_text(csv, df.to_csv(index=False, float_format="%.6g"))
    print(printed(df))
    check = df.attrs.get("asked")
    of = f" (of {len(check.record['jobs'])} asked)" if check is not None else ""
    print(f"{len(df)} jobs{of}, {int((df.status != 'ok').sum())} failed; every feature of every job: {csv}")
    for w in warnings(df, Path(a.folder)):
        print(f"warning: {w}", file=sys.stderr)
    if fig is not None:
        with plt.rc_context(STYLE):
            files = save_figure(fig, a.out or Path(a.folder) / f"summary_{a.plot[0]}")
        plt.close(fig)
        print("figure: " + " ".join(str(f) for f in files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
