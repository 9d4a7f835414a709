"""The numerical floor of the error signals of Figures 6/7, 11/12 and 16/17, measured by halving the step.

    python -m replication.reporting.floors [--results results/runs] [--half results/hirate_halfstep/runs]

Reads the 54 table runs (h = 1e-3 s, recorded every 10 ms) and the same runs at h/2, recorded every 1 ms for
the voltage figures (``make`` runs them into results/hirate_halfstep/) and read here at the table runs'
record instants only (every tenth sample: the same states as a run at h/2 recorded every 10 ms).
Per path and group of signals (pose errors, velocity errors):
The settled level of a signal is its median |.| over the last fifth of the run (after the disturbance
window; on the square from 0.05 T after the last corner).  A level is *set by the step* when halving h moves it by
more than a factor of two: a continuous-time level would move by about 1/16 (RK4).  Per group of signals
the numerical floor is the highest level set by the step (none: no level is),
and each figure's log floor per group is derived from its own path's levels (``plot_floor``), so that no
path's axes spend decades on levels only another path reaches.
Writes results/numerical_floor.json (atomically); figures and captions read it.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from ..engine.result import load_cell
from ..outputs import write_text
from ..paper import PATHS, STRATEGIES, speeds

GROUPS = {"pose": ("e_x", "e_y", "e_theta"), "velocity": ("e_v", "e_omega")}
SETTLED = 0.8  # the settled part of a run: t >= SETTLED * T
STEP_SET = 2.0  # a level that moves by more than this factor when h is halved is the integrator's
FILE = "results/numerical_floor.json"


def settled_level(r, name: str, every: int = 1) -> float:
    """The median |r[name]| over t >= SETTLED T, from every ``every``-th recorded sample."""
    t = r["t"][::every]
    return float(np.median(np.abs(r[name][::every][t >= SETTLED * t[-1]])))


def _every(a, b) -> int:
    """How many of b's samples per sample of a, b recording on every one of a's instants [s]."""
    every = max(1, round(a.config["sim"]["record_dt"] / b.config["sim"]["record_dt"]))
    tb = b["t"][::every]
    if len(tb) != len(a["t"]) or not np.allclose(tb, a["t"], rtol=0, atol=1e-9):
        raise SystemExit(
            f"error: the runs at h/2 (record every {b.config['sim']['record_dt']:g} s) are not recorded on the "
            f"instants of the table runs (every {a.config['sim']['record_dt']:g} s): run them again (make figures)"
        )
    return every


def measure(results: str | Path, half: str | Path) -> dict:
    """Per path and group: every run's settled level at h and h/2, the floor (highest step-set level) and
    the lowest settled level; the step of each file set."""
    out = {}
    step = half_step = None
    for p in PATHS:
        out[p] = {}
        for group, names in GROUPS.items():
            step, half_step, out[p][group] = _group(results, half, p, names)
    return {"step": step, "half_step": half_step, "factor": STEP_SET, "settled_from": SETTLED, "paths": out}


def _group(results, half, p: str, names) -> tuple[float, float, dict]:
    """(h, h/2, the group's levels on path p)."""
    rows, step, half_step = [], None, None
    for c in STRATEGIES:
        for v in speeds(p):
            for neso in (False, True):
                a, b = load_cell(results, p, c, v, neso), load_cell(half, p, c, v, neso)
                step, half_step, every = a.config["sim"]["step"], b.config["sim"]["step"], _every(a, b)
                for n in names:
                    la, lb = settled_level(a, n), settled_level(b, n, every)
                    moved = la / lb if lb > 0 else math.inf
                    rows.append(
                        dict(path=p, strategy=c, speed=v, neso=neso, signal=n, level=la, level_half=lb)
                        | {"step_set": bool(max(moved, 1 / moved) > STEP_SET)}
                    )
    step_set = [r for r in rows if r["step_set"]]
    top = max(step_set, key=lambda r: r["level"]) if step_set else None
    per_strategy = {
        c: max((r for r in step_set if r["strategy"] == c), key=lambda r: r["level"], default=None) for c in STRATEGIES
    }
    return (
        step,
        half_step,
        {
            "floor": top["level"] if top else None,
            "floor_run": top,
            "step_set_runs": sorted({(r["path"], r["strategy"], r["speed"], r["neso"]) for r in step_set}),
            "highest_step_set_per_strategy": per_strategy,
            "lowest_level": min(rows, key=lambda r: r["level"] if r["level"] > 0 else math.inf),
            "runs": len({(r["strategy"], r["speed"], r["neso"]) for r in rows}),
        },
    )


def load(path: str | Path = FILE) -> dict:
    f = Path(path)
    if not f.exists():
        raise SystemExit(f"error: {f} is missing: run `make figures` (python -m replication.reporting.floors)")
    return json.loads(f.read_text())


def plot_floor(floors: dict, group: str, path: str) -> tuple[float, bool]:
    """(the group's log floor on ``path``, whether it is a numerical floor).  With a step-set level: the
    decade above the highest one, so every step-set level lies below it.  Without: the decade of the lowest
    settled level, so the axes show every settled level and nothing drawn is the integrator's."""
    g = floors["paths"][path][group]
    if g["floor"] is not None:
        return 10.0 ** math.ceil(math.log10(g["floor"])), True
    return 10.0 ** math.floor(math.log10(g["lowest_level"]["level"])), False


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--half", default="results/hirate_halfstep/runs")
    ap.add_argument("--out", default=FILE)
    a = ap.parse_args(argv)
    write_text(a.out, json.dumps(measure(a.results, a.half), indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
