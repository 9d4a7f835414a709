"""The Make variables of the pipeline, derived from the package and ``conf/`` so that the Makefile types no
list: the strategies, paths, run files, figures, studies, the compilation cache folder, and each module's
source files (found from its import statements).

    python -m replication make      # what the Makefile includes (.build/targets.mk)
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

from .engine.result import run_name
from .layout import ROOT, studies
from .paper import FIGURES, NESO, PATHS, STRATEGIES, TABLES, figure_stem, speeds

PKG = ROOT / "replication"


def module_file(module: str) -> Path | None:
    """replication/<a>/<b>.py or replication/<a>/<b>/__init__.py of dotted ``module`` (relative to the
    package, '' for the package itself); None if it is not a module of the package."""
    base = PKG.joinpath(*module.split(".")) if module else PKG
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def imports_of(module: str) -> set[str]:
    """The package's modules that ``module`` imports directly (relative and absolute imports alike)."""
    f = module_file(module)
    if f is None:
        return set()
    package = module if f.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(f.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".") if package else []
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join([*parts, *([node.module] if node.module else [])])
            elif node.module and (node.module == "replication" or node.module.startswith("replication.")):
                base = node.module.removeprefix("replication").lstrip(".")
            else:
                continue
            found.add(base)
            found |= {f"{base}.{a.name}".lstrip(".") for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {
                a.name.removeprefix("replication").lstrip(".") for a in node.names if a.name.startswith("replication")
            }
    return {m for m in found if module_file(m) is not None and m != module}


def parents(module: str) -> list[str]:
    """The packages whose __init__ runs when ``module`` is imported ('' is replication itself)."""
    parts = module.split(".") if module else []
    return [".".join(parts[:i]) for i in range(len(parts))]


def sources(module: str) -> list[str]:
    """The source files that importing ``replication.<module>`` runs, transitively (itself and the packages
    it sits in included): what a Make rule running that module depends on."""
    todo, seen = [module], set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo += [*imports_of(m), *parents(m)]
    return sorted(str(module_file(m).relative_to(ROOT)) for m in seen)


def modules() -> list[str]:
    """Every module of the package, dotted relative to it ('analysis.claims'; packages by their name)."""
    out = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        out.append(".".join(parts))
    return out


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
