"""The paper's design, read from its own Tables 3-8 (data/paper_tables.csv, the only place the paper's
numbers live): the strategies in the column order of the tables, the paths in the order of Sections
4.1-4.3, each path's speeds, the NESO settings, the metrics and the tables' numbers; and the numbering of
Figures 4-18.  What Tables 3-8, Figures 4-18 and the claims ledger compare is this design; what can run
is what conf/ declares (layout.py), so a controller or path added there changes none of them.

Imports neither numba nor Hydra, so everything that only reads result files depends on this module and
the result files alone.
"""

from __future__ import annotations

import csv
from functools import cache

from .layout import ROOT, label

PAPER_TABLES = ROOT / "data" / "paper_tables.csv"


@cache
def _rows() -> tuple[dict, ...]:
    with PAPER_TABLES.open(newline="") as fh:
        return tuple(csv.DictReader(fh))


def _unique(values) -> tuple:
    return tuple(dict.fromkeys(values))


def _by_table(rows) -> list[dict]:
    return sorted(rows, key=lambda r: int(r["table"]))


# the design, in the order the paper prints it
STRATEGIES: tuple[str, ...] = _unique(r["strategy"] for r in _rows())  # column order of Tables 3-8
PATHS: tuple[str, ...] = _unique(r["trajectory"] for r in _by_table(_rows()))  # Sections 4.1, 4.2, 4.3
NESO: tuple[bool, ...] = tuple(sorted({r["neso"] == "true" for r in _rows()}))  # without, with
METRICS: tuple[str, ...] = _unique(r["metric"] for r in _rows())  # RMS_xy, RMS_theta
TABLES: dict[tuple[str, bool], int] = {(r["trajectory"], r["neso"] == "true"): int(r["table"]) for r in _rows()}


@cache
def speeds(path: str) -> tuple[float, ...]:
    """The paper's speeds [m/s] of ``path``, slowest first."""
    return tuple(sorted({float(r["speed"]) for r in _rows() if r["trajectory"] == path}))


def cells() -> list[tuple[str, str, float, bool]]:
    """The (path, strategy, speed, neso) cells of Tables 3-8, in the tables' order."""
    return [(p, c, v, n) for p in PATHS for c in STRATEGIES for v in speeds(p) for n in NESO]


# cell-metrics compared per strategy: the table cells of one strategy times the metrics (18 x 2 = 36)
N_CELL_METRICS = len(cells()) // len(STRATEGIES) * len(METRICS)

STRATEGY_LABEL = {s: label("controller", s) for s in STRATEGIES}
PATH_LABEL = {p: label("trajectory", p) for p in PATHS}

# Figures 4-8 (circle), 9-13 (eight), 14-18 (square): these kinds in this order (captions and drawing:
# reporting/captions.py, reporting/figures.py)
FIGURE_KINDS = ("paths_noneso", "paths_neso", "pose_errors", "velocity_errors", "control")
FIRST_FIGURE = 4
FIGURES = {
    FIRST_FIGURE + len(FIGURE_KINDS) * i + j: (p, kind)
    for i, p in enumerate(PATHS)
    for j, kind in enumerate(FIGURE_KINDS)
}


def figure_stem(number: int) -> str:
    path, kind = FIGURES[number]
    return f"fig{number:02d}_{path}_{kind}"
