"""Aggregate a multirun study folder into one tidy table, its figure and its REPORT.md section.

    python -m replication.aggregate STUDY [--root results/ablations]

Reads every job folder of ``results/ablations/STUDY/``: ``result.npz`` (metrics, config and the job's
overrides) or ``failed.json`` (a job that failed: its error and reason; it is listed, never dropped).
Writes ``results/ablations/STUDY.csv`` (one row per job), ``figures/ablations/STUDY.{pdf,png}`` and
``results/ablations/STUDY.md`` (the generated REPORT.md section with its verdict).  Reads files only.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import yaml  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from .catalog import STRATEGIES, studies  # noqa: E402
from .claims import features, initial_period  # noqa: E402
from .metrics import settle_time  # noqa: E402
from .outputs import save_figure, write_text  # noqa: E402
from .result import SimResult  # noqa: E402
from .style import LINES, STYLE, WIDTH, top_legend  # noqa: E402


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


# ------------------------------------------------------------------------- per-study figure + text
@dataclass
class StudySummary:
    """What a study handler returns: its figure, its finding (every count computed from the table) and,
    for some studies, a per-cell summary table."""

    figure: object
    finding: str
    summary: pd.DataFrame | None = None
    claim: dict | None = None  # a ledger row judged on this study: id, source, claim, verdict, evidence, test


HANDLERS: dict[str, Callable[[pd.DataFrame], StudySummary]] = {}


def handler(name: str):
    """Register the aggregation of study ``name`` (conf/study/<name>.yaml)."""

    def deco(fn):
        HANDLERS[name] = fn
        return fn

    return deco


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
    from .params import unit_of

    unit = unit_of(key)
    return SYMBOL.get(key, key.split(".")[-1]) + (f" [{unit}]" if unit else "")


def default_of(key: str):
    """The swept key's default (the config without overrides), None if it has none."""
    from omegaconf import OmegaConf

    from .compose import compose_all

    return OmegaConf.select(compose_all([[]])[0], key, default=None)


def _mark_failed(ax, xs, colour, label=None, row: int = 0, spacing: float = 0.045):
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


def _lines(ax, df, x, y, by="strategy", logx=False):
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
            _mark_failed(ax, bad, colour, f"{label.split(' (')[0]}: failed (diverged)")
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


def _panels(n, height=2.3):
    fig, axes = plt.subplots(1, n, figsize=(WIDTH, height), layout="constrained", squeeze=False)
    return fig, axes[0]


@handler("predefined_times")
def study_predefined_times(df):
    ok = df[df.status == "ok"]
    fig, ax = _panels(3)
    for a, col, bound, name in (
        (ax[0], "t_zeta", "controller.kinematic.T2", "zeta (T2)"),
        (ax[1], "t_ex_etheta_after_zeta", "controller.kinematic.T1", "e_x, e_theta after zeta (T1)"),
        (ax[2], "t_S", "controller.dynamic.T3", "S (T3)"),
    ):
        a.scatter(ok[bound], ok[col], s=8, color=LINES["proposed"][1])
        lim = [0, ok[bound].max() * 1.1]
        a.plot(lim, lim, color="black", ls=":", label="bound = T")
        a.set_xlabel(f"{bound.split('.')[-1]} [s]")
        a.set_ylabel("measured settling [s]")
        a.set_title(name)
    ax[0].legend(frameon=False)
    parts, met = [], {}
    for key, name, col, bound in (
        ("T2", "zeta before T2", "t_zeta", "controller.kinematic.T2"),
        ("T3", "S in its 0.05 layer before T3", "t_S", "controller.dynamic.T3"),
        ("T1", "e_x, e_theta within 1e-2 by T1 after zeta", "t_ex_etheta_after_zeta", "controller.kinematic.T1"),
    ):
        share = ok.groupby(bound).apply(lambda g, col=col: float((g[col] <= g.name).mean()), include_groups=False)
        per = ok.groupby(bound).apply(
            lambda g, col=col: f"{int((g[col] <= g.name).sum())}/{len(g)} (worst {_seconds(g[col].max())})",
            include_groups=False,
        )
        parts.append(f"{name}: " + ", ".join(f"T = {k:g}: {v}" for k, v in per.items()))
        met[key] = share
    t2 = met["T2"]
    t2_text = (
        "The kinematic bound T2 is met only when T2 leaves room for the velocity loop (T3) and the command filter"
        if (t2 == 1).any() and (t2 < 1).any()
        else (
            "The kinematic bound T2 is met for every T2" if (t2 == 1).all() else "The kinematic bound T2 is never met"
        )
    )
    t3_text = (
        "T3 is met everywhere"
        if (met["T3"] == 1).all()
        else f"T3 is missed in {int((ok.t_S > ok['controller.dynamic.T3']).sum())}/{len(ok)} runs"
    )
    t1_text = (
        "T1 is not a bound on e_x, e_theta (see section 6)"
        if (met["T1"] < 1).any()
        else "e_x, e_theta meet T1 after zeta in every run"
    )
    poses = ok["trajectory.initial_pose"].nunique()
    text = (
        f"In the closed loop (filtered commands, real velocity dynamics, {poses} initial poses): "
        + "; ".join(parts)
        + f". {t2_text}; {t3_text}; {t1_text}."
    )
    return StudySummary(fig, text)


