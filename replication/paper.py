"""The paper's design: the strategies, paths, speeds and NESO settings of Tables 3-8, the tables' and
figures' numbering, and labels.  Imports neither numba nor Hydra, so everything that only reads result
files (figures, tables, claims, report, studies) depends on this module and the result files alone.

Facts of the paper live here once (the strategies in the column order of Tables 3-8, the paths in the
order of Sections 4.1-4.3, the kinds of figure per path in the order of Figures 4-8); the speeds are read
from ``conf/trajectory/<path>.yaml`` (layout.speeds).
"""

from __future__ import annotations

from .layout import ROOT, speeds

PAPER_TABLES = ROOT / "data" / "paper_tables.csv"  # the only place the paper's numbers live

# column order of Tables 3-8; a strategy's position is also its integer code in the compiled loop
STRATEGIES = ("group2", "group1", "proposed")
STRATEGY_LABEL = {"group2": "Group 2 (AITSMC)", "group1": "Group 1 (FTNFTSMC)", "proposed": "This Paper (PTNFTSMC)"}
# Sections 4.1, 4.2, 4.3; a path's position is also its integer code in the compiled loop
PATHS = ("circle", "eight", "square")
PATH_LABEL = {"circle": "circular", "eight": "eight-shaped", "square": "right-angle"}
NESO = (False, True)
# Figures 4-8 (circle), 9-13 (eight), 14-18 (square): these kinds in this order (captions and drawing:
# reporting/captions.py, reporting/figures.py)
FIGURE_KINDS = ("paths_noneso", "paths_neso", "pose_errors", "velocity_errors", "control")
FIRST_TABLE, FIRST_FIGURE = 3, 4


def table_number(path: str, neso: bool) -> int:
    """Tables 3-5: the paths without NESO; Tables 6-8: with NESO."""
    return FIRST_TABLE + PATHS.index(path) + len(PATHS) * NESO.index(neso)


TABLES = {(p, n): table_number(p, n) for n in NESO for p in PATHS}


def cells() -> list[tuple[str, str, float, bool]]:
    """The 54 (path, strategy, speed, neso) cells of Tables 3-8."""
    return [(p, c, v, n) for p in PATHS for c in STRATEGIES for v in speeds(p) for n in NESO]


FIGURES = {
    FIRST_FIGURE + len(FIGURE_KINDS) * i + j: (p, kind)
    for i, p in enumerate(PATHS)
    for j, kind in enumerate(FIGURE_KINDS)
}


def figure_stem(number: int) -> str:
    path, kind = FIGURES[number]
    return f"fig{number:02d}_{path}_{kind}"
