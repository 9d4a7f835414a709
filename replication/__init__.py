"""Replication package for Zhao, Zheng, Xu, Si, Zhang (2025), Mathematics 13(4), 649.

Layers (each imports only from the layers above it in this list, never from those below):

- top-level modules  ``schema`` (parameter declarations and checks), ``layout`` (repository and conf/),
                     ``paper`` (the paper's design: strategies, paths, speeds, tables, figures),
                     ``outputs`` (atomic writes), ``style`` (the figures' visual language), ``jit`` (the
                     compiled functions' decorator and cache folder)
- ``model``          the paper's equations: plant, disturbance, paths, the kinematic and dynamic laws, the
                     NESO, their parameter blocks, the state layout, metrics
- ``engine``         the compiled closed loop and its integrator, the run's parameters, the result type
- ``running``        configurations: Hydra composition, the table runner, sweeps, the CLI
- ``analysis``       features, tie band, claims ledger, readings and their search, theory, studies
- ``reporting``      Figures 4-18, Tables 3-8, REPORT.md, one run's figure, result comparison
- ``api``, ``make``, ``bench``, ``__main__``   tools: the Python API (``replication.simulate``, without Hydra at
                     the call site), the Make lists, the benchmark, ``python -m replication <command>`` (the
                     ``replication`` console script)

The readers of results (``analysis`` except the modules that simulate, and ``reporting``) import neither
numba nor Hydra (tests/test_architecture.py).  Importing the package changes nothing in the process: the
compiled functions choose their cache folder themselves (``jit``), and the command line
(``python -m replication``) sets what a command needs.
"""

from __future__ import annotations

__all__ = ["ConfigError", "RunParams", "SimResult", "SimulationDiverged", "parameters", "simulate"]

# name -> the module that defines it, imported on first use (by name: an import statement here would make
# every module depend on them); importing the package loads neither numba nor Hydra
_WHERE = {
    "simulate": ".api",
    "parameters": ".api",
    "SimResult": ".engine.result",
    "RunParams": ".engine.params",
    "SimulationDiverged": ".engine.simulation",
    "ConfigError": ".schema",
}


def __getattr__(name: str):
    """The public API (``__all__``), each name imported from its module on first use."""
    if name in _WHERE:
        import importlib

        return getattr(importlib.import_module(_WHERE[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
