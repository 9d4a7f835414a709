"""The claims ledger: every comparative claim of the abstract and Section 4, evaluated on our runs.

    python -m replication.claims [--results results/runs] [--out results/claims.csv]

Each claim is a function of per-run features (RMS, settling times, heading overshoot, in-window error)
returning True (holds), False (fails) or None (cannot be judged, "n/a") and the evidence (counts).
``EXPECTED`` is the verdict the ledger in REPORT.md states for the default configuration;
tests/test_claims.py recomputes every claim from fresh simulations and asserts it, so CI verifies the
ledger.  sensitivity.py evaluates the same claims under the other readings of the paper.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .catalog import PAPER_TABLES, PATHS, STRATEGIES, cells, load_cell, speeds
from .metrics import settle_time
from .outputs import write_text
from .result import SimResult

POS_TOL = 0.05  # [m]   position error that counts as "converged"
VEL_TOL = 0.01  # [m/s] and [rad/s] for e_v, e_omega
IMPACT = 1.2  # in-window / pre-window error above which the disturbance has a measurable impact


def features(res: SimResult) -> dict:
    """Per-run features.

    t_pos, t_vel  settling times of the initial transient, measured before the disturbance window
                  opens (and, on the square, before the first corner) [s]
    overshoot     -min e_theta [rad]: on the square e_theta steps by +pi/2 at each corner, so a negative
                  e_theta is the swing past the new heading (the "oscillation" of Section 4.3)
    win_err, pre_err  RMS position error [m] inside the disturbance window and in an equally long
                  window just before it
    """
    s, cfg = res.signals, res.config
    t = s["t"]
    T = t[-1]
    t1, t2 = cfg["disturbance"]["t1"] * T, cfg["disturbance"]["t2"] * T
    end = t1
    if cfg["trajectory"]["name"] == "square":
        end = min(end, cfg["trajectory"]["side"] / cfg["speed"])
    pre = t < end
    pos = np.hypot(s["e_x"], s["e_y"])
    win = (t >= t1) & (t < t2)
    before = (t >= 2 * t1 - t2) & (t < t1)
    rms = lambda m: float(np.sqrt(np.mean(pos[m] ** 2))) if m.any() else math.nan  # noqa: E731
    return {
        "RMS_xy": res.metrics["RMS_xy"],
        "RMS_theta": res.metrics["RMS_theta"],
        "t_pos": settle_time(t[pre], pos[pre], POS_TOL),
        "t_vel": max(settle_time(t[pre], s["e_v"][pre], VEL_TOL), settle_time(t[pre], s["e_omega"][pre], VEL_TOL)),
        "overshoot": float(max(0.0, -s["e_theta"].min())),
        "win_err": rms(win),
        "pre_err": rms(before),
        "u_peak": float(max(np.abs(s["u_r"]).max(), np.abs(s["u_l"]).max())),
    }


def feature_table(results: dict) -> pd.DataFrame:
    """results: {(trajectory, strategy, speed, neso): SimResult or None (diverged)} -> one row per run."""
    rows = []
    for (traj, ctrl, speed, neso), res in results.items():
        f = features(res) if isinstance(res, SimResult) else {"RMS_xy": math.nan, "RMS_theta": math.nan}
        rows.append({"trajectory": traj, "strategy": ctrl, "speed": speed, "neso": neso, **f})
    # the catalog's cell order whatever order the runs came in (ties are then broken the same way)
    return _cell_order(pd.DataFrame(rows))


def _cell_order(F: pd.DataFrame) -> pd.DataFrame:
    key = {**{p: i for i, p in enumerate(PATHS)}, **{s: i for i, s in enumerate(STRATEGIES)}}
    by = ["trajectory", "strategy", "speed", "neso"]
    return F.sort_values(by, key=lambda c: c.map(key) if c.name in ("trajectory", "strategy") else c).reset_index(
        drop=True
    )


def paper_features() -> pd.DataFrame:
    """The paper's Tables 3-8 (data/paper_tables.csv) as a feature table with RMS_xy and RMS_theta only:
    every claim that needs nothing else is judged on the paper's own numbers too."""
    P = pd.read_csv(PAPER_TABLES)
    F = P.pivot_table(index=["trajectory", "strategy", "speed", "neso"], columns="metric", values="value")
    F = F.reset_index()
    F.columns.name = None
    F["neso"] = F["neso"].astype(bool)
    return _cell_order(F)


