"""The systematic offset of our RMS values against the paper's Tables 3-8, and how much of it each candidate
explanation removes (REPORT.md section 9.4).

    python -m replication offset [--out results/offset.csv]

Most of our 108 cells (3 paths x 3 speeds x 3 strategies x NESO off/on x RMS_xy, RMS_theta) lie below the
paper's.  A candidate is a choice the paper leaves open that could rescale every RMS, each a validated config
field (its unit and range in its block): the simulation length (``sim.laps``, or a fixed ``sim.stop_time``;
D-TSIM), the square's corners (``trajectory.corner_radius``, D-CORNER), the heading error's wrap
(``rms.heading``), the RMS definition of eq. (44) (``rms.source``, ``rms.start``, ``rms.position``; D-RMS), the
initial poses (``trajectory.initial_pose`` as printed or the reference's pose at t = 0) and the disturbance's
variance and window (``disturbance.*``, D-DIST).  Each value is applied to the 54 table runs of the default
reading with dataclasses.replace and validated again; the runs come from the run store (store.py).  The
search's factors (readings.FACTORS) alone are rows too, for comparison.

Per row of results/offset.csv, over the cells compared (r = ours / paper, the paper's values from
data/paper_tables.csv):
    median_ratio               median of r
    in_band                    share of cells with BAND[0] <= r <= BAND[1] (0.8 and 1.2)
    below                      share of cells with r < 1
    median_ratio_<s>           the median of r over strategy s's cells, metric s's, path s's, and per
                               strategy and metric (median_ratio_<strategy>_<metric>)
    removed                    1 - median(log r) / median(log r) of the defaults: the share of the defaults'
                               log offset the row removes (1: all of it, 0: none, < 0: it adds offset,
                               > 1: it overshoots the paper)
    cells                      cells compared (a diverged run leaves its two cells out)
The numerical rows (other seeds of the disturbance noise, half the step) change no reading: how far they move
the median ratios is the statistic's numerical error.  A candidate is *active* when it moves the median ratio
or a strategy's by more than that error and ACTIVE_FLOOR.  The combination applies, from each family of
candidates, the active value that leaves the median log ratio closest to 0 among those that move it towards
0 (0 < removed < 2), if any does.  A row *explains* the offset when its median ratio and every strategy's
lie within a factor EXPLAINS of 1.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..outputs import write_text
from ..paper import METRICS, PATHS, STRATEGIES, STRATEGY_LABEL
from .features import paper_features

OUT = "results/offset.csv"
BAND = (0.8, 1.2)  # ours / paper within 20 %
ACTIVE_FLOOR = 0.01  # a relative change of a median ratio below 1 % is no factor worth searching
EXPLAINS = 1.1  # a median ratio within a factor 1.1 of 1
ON_PATH = "on the path"  # initial_pose value: the reference's pose at t = 0
KEY = ["trajectory", "strategy", "speed", "neso"]


@dataclass(frozen=True)
class Candidate:
    family: str  # what it could explain; the combination takes one value per family
    id: str  # its deviation in REPORT.md section 3
    sets: tuple[tuple[str, object], ...]  # (dotted config key, value), applied to every run that has the key

    @property
    def label(self) -> str:
        return ", ".join(f"{k} = {v}" for k, v in self.sets)


def _one(family: str, dev: str, key: str, values) -> list[Candidate]:
    return [Candidate(family, dev, ((key, v),)) for v in values]


CANDIDATES = (
    *_one("simulation length", "D-TSIM", "sim.laps", (0.5, 0.75, 1.5, 2.0)),
    *_one("simulation length", "D-TSIM", "sim.stop_time", (20.0, 40.0, 60.0)),
    *_one("square corners", "D-CORNER", "trajectory.corner_radius", (0.1, 0.25, 0.5)),
    *_one("heading wrap", "D-RMS", "rms.heading", ("unwrapped",)),
    *_one("RMS source", "D-RMS", "rms.source", ("record",)),
    *_one("RMS start", "D-RMS", "rms.start", (2.0, 5.0)),
    *_one("RMS position", "D-RMS", "rms.position", ("sum", "sum_world", "mean_norm")),
    *_one("initial pose", "D-INIT", "trajectory.initial_pose", (ON_PATH,)),
    *_one("disturbance variance", "D-DIST", "disturbance.variance", (0.01,)),
    Candidate("disturbance window", "D-DIST", (("disturbance.t1", 0.0), ("disturbance.t2", 1.0))),
    *_one("disturbance", "D-DIST", "disturbance.enabled", (False,)),
)
NUMERICAL = (*_one("numerical", "-", "seed", (1, 2)), *_one("numerical", "-", "sim.step", (5e-4,)))


# ------------------------------------------------------------------------------------------ the statistic
def ratios(ours: pd.DataFrame, paper: pd.DataFrame) -> pd.DataFrame:
    """One row per cell (KEY + metric) with ``ratio`` = ours / paper, from two feature tables (KEY, RMS_xy,
    RMS_theta); the cells of the paper's tables only, NaN where a run diverged."""
    long = lambda F, name: F.melt(KEY, METRICS, var_name="metric", value_name=name)  # noqa: E731
    R = long(paper, "paper").merge(long(ours, "ours"), on=[*KEY, "metric"], how="left")
    return R.assign(ratio=R.ours / R.paper)


