"""Tabulate a sweep folder: every job's swept values, status and metrics, as a CSV and a printed table;
optionally one metric against one swept key, a line per strategy and a panel per path.

    python -m replication simulate -m controller.kinematic.T2=0.5,1,2,4 trajectory=circle,square out_dir=results/t2
    python -m replication summarize results/t2                        # table; results/t2/summary.csv
    python -m replication summarize results/t2 --plot RMS_xy controller.kinematic.T2
                                                                      # + results/t2/summary_RMS_xy.{pdf,png}

Reads every job folder (``result.npz`` or ``failed.json``; a folder with neither is listed as a job that
did not finish) as the study aggregation does (analysis/studies/common.py collect): the CSV has every
feature of the claims ledger; the printed table the swept keys, path, strategy, RMS_xy, RMS_theta and,
for a failed job, its reason.  Reads files only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from ..analysis.studies.common import collect  # noqa: E402
from ..analysis.studies.plotting import by_param  # noqa: E402
from ..outputs import save_figure, write_text  # noqa: E402
from ..style import STYLE  # noqa: E402

SHOWN = ["trajectory_name", "strategy", "status", "RMS_xy", "RMS_theta"]


def table(folder: str | Path) -> pd.DataFrame:
    """One row per job of ``folder``: its swept values first, then what collect() reads."""
    folder = Path(folder)
    if not folder.is_dir():
        raise SystemExit(f"error: {folder} is not a folder (give a sweep's folder, e.g. results/ablations/eps)")
    df = collect(folder)
    if df.empty:
        raise SystemExit(f"error: {folder} holds no job folders (result.npz or failed.json in a sub-folder)")
    keys = [k for k in df.attrs.get("swept", {}) if k in df]
    return df[keys + [c for c in df.columns if c not in keys]]


def printed(df: pd.DataFrame) -> str:
    """The table as text: the keys that vary (path and controller as the columns trajectory_name and
    strategy), status, the two RMS metrics, a failure's reason; the keys set alike for all jobs above it."""
    keys = [k for k in df.attrs.get("swept", {}) if k in df]
    fixed = [k for k in keys if df[k].astype(str).nunique() == 1]
    varying = [k for k in keys if k not in fixed and k not in ("trajectory", "controller")]
    out = df[varying + [c for c in SHOWN if c in df]].copy()
    if (df.status != "ok").any():
        out["reason"] = df["reason"].fillna("").str.slice(0, 60)
    head = f"set for every job: {', '.join(f'{k}={df[k].iloc[0]}' for k in fixed)}\n" if fixed else ""
    return head + out.to_string(index=False, float_format=lambda v: f"{v:.5g}")


def plot(df: pd.DataFrame, metric: str, key: str):
    """``metric`` against swept ``key``: a line per strategy (failed jobs on the top edge), a panel per path."""
    for name, what in ((metric, "metric"), (key, "swept key")):
        if name not in df:
            choices = [c for c in df.columns if c not in ("job", "status", "reason")]
            raise SystemExit(f"error: no {what} {name!r} in the table; columns: {', '.join(choices)}")
    if not pd.api.types.is_numeric_dtype(df[key]):
        raise SystemExit(f"error: the swept key {key!r} is not numeric; plot against a numeric key")
    return by_param(df, key, metric=metric)[0]


def main(argv: list[str] | None = None) -> int:
    """Exit status 0, or 2 with one line on bad input (README: exit statuses)."""
    try:
        return _main(argv)
    except SystemExit as exc:
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
            return 2
        raise


def _main(argv: list[str] | None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="a sweep's folder (hydra.sweep.dir), e.g. results/ablations/eps")
    ap.add_argument("--csv", help="the table's file (default: <folder>/summary.csv)")
    ap.add_argument("--plot", nargs=2, metavar=("METRIC", "KEY"), help="draw METRIC against the swept KEY")
    ap.add_argument("--out", help="the figure's stem (default: <folder>/summary_<METRIC>)")
    a = ap.parse_args(argv)
    df = table(a.folder)
    csv = Path(a.csv or Path(a.folder) / "summary.csv")
    write_text(csv, df.to_csv(index=False, float_format="%.6g"))
    print(printed(df))
    print(f"{len(df)} jobs, {int((df.status != 'ok').sum())} failed; every feature of every job: {csv}")
    if a.plot:
        metric, key = a.plot
        with plt.rc_context(STYLE):
            fig = plot(df, metric, key)
            files = save_figure(fig, a.out or Path(a.folder) / f"summary_{metric}")
            plt.close(fig)
        print("figure: " + " ".join(str(f) for f in files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
