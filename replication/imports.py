"""The package's import graph, read from the source files (no module is imported): which modules a module
imports, transitively, and a hash of those files.  Make rules depend on a module's sources (make.py), the
run store keys its entries by the sources that compute a run's features (analysis/store.py), and
tests/test_architecture.py checks the layers on the same graph.  A call ``import_all(__name__)``
(registry.py) counts as an import of every submodule of its package."""

from __future__ import annotations

import ast
import hashlib
from functools import cache
from pathlib import Path

from .layout import ROOT

PKG = ROOT / "replication"


def module_file(module: str) -> Path | None:
    """replication/<a>/<b>.py or replication/<a>/<b>/__init__.py of dotted ``module`` (relative to the
    package, '' for the package itself); None if it is not a module of the package."""
    base = PKG.joinpath(*module.split(".")) if module else PKG
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


@cache  # a module's file is read once per process (make.py asks for every module's sources)
def imports_of(module: str) -> frozenset[str]:
    """The package's modules that ``module`` imports directly (relative and absolute imports alike)."""
    f = module_file(module)
    if f is None:
        return frozenset()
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
    if f.name == "__init__.py" and _calls_import_all(f):
        found |= {f"{module}.{g.stem}".lstrip(".") for g in f.parent.glob("*.py") if g.name != "__init__.py"}
    return frozenset(m for m in found if module_file(m) is not None and m != module)


def _calls_import_all(f: Path) -> bool:
    return any(
        isinstance(n, ast.Call) and getattr(n.func, "id", None) == "import_all"
        for n in ast.walk(ast.parse(f.read_text()))
    )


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


def sources_hash(module: str) -> str:
    """sha256 (16 hex digits) over the paths and bytes of ``sources(module)``."""
    h = hashlib.sha256()
    for f in sources(module):
        h.update(f.encode() + b"\0" + (ROOT / f).read_bytes() + b"\0")
    return h.hexdigest()[:16]