def statistics(R: pd.DataFrame, default_log: float = math.nan) -> dict:
    """The offset statistics of one table of ratios (ratios()); ``default_log`` is the defaults' median log
    ratio (``removed`` is NaN without it)."""
    R = R[np.isfinite(R.ratio)]
    r = R.ratio
    log = float(np.median(np.log(r))) if len(r) else math.nan
    row = {
        "cells": len(r),
        "median_ratio": float(r.median()),
        "in_band": float(((r >= BAND[0]) & (r <= BAND[1])).mean()),
        "below": float((r < 1).mean()),
        "median_log": log,
        "removed": 1 - log / default_log if default_log else math.nan,
    }
    for col, values in (("strategy", STRATEGIES), ("metric", METRICS), ("trajectory", PATHS)):
        for v in values:
            row[f"median_ratio_{v}"] = float(R.ratio[R[col] == v].median())
    for s in STRATEGIES:
        for m in METRICS:
            row[f"median_ratio_{s}_{m}"] = float(R.ratio[(R.strategy == s) & (R.metric == m)].median())
    return row


def moved(row: dict, default: dict) -> float:
    """The largest relative change of the median ratio or a strategy's against the defaults'."""
    cols = ["median_ratio", *(f"median_ratio_{s}" for s in STRATEGIES)]
    return max(abs(row[c] / default[c] - 1) for c in cols)


def explains(row) -> bool:
    """The median ratio and every strategy's within a factor EXPLAINS of 1."""
    cols = ["median_ratio", *(f"median_ratio_{s}" for s in STRATEGIES)]
    return all(abs(math.log(row[c])) <= math.log(EXPLAINS) for c in cols)


def combination(T: pd.DataFrame, threshold: float) -> list[str]:
    """The candidates' labels of the combination: per family, of its active values (moved > threshold) that
    move the median log ratio towards 0 (0 < removed < 2), the one that leaves the least of it."""
    C = T[(T.kind == "candidate") & (T.moved > threshold) & (T.removed > 0) & (T.removed < 2)]
    return [g.loc[g.median_log.abs().idxmin(), "candidate"] for _, g in C.groupby("family", sort=False)]


# ------------------------------------------------------------------------------------------ the runs
def _set(obj, key: str, value):
    """``obj`` with dotted field ``key`` replaced (dataclasses.replace down the blocks); unchanged if a block
    on the way has no such field (a path's own key on the other paths)."""
    head, _, rest = key.partition(".")
    if head not in {f.name for f in dataclasses.fields(obj)}:
        return obj
    return dataclasses.replace(obj, **{head: _set(getattr(obj, head), rest, value) if rest else value})


