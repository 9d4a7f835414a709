"""Figures 4-18 of the paper, drawn from result files only (no simulation here).

    python -m replication figures 4 [5 ...] [--results results/runs] [--out figures]
    python -m replication figures all

Per trajectory (circle 4-8, eight 9-13, square 14-18), in the paper's order: paths without NESO and with
NESO, their zooms from the same runs recorded at 1 kHz (pathplots.py), pose errors and velocity errors from
the 1 kHz record on log axes with one floor per path and group of signals (timeseries.py, reading
results/numerical_floor.json), armature voltages from the 1 kHz record with the proposed law's oscillation
and the corner spikes measured, the oscillation again at half the step (voltages.py).
The style (style.py) is shared with the study figures.  PDF and PNG, written atomically.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..outputs import save_figure  # noqa: E402
from ..paper import FIGURES, figure_stem  # noqa: E402
from ..style import STYLE  # noqa: E402
from . import floors  # noqa: E402
from .figbase import HIRATE, HIRATE_HALF, RESULTS, Runs  # noqa: E402
from .pathplots import paths  # noqa: E402
from .timeseries import pose_errors, velocity_errors  # noqa: E402
from .voltages import control  # noqa: E402


def draw_kind(kind: str, traj: str, results=RESULTS, hirate=HIRATE, floors_file=floors.FILE, hirate_half=HIRATE_HALF):
    """The figure of ``kind`` (paper.FIGURE_KINDS) for path ``traj``, from the files it reads."""
    runs = Runs(results, traj)
    hi = Runs(hirate, traj).same_runs_as(runs)  # every figure draws or measures the 1 kHz record somewhere
    if kind in ("paths_noneso", "paths_neso"):
        return paths(runs, kind == "paths_neso", hi)
    if kind == "pose_errors":
        return pose_errors(hi, floors.load(floors_file))
    if kind == "velocity_errors":
        return velocity_errors(hi, floors.load(floors_file))
    if kind == "control":
        return control(hi, runs, Runs(hirate_half, traj).same_runs_at_another_step(hi))
    raise ValueError(f"no drawing for figure kind {kind!r}")


def draw(
    number: int, results=RESULTS, out="figures", hirate=HIRATE, floors_file=floors.FILE, hirate_half=HIRATE_HALF
) -> list[Path]:
    traj, kind = FIGURES[number]
    with plt.rc_context(STYLE):
        fig = draw_kind(kind, traj, results, hirate, floors_file, hirate_half)
        paths_out = save_figure(fig, Path(out) / figure_stem(number))
        plt.close(fig)
    return paths_out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("numbers", nargs="+", help="figure numbers 4-18, or 'all'")
    ap.add_argument("--results", default=RESULTS)
    ap.add_argument("--hirate", default=HIRATE, help="the same runs recorded at 1 kHz (voltage figures)")
    ap.add_argument("--hirate-half", default=HIRATE_HALF, help="the same runs at h/2 recorded at 1 kHz (voltages)")
    ap.add_argument("--floors", default=floors.FILE, help="the numerical floors (pose and velocity figures)")
    ap.add_argument("--out", default="figures")
    a = ap.parse_args(argv)
    numbers = sorted(FIGURES) if a.numbers == ["all"] else [int(n) for n in a.numbers]
    for n in numbers:
        if n not in FIGURES:
            ap.error(f"figure {n} is not one of {min(FIGURES)}-{max(FIGURES)}")
        draw(n, a.results, a.out, a.hirate, a.floors, a.hirate_half)
    return 0


if __name__ == "__main__":
    sys.exit(main())
