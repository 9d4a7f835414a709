"""What the study modules share: the job table of a study folder (``collect``), the closed-loop
settling features of the predefined-time studies, and the plotting helpers of the study figures (lines by
strategy with failed runs on the top edge, one panel per path)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from ...engine.result import SimResult  # noqa: E402
from ...model.metrics import settle_time  # noqa: E402
from ...paper import STRATEGIES  # noqa: E402
from ...style import LINES, WIDTH, top_legend  # noqa: E402
from ..features import features, initial_period  # noqa: E402


@dataclass
class StudySummary:
    """What a study's ``summarize`` returns: its figure, its finding (every count computed from the table)
    and, for some studies, a per-cell summary table and a ledger row judged on the study."""

    figure: object
    finding: str
    summary: pd.DataFrame | None = None
    claim: dict | None = None  # a ledger row judged on this study: id, source, claim, verdict, evidence, test


def _swept_values(swept: dict) -> dict:
    """The job's swept values as table columns (lists as text, so that a column stays hashable)."""
    return {k: (str(e["value"]) if isinstance(e["value"], list) else e["value"]) for k, e in swept.items()}


S_TOL = 0.05  # |S| below which S has reached its surface: the default sat() boundary layer (T3's test too)


def pt_features(res: SimResult) -> dict:
    """Closed-loop settling against the predefined times: zeta (T2), e_x and e_theta after zeta (T1), S (T3)."""
    s = res.signals
    t = s["t"]
    tz = settle_time(t, s["zeta"], 1e-3)
    after = t >= tz
    t_ex = settle_time(t[after], np.maximum(np.abs(s["e_x"][after]), np.abs(s["e_theta"][after])), 1e-2) - tz
    dyn, kin = res.config["controller"]["dynamic"], res.config["controller"]["kinematic"]
    layer = S_TOL
    t_S = max(settle_time(t, s["S_v"], layer), settle_time(t, s["S_w"], layer))
    # the same two settling times over the initial transient only (before the disturbance window and, on
    # the square, the first corner, as claims.features measures t_pos): corners re-excite zeta and S
    pre = initial_period(t, res.config)
    t_S_pre = max(settle_time(t[pre], s["S_v"][pre], layer), settle_time(t[pre], s["S_w"][pre], layer))
    return {
        "t_zeta": tz,
        "t_ex_etheta_after_zeta": max(t_ex, 0.0),
        "t_S": t_S,
        "t_zeta_pre": settle_time(t[pre], s["zeta"][pre], 1e-3),
        "t_S_pre": t_S_pre,
        "T1": kin["T1"],
        "T2": kin["T2"],
        "T3": dyn["T3"],
    }


def collect(folder: Path) -> pd.DataFrame:
    """One row per job folder of a study: its swept values, status and features (failed: the reason);
    ``df.attrs["swept"]`` holds each swept key's default, unit and label as the sweep recorded them."""
    rows, keys = [], {}
    for job in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")):
        swept = {}
        if (job / "result.npz").exists():
            res = SimResult.load(job / "result.npz")
            swept = res.config.get("swept", {})
            row = {
                "job": job.name,
                "status": "ok",
                "reason": "",
                **_swept_values(swept),
                "trajectory_name": res.config["trajectory"]["name"],
                "strategy": res.config["controller"]["name"],
                "speed": res.config["speed"],
                "neso_on": res.config["neso"],
                **features(res),
            }
            if "zeta" in res.signals and res.config["controller"]["name"] == "proposed":
                row.update(pt_features(res))
            du = np.abs(np.diff(res.signals["u_r"])).sum()
            row["u_total_variation"] = float(du)
        elif (job / "failed.json").exists():
            f = json.loads((job / "failed.json").read_text())
            swept = f.get("swept", {})
            row = {
                "job": job.name,
                "status": "failed",
                "reason": f"{f['error']}: {f['reason']}",
                **_swept_values(swept),
            }
            for key, col in (("controller", "strategy"), ("trajectory", "trajectory_name")):
                if key in row:  # a swept strategy or path: the failed run is drawn where it belongs
                    row[col] = row[key]
        else:
            row = {"job": job.name, "status": "failed", "reason": "no result file (job did not finish)"}
        rows.append(row)
        for k, e in swept.items():
            keys.setdefault(k, {n: v for n, v in e.items() if n != "value"})
    df = pd.DataFrame(rows)
    df.attrs["swept"] = keys
    return df


METRIC_LABEL = {"RMS_xy": "RMS$_{xy}$ [m]", "RMS_theta": r"RMS$_\theta$ [rad]"}


