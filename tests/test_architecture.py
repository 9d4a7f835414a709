"""The layers of the package are visible and respected: every module imports only from its own layer or
the layers below it (replication/__init__.py lists them), the import graph has no cycle, no module is
much over 400 lines, and the readers of results load neither numba nor Hydra."""

from __future__ import annotations

import subprocess
import sys

import pytest

from replication.imports import imports_of, module_file, modules

FOUNDATION = ("", "schema", "layout", "paper", "outputs", "style", "registry", "imports", "jit")
LAYERS = {"model": 1, "engine": 2, "running": 3, "analysis": 4, "reporting": 5}
TOOLS = ("make", "bench", "api", "__main__")
# the modules that only read result files (the analysis modules that simulate are search, theory,
# sensitivity, convergence)
READERS = [
    m
    for m in modules()
    if m.startswith("reporting")
    or m.startswith("analysis.studies")
    or m in ("analysis.features", "analysis.band", "analysis.claims", "analysis.readings")
]


def layer(module: str) -> int:
    if module in FOUNDATION:
        return 0
    if module in TOOLS:
        return 6
    top = module.split(".")[0]
    assert top in LAYERS, f"replication.{module} belongs to no layer: put it in a layer's folder"
    return LAYERS[top]


@pytest.mark.parametrize("module", [m for m in modules() if m])
def test_imports_go_down_the_layers_only(module):
    up = [m for m in imports_of(module) if layer(m) > layer(module)]
    assert not up, f"replication.{module} (layer {layer(module)}) imports from a higher layer: {up}"


def test_the_import_graph_has_no_cycle():
    graph = {m: imports_of(m) for m in modules()}
    state: dict[str, int] = {}

    def visit(m, path):
        if state.get(m) == 1:
            cycle = path[path.index(m) :] + [m]
            pytest.fail("import cycle: " + " -> ".join(cycle))
        if state.get(m) == 2:
            return
        state[m] = 1
        for n in sorted(graph.get(m, ())):
            visit(n, [*path, m])
        state[m] = 2

    for m in graph:
        visit(m, [])


@pytest.mark.parametrize("module", [m for m in modules() if m])
def test_no_module_is_much_over_400_lines(module):
    n = len(module_file(module).read_text().splitlines())
    assert n <= 420, f"replication.{module} has {n} lines: split it by responsibility"


def test_the_readers_of_results_load_neither_numba_nor_hydra():
    code = (
        "import importlib, sys\n"
        f"for m in {READERS!r}:\n"
        "    importlib.import_module('replication.' + m)\n"
        "bad = sorted(k for k in sys.modules if k.split('.')[0] in ('numba', 'hydra', 'omegaconf', 'llvmlite'))\n"
        "print(' '.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert len(READERS) > 10 and not out, f"importing the readers of results loaded: {out}"