def apply(params, sets):
    """The validated RunParams of ``params`` with every (key, value) of ``sets``: ON_PATH as the initial pose
    is the reference's pose at t = 0; a ConfigError names the key whose value is out of range."""
    from ..engine.params import RunParams
    from ..model.paths import reference_at
    from ..schema import to_dict

    for key, value in sets:
        if value == ON_PATH:
            value = tuple(float(v) for v in reference_at(0.0, params.kernel())[:3])
        params = _set(params, key, value)
    return RunParams.from_cfg(to_dict(params))


def table_params(extra: tuple[str, ...] = ()) -> list:
    """The validated RunParams of the 54 table runs, composed once (with reading overrides ``extra``)."""
    from ..engine.params import RunParams
    from ..running.compose import compose_all, table_overrides

    return [RunParams.from_cfg(c) for c in compose_all(table_overrides(list(extra)))]


def features_table(params: list, label: str) -> pd.DataFrame:
    """The feature table (KEY, RMS_xy, RMS_theta) of the runs ``params`` (the run store simulates what it
    does not hold)."""
    from .store import features_of

    feats = features_of(params, label=f"offset {label}")
    rows = [
        {
            "trajectory": p.trajectory.name,
            "strategy": p.controller.name,
            "speed": p.speed,
            "neso": p.neso,
            "RMS_xy": f["RMS_xy"],
            "RMS_theta": f["RMS_theta"],
        }
        for p, f in zip(params, feats)
    ]
    return pd.DataFrame(rows)


def offset_table() -> pd.DataFrame:
    """Every row of results/offset.csv (simulates what the run store lacks)."""
    from .readings import FACTORS

    paper = paper_features()
    base = table_params()
    D = statistics(ratios(features_table(base, "defaults"), paper))
    rows = []

    def add(kind, family, dev, label, params):
        row = statistics(ratios(features_table(params, label), paper), D["median_log"])
        rows.append({"kind": kind, "family": family, "deviation": dev, "candidate": label, **row})
        print(f"[offset] {label:52s} median ratio {row['median_ratio']:.4f}", file=sys.stderr, flush=True)

    add("default", "-", "-", "defaults", base)
    for c in NUMERICAL:
        add("numerical", c.family, c.id, c.label, [apply(p, c.sets) for p in base])
    for c in CANDIDATES:
        add("candidate", c.family, c.id, c.label, [apply(p, c.sets) for p in base])
    T = pd.DataFrame(rows).assign(moved=[moved(r, D) for r in rows])
    chosen = combination(T, max(float(T.moved[T.kind == "numerical"].max()), ACTIVE_FLOOR))
    if chosen:
        sets = tuple(s for c in CANDIDATES if c.label in chosen for s in c.sets)
        add("combination", "-", "-", " + ".join(chosen), [apply(p, sets) for p in base])
    for f in FACTORS:
        add("factor", f.name, f.id, f.alternative, table_params(f.overrides))
    return pd.DataFrame(rows).assign(moved=[moved(r, D) for r in rows])


# ------------------------------------------------------------------------------------------ REPORT.md
def _pct(x: float) -> str:
    return f"{100 * x:.0f} %"


def _names(T: pd.DataFrame) -> str:
    return ", ".join(T.candidate) or "none"


