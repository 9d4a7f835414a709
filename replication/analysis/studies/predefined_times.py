"""Predefined times T1, T2, T3 in the closed loop: measured settling of zeta, e_x/e_theta and S against each bound."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ...style import FACTOR_MARKERS, LIMIT, colour, name, top_legend
from .common import S_TOL, StudySummary, fixed_text, seconds
from .plotting import failure_strip, grid

POSE = "trajectory.initial_pose"
PANELS = (  # (settling column, its bound, what settles, settling threshold as the caption states it)
    ("t_zeta", "controller.kinematic.T2", "zeta (T2)", "|zeta| < 1e-3 m"),
    (
        "t_ex_etheta_after_zeta",
        "controller.kinematic.T1",
        "e_x, e_theta after zeta (T1)",
        "max(|e_x|, |e_theta|) < 1e-2",
    ),
    ("t_S", "controller.dynamic.T3", "S (T3)", f"|S| < {S_TOL:g}"),
)
JITTER = 0.06  # horizontal offset between initial poses, as a fraction of the spacing of the bounds


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    poses = sorted(ok[POSE].unique())
    fig, ax, strips = grid(1, 3, 2.7)
    for j, (col, bound, title, _) in enumerate(PANELS):
        a = ax[0, j]
        values = sorted(ok[bound].unique())
        step = float(np.min(np.diff(values))) if len(values) > 1 else 1.0
        never = {}
        for k, pose in enumerate(poses):
            d = ok[ok[POSE] == pose]
            x = d[bound] + (k - (len(poses) - 1) / 2) * JITTER * step
            fin = np.isfinite(d[col])
            a.plot(
                x[fin],
                d[col][fin],
                ls="",
                marker=FACTOR_MARKERS[k],
                ms=3,
                color=colour("proposed"),
                label=f"{name('proposed')}, start {pose}",
            )
            never.setdefault("proposed", []).extend(d[bound][~fin])
        lim = [0, max(values) * 1.1]
        a.plot(lim, lim, **LIMIT, label="settling = bound")
        a.set_xticks(values, [f"{v:g}" for v in values])
        a.set_xlabel(f"{bound.split('.')[-1]} [s]")
        a.set_ylabel("measured settling [s]")
        failure_strip(strips[0, j], never, what="never settled", first=j == 0, rows=["proposed"])
        strips[0, j].set_title(title)
    top_legend(fig, list(ax.flat), ncol=3)
    parts, met = [], {}
    for col, bound, title, threshold in PANELS:
        key = bound.split(".")[-1]
        g = ok.groupby(bound)[col]
        per = ", ".join(
            f"T = {T:g}: {int((s <= T).sum())}/{len(s)} "
            + (f"({int(np.isinf(s).sum())} never settled)" if np.isinf(s).any() else f"(worst {seconds(s.max())})")
            for T, s in g
        )
        parts.append(f"{title.split(' (')[0]} ({threshold}) within {key}: {per}")
        met[key] = g.apply(lambda s: float((s <= s.name).mean()))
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
    text = (
        f"In the closed loop (filtered commands, real velocity dynamics, {len(poses)} initial poses): "
        + "; ".join(parts)
        + f". {t2_text}; {t3_text}; {t1_text}."
    )
    n_never = int(sum(np.isinf(ok[c]).sum() for c, _, _, _ in PANELS))
    caption = (
        "Measured settling times of the proposed strategy against the predefined time that bounds them: zeta "
        "against T2, e_x and e_theta after zeta against T1, S against T3 (each point a run; initial poses by marker, "
        "offset sideways; dashed: settling = bound, below it the bound holds); runs that never settled within the "
        f"run ({n_never} settling times over the three panels) in the strip above ({fixed_text(df)}; "
        f"{math.prod(len(ok[b].unique()) for _, b, _, _ in PANELS)} combinations of T1, T2, T3). Finding: {text}"
    )
    return StudySummary(fig, caption)
