"""Singularity: the floor of |de| in the reaching terms (ledger row C16)."""

from __future__ import annotations

import pandas as pd
from matplotlib.ticker import NullFormatter

from ...style import DEFAULT, FACTOR_MARKERS, colour, name, plot, top_legend
from .common import StudySummary, fixed_text
from .plotting import default_of, failure_strip, grid, readable_log

FLOOR, STEP, REACH, EXPO = "reading.edot_floor", "sim.step", "reading.reaching", "exponents"
EXPONENTS = {"table2": "Table 2 p1, q1", "remark4": "Remark 4 p1, q1"}
PATH = "circle"  # the path drawn (the table has all three)


GROWS, STEP_DEPENDS = 1.2, 0.1  # peak |u| grows by 20 % from the largest to the smallest floor / moves 10 % with h


def singular(u: pd.DataFrame, reach: str, ex: str, steps: list) -> bool:
    """The control is not bounded independently of the floor (C16 fails) under one reading: its peak |u| at the
    smallest floor the default step accepts exceeds GROWS x that at the largest floor, or moves by more than
    STEP_DEPENDS when the step is refined (u: peak |u| by (placement, exponents, step) x floor)."""
    coarse = u.loc[(reach, ex, steps[0])].dropna()
    fine = u.loc[(reach, ex, steps[-1])]
    smallest = coarse.index[0]
    return bool(coarse[smallest] > GROWS * coarse.iloc[-1] or abs(coarse[smallest] / fine[smallest] - 1) > STEP_DEPENDS)


def summarize(df: pd.DataFrame) -> StudySummary:
    """Peak |u| (top) and RMS_xy (bottom) of the proposed strategy against the floor, on the circle: one
    column per placement of the reaching terms, the exponent set by marker, the step filled (default) or
    hollow; rejected jobs (the floor's gain too fast for the step) in the strip above."""
    circ = df[df.trajectory == PATH]
    ok, failed = circ[circ.status == "ok"], circ[circ.status == "failed"]
    placements = [p for p in ("proof", "nonsingular") if p in set(circ[REACH])]
    steps = sorted(circ[STEP].unique(), reverse=True)
    fig, ax, strips = grid(2, len(placements), 5.0)
    floors = sorted(df[FLOOR].dropna().unique())
    for j, reach in enumerate(placements):
        for k, ex in enumerate(EXPONENTS):
            for h in reversed(steps):  # the hollow rings first and larger: a filled marker inside a ring = a tie
                d = ok[(ok[REACH] == reach) & (ok[EXPO] == ex) & (ok[STEP] == h)].sort_values(FLOOR)
                filled = h == steps[0]
                kw = dict(marker=FACTOR_MARKERS[k], ms=3.5 if filled else 6.5, lw=0.8)
                kw["mfc"] = colour("proposed") if filled else "none"
                label = f"{EXPONENTS[ex]}, h = {h:g} s"
                plot(ax[0, j], d[FLOOR], d.u_peak, "proposed", label=label, **kw)
                plot(ax[1, j], d[FLOOR], d.RMS_xy, "proposed", label=label, **kw)
        bad = failed[failed[REACH] == reach]
        for i, what in enumerate(("peak |u| over the run [V]", "RMS$_{xy}$ [m]")):
            a = ax[i, j]
            a.set_xscale("log")
            a.set_xticks(floors)
            a.xaxis.set_minor_formatter(NullFormatter())
            a.axvline(default_of(FLOOR, df), **DEFAULT, label="default floor")
            a.set_xlabel("edot_floor [m/s$^2$]")
            a.set_ylabel(what)
            failure_strip(
                strips[i, j], {"proposed": list(bad[FLOOR])}, what="rejected", first=j == 0, rows=["proposed"]
            )
            strips[i, j].set_title(f"{PATH}: reaching = {reach}")
        ax[0, j].set_yscale("log")
        readable_log(ax[0, j])
    top_legend(fig, list(ax.flat), ncol=3)
    u = ok.pivot_table(index=[REACH, EXPO, STEP], columns=FLOOR, values="u_peak")
    default = u.loc[("proof", "table2", steps[0])]
    fine = u.loc[("proof", "table2", steps[-1])]
    flat = {k: float(r.max() / r.min() - 1) for k, r in u.iterrows() if k[0] == "nonsingular" or k[1] == "remark4"}
    rejected = failed.groupby(STEP)[FLOOR].apply(lambda x: sorted(set(x))).to_dict()
    smallest = default.dropna().index[0]  # the smallest floor the default step accepts
    readings = [
        {"reaching": reach, "exponents": ex, "verdict": "fails" if singular(u, reach, ex, steps) else "holds"}
        for reach in placements
        for ex in EXPONENTS
        if (reach, ex, steps[0]) in u.index
    ]
    evidence = (
        f"reaching = proof with Table 2's q1 = 1.4 (the default): {PATH} peak |u| "
        + ", ".join(f"{v:.3g} V at floor {k:g}" for k, v in default.dropna().items())
        + f" (h = {steps[0]:g} s); at floor {smallest:g} it is {fine[smallest]:.3g} V with h = {steps[-1]:g} s "
        "(step-dependent); floors rejected by the step check: "
        + "; ".join(f"h = {h:g} s: {', '.join(f'{x:g}' for x in v)}" for h, v in rejected.items())
        + f". Nonsingular placement or Remark 4's q1 = 0.5: peak |u| changes by at most "
        f"{100 * max(flat.values()):.2g} % over the floors"
    )
    rms = ok[(ok[REACH] == "proof") & (ok[EXPO] == "table2") & (ok[STEP] == steps[0])].set_index(FLOOR).RMS_xy
    text = (
        evidence
        + ". RMS_xy of the default: "
        + ", ".join(f"{v:.5f} m at {k:g}" for k, v in rms.sort_index().items())
        + ". Squares and eights: see the table (the square's corner peaks dominate there)."
    )
    claim = {
        "id": "C16",
        "verdict": next(r["verdict"] for r in readings if (r["reaching"], r["exponents"]) == ("proof", "table2")),
        "evidence": evidence,
        "readings": readings,
    }
    caption = (
        f"The floor of |de| in the reaching terms (D-REACH; dotted: the default) on the {PATH}: peak |u| over the run "
        f"(top, log) and RMS_xy (bottom) of {name('proposed')}, one column per placement of the reaching terms, the "
        f"exponent set by marker, the step filled ({steps[0]:g} s) or hollow ({steps[-1]:g} s, drawn larger; "
        "a filled marker inside its hollow one: the two steps agree); jobs the config check "
        f"rejects (gain x step >= 1) in the strip above each panel ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption, claim=claim)
