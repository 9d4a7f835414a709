"""What the study modules share: the job table of a study folder (``collect``), the closed-loop
settling features of the predefined-time studies, what a study's ``summarize`` returns (figure, finding,
caption) and the words its caption is built from (the fixed conditions, read from the table).  The drawing
helpers are in plotting.py."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...engine.result import SimResult
from ...model.metrics import excursion, settle_time
from ...style import name, ordered
from ..features import features, initial_period


@dataclass
class StudySummary:
    """What a study's ``summarize`` returns: its figure and its caption (what is plotted, the fixed
    conditions and the finding; every number computed from the table) and, for some studies, a per-cell
    summary table and a ledger row judged on the study."""

    figure: object
    caption: str
    summary: pd.DataFrame | None = None
    claim: dict | None = None  # a ledger row judged on this study: id, source, claim, verdict, evidence, test


def strategies(df: pd.DataFrame) -> list[str]:
    """Every controller a study table holds (finished or failed), the paper's three first in its tables'
    order: a study draws and states every controller it ran."""
    return ordered(df.strategy.dropna().unique()) if "strategy" in df else []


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


def _scalar(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def left_path(df: pd.DataFrame) -> pd.Series:
    """The finished runs of a study table that left the path (largest position error above the path's half
    extent, see ``excursion``)."""
    return (df.status == "ok") & (df.e_max > df.path_R)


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
                # the path's scalar parameters (the square's side, the circle's radius, ...) as trajectory.<key>
                **{f"trajectory.{k}": v for k, v in res.config["trajectory"].items() if _scalar(v)},
                "strategy": res.config["controller"]["name"],
                "speed": res.config["speed"],
                "neso_on": res.config["neso"],
                "h": res.config["sim"]["step"],  # fixed conditions a caption states
                "record_dt": res.config["sim"]["record_dt"],  # the record's peaks (u_peak) are its samples'
                "entry": res.config["disturbance"]["entry"],
                "window_length": round(res.config["disturbance"]["t2"] - res.config["disturbance"]["t1"], 12),
                **features(res),
            }
            if "zeta" in res.signals and res.config["controller"]["name"] == "proposed":
                row.update(pt_features(res))
            du = np.abs(np.diff(res.signals["u_r"])).sum()
            row["u_total_variation"] = float(du)
            row.update(excursion(res.signals))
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


def check_jobs(folder: Path, study: str) -> None:
    """Stop, naming the job and the keys, if a job folder of ``folder`` was not made by the study's own
    definition: its recorded overrides set other keys than the study's sweep (a sweep with overrides of its
    own, or another study, wrote it there), or it is a job of another study.  Only the configs are read."""
    from ...engine.result import UNREADABLE, UnreadableResult
    from ...layout import study_keys

    want = study_keys(study)
    for job in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if (job / "result.npz").exists():
            try:
                with np.load(job / "result.npz", allow_pickle=False) as z:
                    swept = json.loads(str(z["__config__"])).get("swept", {})
            except UNREADABLE as exc:
                raise UnreadableResult(job / "result.npz", exc, "rerun `make studies`") from None
        elif (job / "failed.json").exists():
            swept = json.loads((job / "failed.json").read_text()).get("swept", {})
        else:
            continue
        if not swept:  # overrides that did not parse: its failure says why
            continue
        of = swept.get("study", {}).get("value", study)
        if set(swept) != want or of != study:
            extra, lacking = sorted(set(swept) - want), sorted(want - set(swept))
            why = f"a job of the study {of}" if of != study else f"it sets {', '.join(extra) or 'no other key'}"
            why += f" and not {', '.join(lacking)}" if lacking and of == study else ""
            raise SystemExit(
                f"error: {job} is not a job of the study {study} as conf/study/{study}.yaml defines it ({why}; "
                f"the study sets {', '.join(sorted(want))}): a sweep with other overrides wrote it; delete "
                f"{folder} and run `make studies`"
            )


FAILED_SHOWN = 10  # failed jobs listed in a study's REPORT section (all are in its CSV)


def seconds(t: float) -> str:
    return "never settled" if math.isinf(t) else f"{t:.2f} s"


def of_each(sizes: pd.Series, noun: str = "") -> str:
    """'of 12 each' (or '32 runs each') when every group has the same size, else the range."""
    lo, hi = int(sizes.min()), int(sizes.max())
    if noun:
        return f"{lo} {noun} each" if lo == hi else f"{lo}-{hi} {noun} each"
    return f"of {lo} each" if lo == hi else f"of {lo}-{hi} each"


def fixed_text(df: pd.DataFrame) -> str:
    """The conditions every finished run of the study shares, as the caption states them: strategies,
    speed per path, NESO, step, record rate and disturbance entry (the swept keys are not fixed, so they are
    left out)."""
    ok = df[df.status == "ok"]
    parts = []
    present = ordered(ok.strategy.unique())
    parts.append(f"{name(present[0])} only" if len(present) == 1 else f"{'/'.join(name(c) for c in present)}")
    if "speed" not in df.attrs.get("swept", {}):
        speeds = ok.groupby("trajectory_name").speed.unique()
        parts.append(", ".join(f"{p} {'/'.join(f'{v:g}' for v in sorted(s))} m/s" for p, s in speeds.items()))
    neso = sorted(ok.neso_on.unique())
    if len(neso) == 1:
        parts.append("NESO on" if neso[0] else "NESO off")
    if len(ok.h.unique()) == 1:
        parts.append(f"h = {ok.h.iloc[0]:g} s")
    if len(ok.record_dt.unique()) == 1:
        parts.append(f"recorded at {1 / ok.record_dt.iloc[0]:g} Hz")
    if len(ok.entry.unique()) == 1:
        parts.append(f"{ok.entry.iloc[0]} disturbance")
    return "; ".join(parts)


def generic_summary(df: pd.DataFrame) -> StudySummary:
    """A study without a module of its own: RMS_xy against its first swept numeric key, one panel per path."""
    from .plotting import by_param

    swept = [c for c in df.columns if "." in c and pd.api.types.is_numeric_dtype(df[c])]
    key = swept[0]
    fig, _ = by_param(df, key, logx=bool((df[key] > 0).all() and df[key].max() / df[key].min() > 20))
    ok = df[df.status == "ok"]
    best = ok.loc[ok.groupby(["trajectory_name", "strategy"]).RMS_xy.idxmin()]
    text = (
        f"Lowest RMS_xy over {key}: "
        + ", ".join(f"{r.trajectory_name} {r.strategy} at {r[key]:g}" for _, r in best.iterrows())
        + f". {int((df.status == 'failed').sum())} jobs failed."
    )
    caption = (
        f"RMS_xy against {key}, one panel per path, failed runs in the strip above each ({fixed_text(df)}). "
        f"Finding: {text}"
    )
    return StudySummary(fig, caption)


def failures_text(df: pd.DataFrame, what: str = "failed") -> str:
    """'None of the 15 runs failed' or '6 of the 30 runs failed' (a sentence of its own)."""
    n = int((df.status == "failed").sum())
    return f"None of the {len(df)} runs {what}" if n == 0 else f"{n} of the {len(df)} runs {what}"
