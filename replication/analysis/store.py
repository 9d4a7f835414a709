"""Every run simulated once across the analyses: the per-run features (features.py) of a run, stored by a
hash of its resolved parameters under results/store/<sources hash>/, so that the reading search, the
sensitivity table, the error bands and the convergence study share the runs they have in common (the
default reading's 54 cells, each factor's runs alone, ...).  The folder is named by a hash of every source
file this module imports, transitively (imports.sources_hash: the laws, the integrator, the features, the
runner): a change to any of them starts a new store, so stored features are never stale, while an edit of
the claims, the readings or the report reuses every stored run.

A run that diverged is stored as such; its features are NaN (claims.judge counts the reading's claims
n/a).  Each entry is written atomically, so parallel Make recipes may share the store (at worst both
simulate a run neither had stored yet).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import sys
from pathlib import Path

from ..engine.params import RunParams
from ..engine.result import SimResult
from ..imports import sources_hash
from ..outputs import write_text
from ..running.batch import simulate_many
from ..schema import to_dict
from .features import features

ROOT = Path("results/store")
DIVERGED = {"RMS_xy": math.nan, "RMS_theta": math.nan}


def key(params: RunParams) -> str:
    """16 hex digits of sha256 over the resolved parameters."""
    return hashlib.sha256(json.dumps(to_dict(params), sort_keys=True).encode()).hexdigest()[:16]


@functools.cache
def folder() -> Path:
    return ROOT / sources_hash(__name__.removeprefix("replication."))


def features_of(params: list[RunParams], workers: int = 2, label: str = "store", chunk: int = 96) -> list[dict]:
    """The features of every run (from the store, or simulated now and stored), in the order given; a
    progress line per chunk of simulations on stderr."""
    keys = [key(p) for p in params]
    known = {k: json.loads(f.read_text()) for k in set(keys) if (f := folder() / f"{k}.json").exists()}
    todo = list({k: p for k, p in zip(keys, params) if k not in known}.items())
    for i in range(0, len(todo), chunk):
        part = todo[i : i + chunk]

        def save(j, res, part=part):
            k = part[j][0]
            known[k] = features(res) if isinstance(res, SimResult) else DIVERGED
            write_text(folder() / f"{k}.json", json.dumps(known[k], sort_keys=True))

        simulate_many([p for _, p in part], [k for k, _ in part], workers, keep_going=True, on_result=save)
        print(
            f"[{label}] {min(i + chunk, len(todo))}/{len(todo)} new runs ({len(keys)} asked)",
            file=sys.stderr,
            flush=True,
        )
    return [dict(known[k]) for k in keys]
