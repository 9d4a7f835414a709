"""Shared names of the replication: strategies, paths, speeds, the tables' and figures' layout, run
naming, labels and the ablation studies.  Imports neither numba nor Hydra, so everything that only reads
result files (figures, tables, claims, report, aggregate) depends on this module and result files alone.

Facts of the paper live here once (the strategies in the column order of Tables 3-8, the paths in the
order of Sections 4.1-4.3, the kinds of figure per path in the order of Figures 4-8); facts of the
configuration are read from ``conf/`` (the speeds from ``conf/trajectory/<path>.yaml``, the studies from
``conf/study/*.yaml`` with the title each file declares).

    python -m replication.catalog make      # the Make variables derived from these (see Makefile)
"""

from __future__ import annotations

import sys
from functools import cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
CONF_DIR = ROOT / "conf"
PAPER_TABLES = ROOT / "data" / "paper_tables.csv"  # the only place the paper's numbers live

# column order of Tables 3-8; a strategy's position is also its integer code in the compiled loop
STRATEGIES = ("group2", "group1", "proposed")
STRATEGY_LABEL = {"group2": "Group 2 (AITSMC)", "group1": "Group 1 (FTNFTSMC)", "proposed": "This Paper (PTNFTSMC)"}
# Sections 4.1, 4.2, 4.3; a path's position is also its integer code in the compiled loop
PATHS = ("circle", "eight", "square")
PATH_LABEL = {"circle": "circular", "eight": "eight-shaped", "square": "right-angle"}
NESO = (False, True)
# Figures 4-8 (circle), 9-13 (eight), 14-18 (square): these kinds in this order, with their captions
# ({n}: the path's label); figures.DRAW says how each kind is drawn
FIGURE_KINDS = {
    "paths_noneso": "Tracking trajectories of the {n} path without NESO (inset: the square zoomed, 0.3 m wide, "
    "in the middle of the disturbance window; dot and arrow: start pose and heading; arrowhead on the reference: "
    "direction of travel). The proposed robot first backs up: with the command filter started on the kinematic "
    "law's V_c(0) (D-INIT) its v_c turns negative within 0.1 s (z integrates -k2 atan(e_y) while e_y is large) "
    "and the dynamic law follows; started at rest (reading.filter_start=rest) it does not reverse",
    "paths_neso": "Tracking trajectories of the {n} path with NESO (inset, markers and start-up as in the figure "
    "without NESO)",
    "pose_errors": "Pose errors |e_x|, |e_y|, |e_theta| (log axes, four decades) in tracking the {n} path: (a-c) "
    "without NESO, (d-f) with NESO; grey: the disturbance window; each row shares its y-range",
    "velocity_errors": "Velocity errors |e_v|, |e_omega| (log axes) and the speed v against v_ref in tracking the "
    "{n} path: (a-c) without NESO, (d-f) with NESO; grey: the disturbance window. The proposed law's e_v stays "
    "near 1e-7 outside the window because its command V_c oscillates together with v (the limit cycle of the "
    "control figure); the oscillation shows in v",
    "control": "Armature voltages u_r, u_l of the three strategies on the {n} path: (a-c) without NESO, (d-f) with "
    "NESO; linear axes clipped to the operating range, the clipped peaks (unsaturated: the paper's runs have no "
    "limit) written in each panel; dotted: the Qbot 2's +-12 V supply; inset: the proposed law's band, a limit "
    "cycle of its sig() terms with the command filter, late in the run (frequency and peak-to-peak of the "
    "record, sampled at 100 Hz: a faster cycle would show aliased)",
}
FIRST_TABLE, FIRST_FIGURE = 3, 4


@cache
def speeds(path: str) -> tuple[float, ...]:
    """The paper's three speeds [m/s] of a path (speed_level 0, 1, 2), from conf/trajectory/<path>.yaml."""
    return tuple(float(v) for v in yaml.safe_load((CONF_DIR / "trajectory" / f"{path}.yaml").read_text())["speeds"])


def table_number(path: str, neso: bool) -> int:
    """Tables 3-5: the paths without NESO; Tables 6-8: with NESO."""
    return FIRST_TABLE + PATHS.index(path) + len(PATHS) * NESO.index(neso)


TABLES = {(p, n): table_number(p, n) for n in NESO for p in PATHS}


def cells() -> list[tuple[str, str, float, bool]]:
    """The 54 (path, strategy, speed, neso) cells of Tables 3-8."""
    return [(p, c, v, n) for p in PATHS for c in STRATEGIES for v in speeds(p) for n in NESO]