def load_results(root: str | Path) -> dict:
    return {cell: load_cell(root, *cell) for cell in cells()}


# ------------------------------------------------------------------------------------------ claims
def _cells(F: pd.DataFrame, neso=None):
    d = F if neso is None else F[F.neso == neso]
    return d.groupby(["trajectory", "speed", "neso"])


def _lowest(F: pd.DataFrame, neso: bool) -> tuple[bool, str]:
    n = k = 0
    for _, g in _cells(F, neso):
        for m in ("RMS_xy", "RMS_theta"):
            n += 1
            k += g.loc[g[m].idxmin(), "strategy"] == "proposed"
    return k == n, f"proposed lowest in {k}/{n} cell-metrics"


def c_lowest_without(F):
    return _lowest(F, False)


def c_lowest_with(F):
    return _lowest(F, True)


def c_neso_reduces(F):
    parts, ok = [], True
    for c in STRATEGIES:
        d = F[F.strategy == c].pivot_table(
            index=["trajectory", "speed"], columns="neso", values=["RMS_xy", "RMS_theta"]
        )
        lower = int((d.xs(True, axis=1, level=1) < d.xs(False, axis=1, level=1)).to_numpy().sum())
        ok &= lower > d.size / 4  # a majority of the 18 comparisons
        parts.append(f"{c} {lower}/{d.size // 2}")
    return ok, "RMS lower with NESO: " + ", ".join(parts)


def c_neso_window(F):
    """Where the disturbance measurably raises the error (without NESO, in-window > IMPACT x the
    window before), NESO must cut the in-window error by >= 20 % in most runs of every strategy."""
    ok, parts = None, []  # None: the disturbance is visible in no run, so the claim cannot be judged
    for c in STRATEGIES:
        d = F[F.strategy == c].pivot_table(index=["trajectory", "speed"], columns="neso", values=["win_err", "pre_err"])
        hit = d[("win_err", False)] > IMPACT * d[("pre_err", False)]
        cut = d[("win_err", True)] < 0.8 * d[("win_err", False)]
        if hit.any():
            ok = (ok is not False) and int((cut & hit).sum()) > hit.sum() / 2
        parts.append(
            f"{c}: disturbance visible in {int(hit.sum())}/9 runs, NESO cuts it >= 20 % in {int((cut & hit).sum())}"
        )
    return ok, "; ".join(parts)


def c_speed(F):
    n = k = 0
    for _, g in F.groupby(["trajectory", "strategy", "neso"]):
        n += 1
        k += bool(np.all(np.diff(g.sort_values("speed")["RMS_xy"].to_numpy()) > 0))
    return k == n, f"RMS_xy increases with speed in {k}/{n} series"


def c_fastest(F):
    n = first = second = 0
    for _, g in _cells(F):
        n += 1
        order = g.sort_values("t_pos")["strategy"].tolist()
        first += order[0] == "proposed"
        second += order[0] == "proposed" and order[1] == "group1"
    return (
        first == n and second == n,
        f"proposed fastest to {POS_TOL} m in {first}/{n} runs, then Group 1 in {second}/{n}",
    )


def c_velocity_fastest(F):
    n = k = 0
    for _, g in _cells(F):
        n += 1
        k += g.loc[g["t_vel"].idxmin(), "strategy"] == "proposed"
    return k == n, f"proposed velocity errors settle first in {k}/{n} runs"


def c_square_oscillation(F):
    d = F[F.trajectory == "square"]
    ok, parts = True, []
    for neso in (False, True):
        g = d[d.neso == neso].pivot_table(index="speed", columns="strategy", values="overshoot")
        more = bool(((g["group1"] > g["proposed"]) & (g["group2"] > g["proposed"])).all())
        grows = all(bool(np.all(np.diff(g[c].to_numpy()) > 0)) for c in ("group1", "group2"))
        ok &= more and grows
        parts.append(
            f"NESO {'on' if neso else 'off'}: heading overshoot [rad] by speed "
            + "; ".join(f"{c} " + "/".join(f"{x:.3f}" for x in g[c]) for c in STRATEGIES)
        )
    return ok, " | ".join(parts)


def c_group2_square(F):
    d = F[(F.trajectory == "square") & (F.speed == max(speeds("square")))]
    worst = [d[d.neso == n].set_index("strategy")["RMS_xy"].idxmax() for n in (False, True)]
    return all(
        w == "group2" for w in worst
    ), f"highest RMS_xy on the square at {max(speeds('square'))} m/s: {worst} (NESO off, on)"


