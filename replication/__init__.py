"""Replication package for Zhao, Zheng, Xu, Si, Zhang (2025), Mathematics 13(4), 649.

Where is what (each module is named for the paper's object it implements):

- ``nonlinearities``  sig, sat and fal (shared by every law)
- ``gains``           Lemma 1's predefined-time gains and the NESO's bandwidth gains (derived gains)
- ``plant``           full-order WMR + DC-motor physics, eqs (3)-(6), and the reduced model (7)
- ``disturbance``     the Gaussian disturbance of Section 4.1 and the levels at which it can enter
- ``trajectory``      circle, figure-eight and right-angle references of Sections 4.1-4.3
- ``kinematic``       Theorem 1 (eqs 14-17) and the classical kinematic law of Groups 1 and 2
- ``command_filter``  how V_c, dV_c/dt and d2V_c/dt2 are formed for the dynamic laws
- ``sliding_mode``    Theorem 2 PTNFTSMC (35-40), Group 1 FTNFTSMC, Group 2 AITSMC
- ``observer``        the NESO, eqs (24)-(30)
- ``state``           the named layout of the closed-loop state and of the recorded signals
- ``schema``          ``param(...)`` declarations, generic validation, kernel types built from the dataclasses
- ``params``          frozen parameter dataclasses (fields = YAML keys), their ranges and derived gains
- ``simulation``      the closed loop and its fixed-step integrator
- ``theory``          the reduced loops of the proofs and measured settling times against T1, T2, T3
- ``metrics``         RMS_xy and RMS_theta of Section 4, the settling-time definition
- ``result``          the one result type, saved with its resolved config
- ``catalog``, ``style``  shared names (strategies, paths, speeds, tables, figures, studies) and figure style
- ``compose``         Hydra composition (config folder, resolvers, experiment and study sweeps)
- ``simulate``        the Hydra entry point (``python -m replication.simulate``)

Compilation cache.  numba decides whether a cached function is stale from the timestamp of the file that
defines it only, so ``closed_loop`` (simulation.py) would keep an edited law (sliding_mode.py) compiled in.
The cache therefore lives in a folder named by a hash of every source file of this package: any edit gives
a new folder and a fresh compilation, for make, the tests and direct ``python -m`` runs alike.  The root is
``$REPLICATION_CACHE_DIR`` (default ``.numba_cache/`` beside the package, or ``~/.cache/replication`` if that
is not writable); it overrides ``NUMBA_CACHE_DIR``.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

_PKG = Path(__file__).resolve().parent


def source_hash() -> str:
    """sha256 (16 hex digits) over the names and bytes of every ``replication/*.py``."""
    h = hashlib.sha256()
    for f in sorted(_PKG.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """The numba cache folder of this exact source tree."""
    root = os.environ.get("REPLICATION_CACHE_DIR")
    if root is None:
        root = _PKG.parent / ".numba_cache"
        if not os.access(root if root.exists() else root.parent, os.W_OK):
            root = Path.home() / ".cache" / "replication"
    return Path(root) / source_hash()


def _use_cache_dir() -> None:
    os.environ["NUMBA_CACHE_DIR"] = str(cache_dir())
    if "numba" in sys.modules:  # numba read its config at import: make it read the folder again
        from numba.core import config

        config.reload_config()


_use_cache_dir()
# Parallelism comes from jobs (threads of the batch runner, launcher workers); idle BLAS threads would
# only spin against them.  Effective when the package is imported before numpy (every entry point).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