def run_name(path: str, strategy: str, speed: float, neso: bool) -> str:
    """Folder name of a table-cell run; conf/config.yaml's ``run_name`` spells the same (a test checks)."""
    return f"{path}_{strategy}_v{speed}_neso{neso}"


def run_file(root: str | Path, path: str, strategy: str, speed: float, neso: bool) -> Path:
    return Path(root) / run_name(path, strategy, speed, neso) / "result.npz"


def load_cell(root: str | Path, path: str, strategy: str, speed: float, neso: bool):
    """The table runner's result of one cell, checked: written by replication.batch (no sweep overrides)
    for this very cell; anything else stops with a message naming the file."""
    from .result import SimResult

    f = run_file(root, path, strategy, speed, neso)
    if not f.exists():
        raise SystemExit(f"error: {f} is missing: run `make results` (or python -m replication.batch)")
    res = SimResult.load(f)
    c = res.config
    got = (c["trajectory"]["name"], c["controller"]["name"], float(c["speed"]), bool(c["neso"]))
    if got != (path, strategy, float(speed), bool(neso)) or "overrides" in c:
        raise SystemExit(
            f"error: {f} is not the table runner's result for cell {(path, strategy, speed, neso)} "
            f"(it holds {got}{', written by a sweep' if 'overrides' in c else ''}): "
            "rerun `make results` after removing it"
        )
    return res


FIGURES = {
    FIRST_FIGURE + len(FIGURE_KINDS) * i + j: (p, kind)
    for i, p in enumerate(PATHS)
    for j, kind in enumerate(FIGURE_KINDS)
}


def figure_stem(number: int) -> str:
    path, kind = FIGURES[number]
    return f"fig{number:02d}_{path}_{kind}"


# ------------------------------------------------------------------------------------------ studies
STUDY_DIR = CONF_DIR / "study"


def studies() -> list[str]:
    """The ablation studies: every conf/study/*.yaml (sorted by name)."""
    return sorted(p.stem for p in STUDY_DIR.glob("*.yaml"))


@cache
def study_title(name: str) -> str:
    """The ``study_title`` a study file declares (its REPORT.md heading)."""
    return str(yaml.safe_load((STUDY_DIR / f"{name}.yaml").read_text())["study_title"])


def sources(module: str) -> list[str]:
    """The package's source files that ``replication.<module>`` imports, transitively (itself included),
    found by reading their import statements: what a Make rule running that module depends on."""
    import ast

    pkg = ROOT / "replication"
    todo, seen = [module], set()
    while todo:
        m = todo.pop()
        if m in seen or not (pkg / f"{m}.py").exists():
            continue
        seen.add(m)
        for node in ast.walk(ast.parse((pkg / f"{m}.py").read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                todo += [node.module] if node.module else [a.name for a in node.names]
    return sorted(f"replication/{m}.py" for m in seen | {"__init__"})


def make_variables() -> str:
    """Make variable definitions (the Makefile includes them, so it never types these lists)."""
    from . import cache_dir

    lines = [
        f"STRATEGIES := {' '.join(STRATEGIES)}",
        f"PATHS := {' '.join(PATHS)}",
        f"STUDIES := {' '.join(studies())}",
        f"CACHE_DIR := {cache_dir()}",
    ]
    for m in sorted(f.stem for f in (ROOT / "replication").glob("*.py") if f.stem != "__init__"):
        lines.append(f"SRC_{m} := {' '.join(sources(m))}")
    for p in PATHS:
        lines.append(
            f"RUNS_{p} := "
            + " ".join(
                f"results/runs/{run_name(p, c, v, n)}/result.npz" for c in STRATEGIES for v in speeds(p) for n in NESO
            )
        )
    lines.append("FIGURE_NUMBERS := " + " ".join(f"{n:02d}" for n in sorted(FIGURES)))
    for n, (p, _) in sorted(FIGURES.items()):
        lines.append(f"FIGURE_{n:02d} := {figure_stem(n)}")
        lines.append(f"FIGURE_PATH_{n:02d} := {p}")
    lines.append("TABLE_NUMBERS := " + " ".join(str(n) for n in sorted(TABLES.values())))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv != ["make"]:
        print("usage: python -m replication.catalog make", file=sys.stderr)
        return 2
    sys.stdout.write(make_variables())
    return 0


if __name__ == "__main__":
    sys.exit(main())