def _by_param(df, param, label=None, logx=False, metric="RMS_xy", fixed=""):
    """One panel per path; ``fixed`` (the study's fixed conditions) goes into the titles."""
    trajs = sorted(df[df.status == "ok"].trajectory_name.unique())
    fig, ax = _panels(len(trajs))
    for a, traj in zip(ax, trajs):
        _lines(a, df[df.trajectory_name == traj], param, metric, logx=logx)
        a.set_title(traj)
        if label:
            a.set_xlabel(label)
    top_legend(fig, list(ax), ncol=4)
    if fixed:
        fig.suptitle(f"fixed: {fixed}", fontsize=7, y=-0.02, va="top")
    return fig


@handler("eps")
def study_eps(df):
    fig = _by_param(df, "controller.kinematic.eps", fixed="proposed, 0.5 m/s, NESO on")
    ok = df[df.status == "ok"]
    best = ok.loc[ok.groupby("trajectory_name").RMS_xy.idxmin()][
        ["trajectory_name", "controller.kinematic.eps", "RMS_xy"]
    ]
    text = (
        "Lowest RMS_xy at epsilon = "
        + ", ".join(f"{r.trajectory_name}: {r._2}" for r in best.itertuples())
        + " (Table 2: 0.5)."
    )
    return StudySummary(fig, text)


@handler("omega0")
def study_omega0(df):
    fig = _by_param(df, "observer.omega0", logx=True, fixed="force disturbance, NESO on")
    ok = df[df.status == "ok"]
    g = ok.groupby(["strategy", "observer.omega0"]).RMS_xy.mean().unstack()
    failed = df[df.status == "failed"].groupby("observer.omega0").size()
    text = (
        "Under the force reading, mean RMS_xy (circle, square) by omega0: "
        + "; ".join(f"{c} " + ", ".join(f"{w:g}: {v:.3f}" for w, v in g.loc[c].items()) for c in g.index)
        + ". Failed (diverged) "
        "jobs by omega0: " + (", ".join(f"{w:g}: {n}" for w, n in failed.items()) or "none") + "."
    )
    return StudySummary(fig, text)


@handler("sat_layer")
def study_sat_layer(df):
    ok = df[df.status == "ok"]
    fig, ax = _panels(2)
    for traj, mk in zip(sorted(ok.trajectory_name.unique()), "os^"):
        d = ok[ok.trajectory_name == traj].sort_values("controller.dynamic.sat_layer")
        x = d["controller.dynamic.sat_layer"].replace(0.0, 1e-3)
        ax[0].plot(x, d.RMS_xy, marker=mk, label=traj)
        ax[1].plot(x, d.u_total_variation, marker=mk, label=traj)
    for a, y in zip(ax, ("RMS_xy [m]", "total variation of u_r [V]")):
        a.set_xscale("log")
        a.xaxis.set_minor_formatter(NullFormatter())
        a.set_xlabel("sat layer (0 plotted at 1e-3)")
        a.set_ylabel(y)
    ax[0].legend(frameon=False)
    g = ok.groupby("controller.dynamic.sat_layer")[["RMS_xy", "u_total_variation"]].mean()
    text = (
        "Mean over the paths: "
        + "; ".join(
            f"layer {k:g}: RMS_xy {r.RMS_xy:.4f} m, TV(u_r) {r.u_total_variation:.0f} V" for k, r in g.iterrows()
        )
        + "."
    )
    return StudySummary(fig, text)