def offset_block(path: str = OUT) -> str:
    """REPORT.md section 9.4: the offset table (the defaults, the candidates, their combination) and what it
    says; every number from results/offset.csv (which also holds the numerical rows, the factors' and the
    medians per path)."""
    T = pd.read_csv(path)
    D = T[T.kind == "default"].iloc[0]
    noise = float(T.moved[T.kind == "numerical"].max())
    threshold = max(noise, ACTIVE_FLOOR)
    cols = ["median_ratio", *(f"median_ratio_{s}" for s in STRATEGIES), *(f"median_ratio_{m}" for m in METRICS)]
    head = ["candidate", "median ours/paper", f"{BAND[0]:g} <= r <= {BAND[1]:g}", "below", *STRATEGY_LABEL.values()]
    head += [*METRICS, "log offset removed"]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    shown = T[T.kind.isin(["default", "candidate", "combination"])]
    for r in shown.itertuples():
        bold = "**" if r.kind != "default" and r.moved > threshold else ""
        name = f"{bold}{'combination: ' if r.kind == 'combination' else ''}{r.candidate}{bold}".replace("|", "\\|")
        vals = [f"{getattr(r, c):.3f}" for c in cols]
        removed = "-" if r.kind == "default" else _pct(r.removed)
        lines.append(
            f"| {name} | {vals[0]} | {_pct(r.in_band)} | {_pct(r.below)} | {' | '.join(vals[1:])} | {removed} |"
        )
    C = T[T.kind == "candidate"]
    active = C[C.moved > threshold]
    towards = active[(active.removed > 0) & (active.removed < 2)]
    theta = " / ".join(f"{D[f'median_ratio_{s}_RMS_theta']:.2f}" for s in STRATEGIES)
    text = [
        f"At the defaults the median ratio over the {D.cells:.0f} cells is {D.median_ratio:.3f} and {_pct(D.below)} "
        f"lie below the paper's; RMS_theta's median ratio by strategy ({', '.join(STRATEGIES)}) is {theta}. Other "
        f"seeds and half the step move a median ratio (overall or a strategy's) by at most {100 * noise:.2g} %; "
        f"bold: a candidate that moves one by more than {100 * threshold:.2g} % (active). Inactive: "
        f"{_names(C[C.moved <= threshold])}. Active towards the paper: {_names(towards)}; away from it: "
        f"{_names(active[active.removed <= 0])}."
    ]
    combo = T[T.kind == "combination"]
    if len(combo):
        c = combo.iloc[0]
        text.append(
            f"Combined, one value per family, they give {c.median_ratio:.3f} ({_pct(c.removed)} of the defaults' log "
            f"offset removed{': past the paper' if c.removed > 1 else ''})."
        )
    found = T[T.kind.isin(["candidate", "combination"])]
    found = found[[explains(r) for r in found.to_dict("records")]]
    if len(found):
        text.append(
            f"Explained (the median and every strategy's within a factor {EXPLAINS:g} of 1) by: {_names(found)}."
        )
    else:
        best = C.loc[C.median_log.abs().idxmin()]
        worst = max(STRATEGIES, key=lambda s: abs(math.log(best[f"median_ratio_{s}"])))
        top = C.loc[C.median_ratio_RMS_theta.idxmax()]
        quotient = lambda r: r.median_ratio_RMS_theta / r.median_ratio_RMS_xy  # noqa: E731
        text.append(
            f"**None explains the offset** (the median and every strategy's within a factor {EXPLAINS:g} of 1): the "
            f"closest, {best.candidate}, gives {best.median_ratio:.3f} but {best[f'median_ratio_{worst}']:.3f} for "
            f"{worst}; no candidate lifts RMS_theta's median above {top.median_ratio_RMS_theta:.3f} "
            f"({top.candidate}), and RMS_theta's median over RMS_xy's, {quotient(D):.2f} at the defaults, stays at "
            f"most {max(map(quotient, towards.itertuples()), default=math.nan):.2f} under those towards the paper."
        )
    F = T[T.kind == "factor"]
    if len(F):
        f = F.loc[F.median_log.abs().idxmin()]
        text.append(
            f"Of the search's factors alone (`results/offset.csv`), {f.candidate} comes closest: {f.median_ratio:.3f}."
        )
    return "\n".join(lines) + "\n\n" + " ".join(text) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=OUT)
    a = ap.parse_args(argv)
    T = offset_table()
    write_text(a.out, T.to_csv(index=False, float_format="%.6g"))
    print(f"[offset] {a.out}: {len(T)} rows", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
