"""Singularity: the floor of |de| in the reaching terms (ledger row C16)."""

from __future__ import annotations

import pandas as pd
from matplotlib.ticker import NullFormatter

from ...style import LINES, top_legend
from .common import StudySummary, panels


def summarize(df: pd.DataFrame) -> StudySummary:
    """Peak |u| and RMS_xy against the floor; one line per (placement, exponents, step); rejected jobs
    (the floor's gain too fast for the step) drawn as crosses on the bottom edge."""
    floor, step = "reading.edot_floor", "sim.step"
    fig, ax = panels(2, height=2.6)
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
    claim = {"id": "C16", "verdict": "fails" if grows or steps_differ else "holds", "evidence": evidence}
    return StudySummary(fig, text, claim=claim)
