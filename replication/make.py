"""The Make variables of the pipeline, derived from the package and ``conf/`` so that the Makefile types no
list: the strategies, paths, run files, figures, studies, the compilation cache folder, and each module's
source files (found from its import statements).

    python -m replication make      # what the Makefile includes (.build/targets.mk)
"""

from __future__ import annotations

import sys

from .engine.result import run_name
from .imports import module_file, modules, sources
from .layout import studies
from .paper import FIGURES, NESO, PATHS, STRATEGIES, TABLES, figure_stem, speeds


def make_variables() -> str:
    """Make variable definitions (the Makefile includes them, so it never types these lists)."""
    from . import cache_dir

    lines = [
        f"STRATEGIES := {' '.join(STRATEGIES)}",
        f"PATHS := {' '.join(PATHS)}",
        f"STUDIES := {' '.join(studies())}",
        f"CACHE_DIR := {cache_dir()}",
    ]
    for m in modules():
        if m:
            lines.append(f"SRC_{m} := {' '.join(sources(m))}")
    for s in studies():  # a study's aggregation runs analysis/studies/<s>.py if it has one (imported by name)
        own = f"analysis.studies.{s}"
        extra = sources(own) if module_file(own) else []
        lines.append(f"SRC_study_{s} := {' '.join(sorted(set(sources('analysis.studies.aggregate')) | set(extra)))}")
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
    if argv:
        print("usage: python -m replication make", file=sys.stderr)
        return 2
    sys.stdout.write(make_variables())
    return 0


if __name__ == "__main__":
    sys.exit(main())