def c_low_speed_advantage(F):
    k, parts = 0, []
    d = F[F.neso == False]  # noqa: E712
    for traj in PATHS:
        g = d[d.trajectory == traj].pivot_table(index="speed", columns="strategy", values="RMS_xy")
        ratio = g["proposed"] / g[["group1", "group2"]].min(axis=1)
        k += ratio.idxmin() == min(speeds(traj))
        parts.append(f"{traj} " + "/".join(f"{r:.2f}" for r in ratio))
    return k == len(PATHS), "proposed / best baseline RMS_xy by speed: " + ", ".join(parts)


@dataclass(frozen=True)
class Claim:
    id: str
    source: str
    text: str
    evaluate: Callable[[pd.DataFrame], tuple[bool | None, str]]


CLAIMS = [
    Claim(
        "C1",
        "Abstract; 4.4",
        "Without NESO the proposed strategy has the lowest RMS at all speeds and on all paths",
        c_lowest_without,
    ),
    Claim("C2", "4.4", "With NESO the proposed strategy still has the lowest RMS in all cases", c_lowest_with),
    Claim("C3", "4.4", "Adding NESO generally decreases the errors of all strategies", c_neso_reduces),
    Claim("C4", "4.1 (Fig. 6d-f)", "NESO significantly reduces the impact of the disturbance", c_neso_window),
    Claim("C5", "4.1-4.4", "Tracking accuracy of all strategies decreases as the speed increases", c_speed),
    Claim(
        "C6",
        "Abstract; 4.1-4.3",
        "The proposed strategy converges to the trajectory fastest, followed by Group 1",
        c_fastest,
    ),
    Claim("C7", "4.1 (Fig. 7)", "The proposed dynamic controller tracks the target speed fastest", c_velocity_fastest),
    Claim(
        "C8",
        "4.3",
        "On the right-angle path both baselines oscillate, more so at higher speed; the proposed is more stable",
        c_square_oscillation,
    ),
    Claim("C9", "4.3-4.4", "Group 2 deteriorates most on the right-angle path at high speed", c_group2_square),
    Claim("C10", "4.4", "The proposed strategy's advantage is largest at low speed", c_low_speed_advantage),
]

# Verdicts stated in REPORT.md's ledger for the default configuration (checked by tests/test_claims.py).
EXPECTED = {
    "C1": "fails",
    "C2": "fails",
    "C3": "fails",
    "C4": "holds",
    "C5": "fails",
    "C6": "fails",
    "C7": "holds",
    "C8": "fails",
    "C9": "fails",
    "C10": "holds",
}


NOT_IN_TABLES = "not in the tables"


def judge(claim: Claim, F: pd.DataFrame) -> tuple[str, str]:
    """(verdict, evidence) of one claim on a feature table: holds, fails, n/a (cannot be judged, e.g. runs
    diverged), or NOT_IN_TABLES when the table lacks a feature the claim needs (the paper's tables hold RMS only)."""
    if F[["RMS_xy", "RMS_theta"]].isna().any().any():
        return "n/a", f"{int(F.RMS_xy.isna().sum())} runs diverged"
    try:
        ok, evidence = claim.evaluate(F)
    except KeyError as exc:
        return NOT_IN_TABLES, f"needs {exc.args[0]}"
    return ("n/a" if ok is None else ("holds" if ok else "fails")), evidence


def ledger(F: pd.DataFrame, paper: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per claim: our verdict and evidence; with ``paper`` (paper_features()) also the verdict the
    same claim function gives on the paper's own Tables 3-8."""
    rows = []
    for c in CLAIMS:
        verdict, evidence = judge(c, F)
        row = {"id": c.id, "source": c.source, "claim": c.text, "verdict": verdict, "evidence": evidence}
        if paper is not None:
            row["paper_verdict"], row["paper_evidence"] = judge(c, paper)
        row["test"] = f"tests/test_claims.py::test_claim[{c.id}]"
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--out", default="results/claims.csv")
    a = ap.parse_args(argv)
    F = feature_table(load_results(a.results))
    L = ledger(F, paper_features())
    write_text(a.out, L.to_csv(index=False))
    write_text(Path(a.out).with_name("features.csv"), F.to_csv(index=False, float_format="%.6g"))
    for r in L.itertuples():
        print(f"{r.id:4s} {r.verdict:6s} (paper's tables: {r.paper_verdict}) {r.claim} -- {r.evidence}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