@handler("step")
def study_step(df):
    fig = _by_param(df, "sim.step", logx=True, fixed="top speed, NESO on")
    failed = df[df.status == "failed"]
    text = (
        f"{len(failed)} of {len(df)} jobs failed (listed with their reason in the table); "
        + (
            "; ".join(
                f"{r['controller'] if 'controller' in r else '?'} {r.get('trajectory', '')} at h = {r['sim.step']:g}"
                for _, r in failed.iterrows()
            )
            or "none"
        )
        + "."
    )
    return StudySummary(fig, text)


DEGRADE = 2.0  # a digital run "stops tracking" when it diverges or its RMS_xy exceeds DEGRADE x the reference


@handler("digital")
def study_digital(df):
    """Worst RMS_xy over the three paths relative to each strategy's 10 kHz run with exact sensing, measured
    dV/dt and no voltage limit (within 0.6 % of the continuous controller), against the sample rate; one
    panel per (sensing, voltage limit) row and dV/dt source column; crosses: a path diverged."""
    ts, src, um = "digital.sample_time", "digital.dvdt_source", "sim.u_max"
    df = df.copy()
    df["rate"] = 1.0 / df[ts]
    ok = df[df.status == "ok"]
    base = (ok[ts] == ok[ts].min()) & (ok[src] == "measured") & (ok.sensing == "ideal") & (ok[um] == math.inf)
    ref = ok[base].set_index(["strategy", "trajectory_name"]).RMS_xy
    rows = [(sen, lim) for sen in ("ideal", "qbot2") for lim in (math.inf, 12.0)]
    sources = ["measured", "neso", "difference"]
    fig, axes = plt.subplots(len(rows), 3, figsize=(WIDTH, 7.6), layout="constrained", sharex=True, sharey=True)
    tracks = {}  # (sensing, limit, source, strategy) -> lowest rate [Hz] down to which every path tracks
    for i, (sen, lim) in enumerate(rows):
        for j, so in enumerate(sources):
            a = axes[i, j]
            first = (i, j) == (0, 0)
            for c in STRATEGIES:
                d = df[(df.sensing == sen) & (df[um] == lim) & (df[src] == so) & (df.controller == c)]
                worst, failed_at = {}, []
                for rate, g in d.groupby("rate"):
                    good = g[g.status == "ok"]
                    if len(good) < len(g):
                        failed_at.append(rate)
                    else:
                        worst[rate] = max(r.RMS_xy / ref[(c, r.trajectory_name)] for r in good.itertuples())
                label, colour, ls = LINES[c]
                x = sorted(worst)
                a.plot(x, [worst[r] for r in x], color=colour, ls=ls, marker="o", ms=3, label=label if first else None)
                label_failed = f"{label.split(' (')[0]}: a path diverged" if first else None
                _mark_failed(a, failed_at, colour, label_failed, row=STRATEGIES.index(c))
                ok_rates = []
                for r in sorted(d["rate"].unique(), reverse=True):  # from the fastest down, to the first failure
                    if r in worst and worst[r] <= DEGRADE:
                        ok_rates.append(r)
                    else:
                        break
                tracks[sen, lim, so, c] = min(ok_rates) if ok_rates else None
            a.axhline(DEGRADE, color="black", lw=0.6, ls=":", label=f"{DEGRADE:g}x: stops tracking" if first else None)
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_title(f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt: {so}", fontsize=7)
            if i == len(rows) - 1:
                a.set_xlabel("controller sample rate [Hz]")
            if j == 0:
                a.set_ylabel("worst RMS$_{xy}$ / reference")
    rates = sorted(df["rate"].unique())
    for a in axes.flat:
        a.set_xticks(rates, [f"{r:g}" for r in rates])
        a.xaxis.set_minor_formatter(NullFormatter())
    top_legend(fig, list(axes.flat), ncol=4)
    fig.suptitle(
        "three paths at the middle speed, NESO on, plant integrated at 1e-4 s; reference: the strategy's 10 kHz run "
        "with exact sensing, measured dV/dt, no limit",
        fontsize=7,
        y=-0.01,
        va="top",
    )
    fmt = lambda r: "never (not even 10 kHz)" if r is None else f"{r:g} Hz"  # noqa: E731
    parts = [
        f"{sen} sensing, {'no limit' if lim == math.inf else f'+-{lim:g} V'}, dV/dt {so}: "
        + ", ".join(f"{c} {fmt(tracks[sen, lim, so, c])}" for c in STRATEGIES)
        for sen, lim in rows
        for so in sources
    ]
    prop = ok[(ok.controller == "proposed") & (ok.sensing == "ideal") & (ok[um] == math.inf)]
    bounds = []
    for col, bound, name in (
        ("t_zeta_pre", 2.0, "T2 = 2 s (zeta below 1e-3 m)"),
        ("t_S_pre", 0.5, "T3 = 0.5 s (S in its layer)"),
    ):
        for so, g in prop.groupby(src):
            held = [r for r, gg in g.groupby("rate") if len(gg) == 3 and bool((gg[col] <= bound).all())]
            bounds.append(
                f"{name}, dV/dt {so}: "
                + (", ".join(f"{r:g}" for r in sorted(held, reverse=True)) + " Hz" if held else "at no rate")
            )
    text = (
        f"Lowest sample rate down to which a strategy tracks on all three paths (no divergence, worst RMS_xy <= "
        f"{DEGRADE:g}x its reference): " + "; ".join(parts) + ". Predefined-time bounds over the initial transient "
        "(exact sensing, no limit), rates at which every path of the proposed law meets them: "
        + "; ".join(bounds)
        + "."
    )
    return StudySummary(fig, text)


@handler("edot_floor")
def study_edot_floor(df):
    """Peak |u| and RMS_xy against the floor; one line per (placement, exponents, step); rejected jobs
    (the floor's gain too fast for the step) drawn as crosses on the bottom edge."""
    floor, step = "reading.edot_floor", "sim.step"
    fig, ax = _panels(2, height=2.6)
    colours = {("proof", "table2"): LINES["proposed"][1], ("proof", "remark4"): LINES["group1"][1]}
    colours |= {("nonsingular", "table2"): "#6a9f58", ("nonsingular", "remark4"): LINES["group2"][1]}
    circ = df[df.trajectory == "circle"]
    ok, failed = circ[circ.status == "ok"], circ[circ.status == "failed"]
    for (reach, ex, h), d in ok.groupby(["reading.reaching", "exponents", step]):
        d = d.sort_values(floor)
        kw = dict(color=colours[reach, ex], ls="-" if h == 1e-3 else ":", marker="o", ms=3)
        label = f"{reach}, {'Table 2' if ex == 'table2' else 'Remark 4'} p1, q1, h = {h:g} s"
        ax[0].plot(d[floor], d.u_peak, label=label, **kw)
        ax[1].plot(d[floor], d.RMS_xy, **kw)
    for a, y in zip(ax, ("peak |u| over the run [V]", "RMS_xy [m]")):
        a.set_xscale("log")
        a.set_xticks(sorted(df[floor].dropna().unique()))
        a.xaxis.set_minor_formatter(NullFormatter())
        a.axvline(1e-3, color="black", lw=0.5, ls="--")
        a.set_xlabel("edot_floor [m/s^2] (dashed: default 1e-3)")
        a.set_ylabel(y)
        for _, r in failed.iterrows():
            a.plot(r[floor], 0, marker="x", color="red", ms=6, clip_on=False, transform=a.get_xaxis_transform())
    ax[0].set_yscale("log")
    ax[0].set_title("circle, 0.5 m/s (x: rejected, gain x step >= 1)")
    ax[1].set_title("circle, 0.5 m/s")
    top_legend(fig, ax[0], ncol=2)
    u = ok.pivot_table(index=["reading.reaching", "exponents", step], columns=floor, values="u_peak")
    default = u.loc[("proof", "table2", 1e-3)]
    coarse = u.loc[("proof", "table2", 2.5e-4)]
    flat = {k: float(r.max() / r.min() - 1) for k, r in u.iterrows() if k[0] == "nonsingular" or k[1] == "remark4"}
    rejected = failed.groupby(step)[floor].apply(lambda x: sorted(set(x))).to_dict()
    smallest = default.dropna().index[0]  # the smallest floor the default step accepts
    grows = default[smallest] > 1.2 * default.iloc[-1]
    steps_differ = abs(default[smallest] / coarse[smallest] - 1) > 0.1
    evidence = (
        "reaching = proof with Table 2's q1 = 1.4 (the default): circle peak |u| "
        + ", ".join(f"{v:.3g} V at floor {k:g}" for k, v in default.dropna().items())
        + f" (h = 1e-3 s); at floor {smallest:g} it is {coarse[smallest]:.3g} V with h = 2.5e-4 s (step-dependent); "
        "floors rejected by the step check: "
        + "; ".join(f"h = {h:g} s: {', '.join(f'{x:g}' for x in v)}" for h, v in rejected.items())
        + f". Nonsingular placement or Remark 4's q1 = 0.5: peak |u| changes by at most "
        f"{100 * max(flat.values()):.2g} % over the floors"
    )
    text = (
        evidence
        + ". RMS_xy of the default: "
        + ", ".join(
            f"{v:.5f} m at {k:g}"
            for k, v in ok[(ok["reading.reaching"] == "proof") & (ok.exponents == "table2") & (ok[step] == 1e-3)]
            .set_index(floor)
            .RMS_xy.sort_index()
            .items()
        )
        + ". Squares and eights: see the table (the square's corner peaks dominate there)."
    )
    claim = {
        "id": "C16",
        "source": "Abstract; 3.2.2",
        "claim": "The proposed dynamic law overcomes the singularity problem (bounded control at de = 0)",
        "verdict": "fails" if grows or steps_differ else "holds",
        "evidence": evidence,
        "test": "tests/test_singularity.py",
    }
    return StudySummary(fig, text, claim=claim)


@handler("disturbance")
def study_disturbance(df):
    ok = df[(df.status == "ok") & (df["disturbance.t1"] == 0.4)]
    fig, ax = _panels(2)
    for a, entry in zip(ax, ("lumped", "force")):
        for neso, ls in ((False, ":"), (True, "-")):
            for c in STRATEGIES:
                d = ok[(ok["disturbance.entry"] == entry) & (ok.neso == neso) & (ok.strategy == c)].sort_values(
                    "disturbance.mean"
                )
                x = d["disturbance.mean"].replace(0.0, 0.5)
                a.plot(
                    x,
                    d.RMS_xy,
                    color=LINES[c][1],
                    ls=ls,
                    marker="o",
                    ms=3,
                    label=f"{LINES[c][0].split(' (')[0]}, NESO {'on' if neso else 'off'}",
                )
                bad = df[
                    (df.status == "failed")
                    & (df["disturbance.t1"] == 0.4)
                    & (df["disturbance.entry"] == entry)
                    & (df.neso == neso)
                    & (df.strategy == c)
                ]["disturbance.mean"].replace(0.0, 0.5)
                label_failed = f"{LINES[c][0].split(' (')[0]}, NESO {'on' if neso else 'off'}: diverged"
                _mark_failed(a, bad, LINES[c][1], label_failed, row=STRATEGIES.index(c) + 3 * neso, spacing=0.04)
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xticks([0.5, 5, 50, 500], ["0", "5", "50", "500"])
        a.set_xlabel("disturbance mean (as drawn, in the units of the entry)")
        a.set_ylabel(METRIC_LABEL["RMS_xy"])
        a.set_title(f"entry = {entry}, window [0.4, 0.6]")
    top_legend(fig, list(ax), ncol=4, fontsize=6)
    fig.suptitle("fixed: top speed; crosses on the top edge: diverged runs", fontsize=7, y=-0.02, va="top")
    okall = df[df.status == "ok"]
    g = okall.groupby(["disturbance.entry", "disturbance.mean", "neso", "strategy"]).RMS_xy.mean().unstack()
    fails = df[df.status == "failed"].groupby(["disturbance.entry", "disturbance.mean"]).size()
    text = (
        "Mean RMS_xy over the three windows: "
        + "; ".join(
            f"{e} {m:g} NESO {'on' if n else 'off'}: "
            + "/".join(f"{g.loc[(e, m, n)].get(c, float('nan')):.3g}" for c in STRATEGIES)
            for (e, m, n) in g.index
            if m in (5.0, 500.0)
        )
        + " (Group 2/Group 1/proposed). Failed (diverged) jobs: "
        + (", ".join(f"{e} mean {m:g}: {k}" for (e, m), k in fails.items()) or "none")
        + "."
    )
    return StudySummary(fig, text)


@handler("montecarlo")
def study_montecarlo(df):
    ok = df[df.status == "ok"]
    rows = []
    for (traj, speed, neso), g in ok.groupby(["trajectory_name", "speed", "neso_on"]):
        for m in ("RMS_xy", "RMS_theta"):
            piv = g.pivot_table(index="seed", columns="strategy", values=m)
            winners = piv.idxmin(axis=1)
            stats = {c: (piv[c].mean(), 1.96 * piv[c].std(ddof=1) / math.sqrt(len(piv))) for c in STRATEGIES}
            rows.append(
                {
                    "trajectory": traj,
                    "speed": speed,
                    "neso": neso,
                    "metric": m,
                    "seeds": len(piv),
                    **{f"{c}_mean": stats[c][0] for c in STRATEGIES},
                    **{f"{c}_ci95": stats[c][1] for c in STRATEGIES},
                    "proposed_wins_share": float((winners == "proposed").mean()),
                    "best_by_mean": min(STRATEGIES, key=lambda c: stats[c][0]),
                }
            )
    S = pd.DataFrame(rows)
    spread = ok.groupby(["trajectory_name", "speed", "neso_on", "strategy"])[["RMS_xy", "RMS_theta"]].std(ddof=1)
    fig, ax = _panels(3, height=2.5)
    for a, traj in zip(ax, ("circle", "eight", "square")):
        d = S[(S.trajectory == traj) & (S.metric == "RMS_xy")]
        for neso, mk in ((False, "o"), (True, "s")):
            dn = d[d.neso == neso].sort_values("speed")
            means = dn[[f"{c}_mean" for c in STRATEGIES]].to_numpy()
            srt = np.sort(means, axis=1)
            x = np.arange(len(dn)) + (0.12 if neso else -0.12)
            a.plot(
                x,
                srt[:, 1] - srt[:, 0],
                ls="",
                marker=mk,
                ms=4,
                color="black",
                label=f"gap between the two best, NESO {'on' if neso else 'off'}",
            )
            for c in STRATEGIES:
                sd = [2 * spread.loc[(traj, v, neso, c), "RMS_xy"] for v in dn.speed]
                a.plot(
                    x,
                    np.maximum(sd, 1e-12),
                    ls="",
                    marker=mk,
                    ms=3,
                    mfc="none",
                    color=LINES[c][1],
                    label=f"{LINES[c][0].split(' (')[0]}: 2 sd over seeds" if not neso else None,
                )
        a.set_yscale("log")
        a.set_xticks(range(3), [f"{v:g}" for v in sorted(d.speed.unique())])
        a.set_xlabel("speed [m/s]")
        a.set_title(f"{traj}: RMS$_{{xy}}$, 30 seeds per cell")
    ax[0].set_ylabel("[m] (log)")
    top_legend(fig, list(ax), ncol=3)
    fig.suptitle(
        "filled: the gap the ranking rests on; hollow: the seed spread (circles NESO off, squares NESO on)",
        fontsize=7,
        y=-0.02,
        va="top",
    )
    seeds = int(S.seeds.min()) if len(S) else 0
    stable = int((S.proposed_wins_share.isin([0.0, 1.0])).sum())
    best = int((S.best_by_mean == "proposed").sum())
    ci = max(float(S[[f"{c}_ci95" for c in STRATEGIES]].max().max()), 0.0) if len(S) else float("nan")
    text = (
        f"{seeds} seeds per cell, {len(ok)} runs ({int((df.status == 'failed').sum())} failed). The proposed "
        f"strategy has the lowest mean in {best}/{len(S)} cell-metrics; in {stable}/{len(S)} the winner is the same "
        f"for every seed; the largest 95 % half-interval is {ci:.2e} (m or rad). The ranking of Tables 3-8 "
        f"{'survives' if stable == len(S) else 'does not fully survive'} the disturbance noise."
    )
    return StudySummary(fig, text, S)


@handler("saturation")
def study_saturation(df):
    ok = df[df.status == "ok"].copy()
    plotted = df.assign(**{"sim.u_max": df["sim.u_max"].replace(math.inf, 100.0)})
    fig = _by_param(plotted, "sim.u_max", logx=True, fixed="top speed, NESO on, h = 1e-4 s")
    for a in fig.axes:
        a.set_xticks([6, 12, 24, 100], ["6", "12", "24", "none"])
    peak = ok[ok["sim.u_max"] == math.inf].pivot_table(index="strategy", columns="trajectory_name", values="u_peak")
    rms = ok.pivot_table(index=["strategy", "trajectory_name"], columns="sim.u_max", values="RMS_xy")
    text = (
        "Peak |u| without a limit [V]: "
        + "; ".join(f"{c} " + ", ".join(f"{t} {peak.loc[c, t]:.0f}" for t in peak.columns) for c in peak.index)
        + ". RMS_xy with a 12 V limit relative to none: "
        + "; ".join(f"{c} {t} {rms.loc[(c, t), 12.0] / rms.loc[(c, t), math.inf]:.2f}" for c, t in rms.index)
        + f". {int((df.status == 'failed').sum())} jobs failed."
    )
    return StudySummary(fig, text)


@handler("mismatch")
def study_mismatch(df):
    ok = df[df.status == "ok"]
    mf, If = "mismatch.m_factor", "mismatch.I_factor"
    fig, ax = _panels(3, height=2.5)
    ms, Is = sorted(df[mf].unique()), sorted(df[If].unique())
    nom = ok[(ok[mf] == 1.0) & (ok[If] == 1.0)].groupby("strategy").RMS_xy.mean()
    for a, c in zip(ax, STRATEGIES):
        grid = np.full((len(Is), len(ms)), np.nan)
        nfail = np.zeros_like(grid, dtype=int)
        ntot = np.zeros_like(nfail)
        for i, I in enumerate(Is):
            for j, m in enumerate(ms):
                cell = df[(df[mf] == m) & (df[If] == I) & (df.controller == c)]
                good = cell[cell.status == "ok"]
                ntot[i, j], nfail[i, j] = len(cell), int((cell.status == "failed").sum())
                if len(good):
                    grid[i, j] = good.RMS_xy.mean() / nom[c]
        im = a.imshow(np.log10(grid), origin="lower", cmap="magma_r", vmin=-0.5, vmax=2.0)
        for i in range(len(Is)):
            for j in range(len(ms)):
                txt = f"{grid[i, j]:.2g}x" if np.isfinite(grid[i, j]) else ""
                if nfail[i, j]:
                    a.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="///", ec="0.4", lw=0))
                    txt += f"\n{nfail[i, j]}/{ntot[i, j]} failed"
                a.text(
                    j,
                    i,
                    txt,
                    ha="center",
                    va="center",
                    fontsize=5.5,
                    color="white" if np.isfinite(grid[i, j]) and np.log10(grid[i, j]) > 1.2 else "black",
                )
        a.set_xticks(range(len(ms)), [f"{m:g}" for m in ms])
        a.set_yticks(range(len(Is)), [f"{i:g}" for i in Is])
        a.set_xlabel(axis_label(mf))
        a.set_ylabel(axis_label(If))
        a.set_title(f"{LINES[c][0]}")
        a.grid(False)
    fig.colorbar(im, ax=ax, shrink=0.8, label="log10 (RMS$_{xy}$ / nominal)")
    fig.suptitle(
        "mean over circle and square, NESO off and on, finished runs; hatched: runs that diverged (count shown)",
        fontsize=7,
    )
    nominal = ok[(ok["mismatch.m_factor"] == 1.0) & (ok["mismatch.I_factor"] == 1.0)]
    fails = df[df.status == "failed"].groupby(["mismatch.m_factor", "mismatch.I_factor"]).size()
    worst = ok.groupby(["strategy", "neso"]).apply(
        lambda g: g.RMS_xy.max() / nominal[(nominal.strategy == g.name[0]) & (nominal.neso == g.name[1])].RMS_xy.max(),
        include_groups=False,
    )
    factors = ["mismatch.m_factor", "mismatch.I_factor"]
    per_combo = df.groupby(factors).size()
    mismatched = df[(df[factors[0]] != 1.0) | (df[factors[1]] != 1.0)]
    n_combos = mismatched.groupby(factors).ngroups
    per_strategy = mismatched.groupby("controller").size()
    text = (
        f"Failed (diverged) jobs by (m_factor, I_factor), {_of_each(per_combo)}: "
        + (", ".join(f"({m:g}, {i:g}): {k}" for (m, i), k in fails.items()) or "none")
        + f". Failed runs per strategy over the {n_combos} mismatched combinations ({_of_each(per_strategy, 'runs')}): "
        + ", ".join(f"{c} {int(((df.status == 'failed') & (df.controller == c)).sum())}" for c in STRATEGIES)
        + ". A factor < 1 (the robot lighter than the model) leaves part of the electrical pole uncancelled with "
        "the wrong sign (plant.py). Among the runs that finish, the worst RMS_xy relative to the nominal model: "
        + "; ".join(f"{c} NESO {'on' if n else 'off'} {v:.2f}x" for (c, n), v in worst.items())
        + "."
    )
    return StudySummary(fig, text)