def axis_label(key: str, df: pd.DataFrame) -> str:
    """The swept key's axis name with its unit, from its declaration (as the sweep recorded it)."""
    e = df.attrs.get("swept", {}).get(key, {})
    unit = e.get("unit", "")
    return e.get("label", key.split(".")[-1]) + (f" [{unit}]" if unit else "")


def default_of(key: str, df: pd.DataFrame):
    """The swept key's default (the config without overrides), None if it has none."""
    return df.attrs.get("swept", {}).get(key, {}).get("default")


def mark_failed(ax, xs, colour, label=None, row: int = 0, spacing: float = 0.045):
    """Failed runs at x positions xs as crosses on the top edge of ax, series ``row`` drawn ``spacing``
    (axes fraction) lower per row so that several series at one x stay apart."""
    ax.plot(
        xs,
        np.full(len(xs), 1.0 - spacing * row),
        ls="",
        marker="x",
        ms=5,
        color=colour,
        clip_on=False,
        transform=ax.get_xaxis_transform(),
        label=label,
    )


def lines(ax, df, x, y, by="strategy", logx=False):
    """One line per strategy over the ok rows of df; failed runs as crosses on the top edge at their x;
    the tested values as ticks; the default value dotted."""
    ok = df[df.status == "ok"] if "status" in df else df
    failed = df[df.status == "failed"] if "status" in df else df.iloc[:0]
    for c in STRATEGIES:
        d = ok[ok[by] == c].sort_values(x)
        label, colour, ls = LINES[c]
        if len(d):
            ax.plot(d[x], d[y], color=colour, linestyle=ls, marker="o", ms=3, label=label)
        bad = failed[failed[by] == c][x].dropna() if by in failed else []
        if len(bad):
            mark_failed(ax, bad, colour, f"{label.split(' (')[0]}: failed (diverged)")
    if logx:
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
    tested = sorted(v for v in df[x].dropna().unique() if np.isfinite(v))
    if 1 < len(tested) <= 8:
        ax.set_xticks(tested, [f"{v:g}" for v in tested])
    d0 = default_of(x, df)
    if isinstance(d0, (int, float)) and np.isfinite(d0):
        ax.axvline(d0, color="black", lw=0.6, ls=":", label="default")
    ax.set_xlabel(axis_label(x, df))
    ax.set_ylabel(METRIC_LABEL.get(y, y))


def panels(n, height=2.3):
    fig, axes = plt.subplots(1, n, figsize=(WIDTH, height), layout="constrained", squeeze=False)
    return fig, axes[0]


def by_param(df, param, label=None, logx=False, metric="RMS_xy", fixed=""):
    """One panel per path; ``fixed`` (the study's fixed conditions) goes into the titles."""
    trajs = sorted(df[df.status == "ok"].trajectory_name.unique())
    fig, ax = panels(len(trajs))
    for a, traj in zip(ax, trajs):
        lines(a, df[df.trajectory_name == traj], param, metric, logx=logx)
        a.set_title(traj)
        if label:
            a.set_xlabel(label)
    top_legend(fig, list(ax), ncol=4)
    if fixed:
        fig.suptitle(f"fixed: {fixed}", fontsize=7, y=-0.02, va="top")
    return fig


FAILED_SHOWN = 10  # failed jobs listed in a study's REPORT section (all are in its CSV)


def seconds(t: float) -> str:
    return "never settled" if math.isinf(t) else f"{t:.2f} s"


def of_each(sizes: pd.Series, noun: str = "") -> str:
    """'of 12 each' (or '32 runs each') when every group has the same size, else the range."""
    lo, hi = int(sizes.min()), int(sizes.max())
    if noun:
        return f"{lo} {noun} each" if lo == hi else f"{lo}-{hi} {noun} each"
    return f"of {lo} each" if lo == hi else f"of {lo}-{hi} each"


def generic_summary(df: pd.DataFrame) -> StudySummary:
    """A study without a module of its own: RMS_xy against its first swept numeric key, one panel per path."""
    swept = [c for c in df.columns if "." in c and pd.api.types.is_numeric_dtype(df[c])]
    key = swept[0]
    fig = by_param(df, key, logx=bool((df[key] > 0).all() and df[key].max() / df[key].min() > 20))
    ok = df[df.status == "ok"]
    best = ok.loc[ok.groupby(["trajectory_name", "strategy"]).RMS_xy.idxmin()]
    text = (
        f"Lowest RMS_xy over {key}: "
        + ", ".join(f"{r.trajectory_name} {r.strategy} at {r[key]:g}" for _, r in best.iterrows())
        + f". {int((df.status == 'failed').sum())} jobs failed."
    )
    return StudySummary(fig, text)
