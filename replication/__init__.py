"""Replication package for Zhao, Zheng, Xu, Si, Zhang (2025), Mathematics 13(4), 649.

Layers (each imports only from the layers above it in this list, never from those below):

- top-level modules  ``schema`` (parameter declarations and checks), ``layout`` (repository and conf/),
                     ``paper`` (the paper's design: strategies, paths, speeds, tables, figures),
                     ``outputs`` (atomic writes), ``style`` (the figures' visual language)
- ``model``          the paper's equations: plant, disturbance, paths, the kinematic and dynamic laws, the
                     NESO, their parameter blocks, the state layout, metrics
- ``engine``         the compiled closed loop and its integrator, the run's parameters, the result type
- ``running``        configurations: Hydra composition, the table runner, sweeps, the CLI
- ``analysis``       features, tie band, claims ledger, readings and their search, theory, studies
- ``reporting``      Figures 4-18, Tables 3-8, REPORT.md, one run's figure, result comparison
- ``make``, ``bench``, ``__main__``   tools: the Make variables, the benchmark, ``python -m replication <command>``

The readers of results (``analysis`` except the modules that simulate, and ``reporting``) import neither
numba nor Hydra (tests/test_architecture.py).

Compilation cache.  numba decides whether a cached function is stale from the timestamp of the file that
defines it only, so ``closed_loop`` (engine/closed_loop.py) would keep an edited law (model/sliding_mode.py)
compiled in.  The cache therefore lives in a folder named by a hash of every source file of this package:
any edit gives a new folder and a fresh compilation, for make, the tests and direct ``python -m`` runs
alike.  The root is ``$REPLICATION_CACHE_DIR`` (made absolute; if unset or empty, ``.numba_cache/`` beside
the package, or ``~/.cache/replication`` if that is not writable); it overrides ``NUMBA_CACHE_DIR``.  numba
is told to use that folder only (``NUMBA_CACHE_LOCATOR_CLASSES``): when it cannot write there it would fall back to the
in-tree ``__pycache__``, keyed on file timestamps, and run an edited law's stale code.  If the folder
cannot be created or written, the run compiles into a private temporary folder removed at exit (no
persistent cache; ``CACHE_PROBLEM`` says why, and the runners print it); if not even that can be written,
the program stops with one line.
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import sys
import tempfile
from pathlib import Path

_PKG = Path(__file__).resolve().parent


def source_hash() -> str:
    """sha256 (16 hex digits) over the paths and bytes of every ``replication/**/*.py``."""
    h = hashlib.sha256()
    for f in sorted(_PKG.rglob("*.py")):
        h.update(f.relative_to(_PKG).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """The numba cache folder of this exact source tree."""
    root = os.environ.get("REPLICATION_CACHE_DIR", "").strip() or None  # set but empty: not set
    if root is None:
        root = _PKG.parent / ".numba_cache"
        if not os.access(root if root.exists() else root.parent, os.W_OK):
            root = Path.home() / ".cache" / "replication"
    return Path(root).expanduser().absolute() / source_hash()  # one folder whatever a thread's working folder


CACHE_PROBLEM: str | None = None  # why cache_dir() cannot be used (then the cache is a temporary folder)


def _unwritable(folder: Path) -> str | None:
    """None if ``folder`` can be created and written (as numba checks it: a temporary file), else why not."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        return exc.strerror or str(exc)
    return None


def _use_cache_dir() -> None:
    global CACHE_PROBLEM
    folder = cache_dir()
    CACHE_PROBLEM = _unwritable(folder)
    if CACHE_PROBLEM is not None:
        try:
            folder = Path(tempfile.mkdtemp(prefix=f"replication-uncached-{folder.name}-"))
        except OSError as exc:
            raise SystemExit(
                f"error: the compilation cache {folder} cannot be written ({CACHE_PROBLEM}), nor a temporary "
                f"folder ({exc.strerror or exc}): set REPLICATION_CACHE_DIR to a writable folder"
            ) from None
        atexit.register(shutil.rmtree, folder, True)
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    os.environ["NUMBA_CACHE_LOCATOR_CLASSES"] = "UserProvidedCacheLocator"
    if "numba" in sys.modules:  # numba read its config at import: make it read the folder again
        from numba.core import config

        config.reload_config()


_use_cache_dir()


def _log_stage(log: str, t0: float) -> None:
    """At exit of ``python -m replication.<module> ...``: one line appended to ``log`` (end time, wall seconds
    since the package was imported, the process's CPU seconds (user + system, all threads), the integration
    steps and core-seconds of its compiled loops (engine/watch.py TALLY), module, arguments); what ``make
    bench`` reads (stages.py)."""
    import time

    main = getattr(sys.modules.get("__main__"), "__spec__", None)
    name = getattr(main, "name", "") or ""
    if not name.startswith(__name__ + "."):
        return
    wall = time.perf_counter() - t0
    t = os.times()
    cpu = t.user + t.system  # this process only: a joblib launcher's workers are not in it
    tally = getattr(sys.modules.get(f"{__name__}.engine.watch"), "TALLY", None)  # never imported here: no numba
    steps, sim = (tally.steps, tally.seconds) if tally is not None else (0, 0.0)
    fields = [time.strftime("%Y-%m-%dT%H:%M:%S"), f"{wall:.3f}", f"{cpu:.3f}", str(steps), f"{sim:.6f}", name]
    line = "\t".join([*fields, " ".join(sys.argv[1:])])
    try:
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        with open(log, "a") as f:  # one short write in append mode: whole lines from parallel recipes
            f.write(line.replace("\n", " ") + "\n")
    except OSError:
        pass  # a timing log must never fail a run


# The Makefile sets REPLICATION_STAGE_LOG: every command of a recipe records its wall time there.
if os.environ.get("REPLICATION_STAGE_LOG"):
    import time as _time

    atexit.register(_log_stage, os.environ["REPLICATION_STAGE_LOG"], _time.perf_counter())
# Parallelism comes from jobs (threads of the batch runner, launcher workers); idle BLAS threads would
# only spin against them.  Effective when the package is imported before numpy (every entry point).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def __getattr__(name: str):
    """``from replication import SimResult``: the result type, imported on first use."""
    if name == "SimResult":  # by name: no module of the package depends on this convenience import
        import importlib

        return importlib.import_module(".engine.result", __name__).SimResult
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