FAILED_SHOWN = 10  # failed jobs listed in a study's REPORT section (all are in its CSV)


def _seconds(t: float) -> str:
    return "never settled" if math.isinf(t) else f"{t:.2f} s"


def _of_each(sizes: pd.Series, noun: str = "") -> str:
    """'of 12 each' (or '32 runs each') when every group has the same size, else the range."""
    lo, hi = int(sizes.min()), int(sizes.max())
    if noun:
        return f"{lo} {noun} each" if lo == hi else f"{lo}-{hi} {noun} each"
    return f"of {lo} each" if lo == hi else f"of {lo}-{hi} each"


def aggregate(
    study: str, root: str | Path = "results/ablations", figdir: str | Path = "figures/ablations"
) -> pd.DataFrame:
    folder = Path(root) / study
    df = collect(folder)
    write_text(Path(root) / f"{study}.csv", df.to_csv(index=False, float_format="%.6g"))
    with plt.rc_context(STYLE):
        out = HANDLERS[study](df)
        text = out.finding
        save_figure(out.figure, Path(figdir) / study)
        plt.close(out.figure)
    extra = ""
    if out.claim is not None:
        write_text(Path(root) / f"{study}_claim.json", json.dumps(out.claim, indent=1) + "\n")
    if out.summary is not None:
        write_text(Path(root) / f"{study}_summary.csv", out.summary.to_csv(index=False, float_format="%.6g"))
        extra = f" Per-cell means and intervals: `results/ablations/{study}_summary.csv`."
    failed = df[df.status == "failed"]
    lines = [
        f"Jobs: {len(df)} ({len(failed)} failed). Table: `results/ablations/{study}.csv`.{extra}",
        "",
        f"**Finding.** {text}",
        "",
        f"![{study}](figures/ablations/{study}.png)",
        "",
    ]
    if len(failed):
        shown = failed.head(FAILED_SHOWN)
        lines += ["| failed job | reason (first 200 characters) |", "|---|---|"] + [
            f"| {r.job} | {str(r.reason)[:200].replace('|', '/')} |" for r in shown.itertuples()
        ]
        if len(failed) > len(shown):
            lines += [
                "",
                f"{len(failed) - len(shown)} more failed jobs are not shown; every job and its full reason "
                f"is a row of `results/ablations/{study}.csv` (made by `make studies`).",
            ]
    write_text(Path(root) / f"{study}.md", "\n".join(lines) + "\n")
    return df


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", choices=studies())
    ap.add_argument("--root", default="results/ablations")
    ap.add_argument("--figures", default="figures/ablations")
    a = ap.parse_args(argv)
    df = aggregate(a.study, a.root, a.figures)
    print(f"{a.study}: {len(df)} jobs, {int((df.status == 'failed').sum())} failed")
    print(Path(a.root, f"{a.study}.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
