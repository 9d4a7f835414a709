"""Predefined times T1, T2, T3 in the closed loop: measured settling of zeta, e_x/e_theta and S against each bound."""

from __future__ import annotations

import pandas as pd

from ...style import LINES
from .common import StudySummary, panels, seconds


def summarize(df: pd.DataFrame) -> StudySummary:
    ok = df[df.status == "ok"]
    fig, ax = panels(3)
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
            lambda g, col=col: f"{int((g[col] <= g.name).sum())}/{len(g)} (worst {seconds(g[col].max())})",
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
