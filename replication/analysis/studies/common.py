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
import yaml  # noqa: E402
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


def _value(text: str):
    """An override's value as Hydra reads it: numbers (inf included), booleans, strings; lists as text."""
    v = yaml.safe_load(text)
    if isinstance(v, str):
        try:
            return float(v)  # "inf", "1e-3": YAML 1.1 reads these as strings
        except ValueError:
            return v
    return str(v) if isinstance(v, list) else v


def parse_overrides(overrides: list[str]) -> dict:
    return {o.lstrip("+").split("=", 1)[0]: _value(o.split("=", 1)[1]) for o in overrides}


def pt_features(res: SimResult) -> dict:
    """Closed-loop settling against the predefined times: zeta (T2), e_x and e_theta after zeta (T1), S (T3)."""
    s = res.signals
    t = s["t"]
    tz = settle_time(t, s["zeta"], 1e-3)
    after = t >= tz
    t_ex = settle_time(t[after], np.maximum(np.abs(s["e_x"][after]), np.abs(s["e_theta"][after])), 1e-2) - tz
    t_S = max(settle_time(t, s["S_v"], 0.05), settle_time(t, s["S_w"], 0.05))
    # the same two settling times over the initial transient only (before the disturbance window and, on
    # the square, the first corner, as claims.features measures t_pos): corners re-excite zeta and S
    pre = initial_period(t, res.config)
    t_S_pre = max(settle_time(t[pre], s["S_v"][pre], 0.05), settle_time(t[pre], s["S_w"][pre], 0.05))
    return {
        "t_zeta": tz,
        "t_ex_etheta_after_zeta": max(t_ex, 0.0),
        "t_S": t_S,
        "t_zeta_pre": settle_time(t[pre], s["zeta"][pre], 1e-3),
        "t_S_pre": t_S_pre,
    }


def collect(folder: Path) -> pd.DataFrame:
    rows = []
    for job in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if (job / "result.npz").exists():
            res = SimResult.load(job / "result.npz")
            row = {
                "job": job.name,
                "status": "ok",
                "reason": "",
                **parse_overrides(res.config.get("overrides", [])),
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
            row = {
                "job": job.name,
                "status": "failed",
                "reason": f"{f['error']}: {f['reason']}",
                **parse_overrides(f["overrides"]),
            }
            for key, col in (("controller", "strategy"), ("trajectory", "trajectory_name")):
                if key in row:  # a swept strategy or path: the failed run is drawn where it belongs
                    row[col] = row[key]
        else:
            row = {"job": job.name, "status": "failed", "reason": "no result file (job did not finish)"}
        rows.append(row)
    return pd.DataFrame(rows)


SYMBOL = {  # axis names of the swept keys (the unit comes from the parameter's declaration)
    "controller.kinematic.eps": "$\\varepsilon$",
    "observer.omega0": "$\\omega_0$",
    "controller.dynamic.sat_layer": "sat() layer $\\phi$",
    "sim.step": "step $h$",
    "sim.u_max": "voltage limit $u_{max}$",
    "mismatch.m_factor": "$m_{true}/m$",
    "mismatch.I_factor": "$I_{true}/I$",
    "reading.edot_floor": "floor of $|\\dot e|$",
}
METRIC_LABEL = {"RMS_xy": "RMS$_{xy}$ [m]", "RMS_theta": r"RMS$_\theta$ [rad]"}


def axis_label(key: str) -> str:
    from ...engine.params import unit_of

    unit = unit_of(key)
    return SYMBOL.get(key, key.split(".")[-1]) + (f" [{unit}]" if unit else "")


def default_of(key: str):
    """The swept key's default (the config without overrides), None if it has none."""
    from omegaconf import OmegaConf

    from ...running.compose import compose_all

    return OmegaConf.select(compose_all([[]])[0], key, default=None)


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
    d0 = default_of(x)
    if isinstance(d0, (int, float)) and np.isfinite(d0):
        ax.axvline(d0, color="black", lw=0.6, ls=":", label="default")
    ax.set_xlabel(axis_label(x))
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
