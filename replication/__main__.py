"""``python -m replication <command> [arguments]``: every program of the package by its short name.

    python -m replication simulate trajectory=eight speed_level=1     # = python -m replication.running.simulate
    python -m replication batch                                       # the 54 table runs
    python -m replication                                             # lists the commands
    replication simulate ...                                          # the same (pyproject's console script)

A command is a module of the package with a ``main()``, named by its file name (found, not listed here).
"""

from __future__ import annotations

import ast
import importlib
import os
import re
import sys

from .imports import PKG, module_file, modules


def commands() -> dict[str, str]:
    """{short name: dotted module} of every module that defines a top-level ``main``."""
    out = {}
    for m in modules():
        f = module_file(m)
        if not m or f.name == "__main__.py":
            continue
        tree = ast.parse(f.read_text())
        if any(isinstance(n, ast.FunctionDef) and n.name == "main" for n in tree.body):
            name = m.rpartition(".")[2] if f.name != "__init__.py" else m.replace(".", "_")
            assert name not in out, f"two commands named {name}: {out[name]}, {m}"
            out[name] = m
    return out


def summary(doc: str) -> str:
    """The first sentence of a docstring's first paragraph, whatever its line breaks (a description cut at
    the end of the docstring's first line stopped mid-sentence)."""
    first = " ".join(doc.split("\n\n")[0].split())
    m = re.match(r"(.+?[.!?])(\s|$)", first)
    return m.group(1) if m else first


# Parallelism comes from jobs (threads of the batch runner, launcher workers); idle BLAS threads would only
# spin against them.  Set before a command imports numpy (a user's own setting wins).
SINGLE_THREADED_BLAS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    for var in SINGLE_THREADED_BLAS:
        os.environ.setdefault(var, "1")
    found = commands()
    if not argv or argv[0] not in found:
        print("usage: python -m replication <command> [arguments]; commands:", file=sys.stderr)
        for name, m in sorted(found.items()):
            print(
                f"  {name:16s} {summary(ast.get_docstring(ast.parse(module_file(m).read_text())) or '')}",
                file=sys.stderr,
            )
        return 0 if not argv else 2
    module = importlib.import_module(f"{PKG.name}.{found[argv[0]]}")
    sys.argv = [f"{PKG.name} {argv[0]}", *argv[1:]]
    return module.main() or 0


if __name__ == "__main__":
    sys.exit(main())
