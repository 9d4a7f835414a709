"""The search over the paper's open choices: a full factorial over the binary readings of conf/reading/.

    python -m replication search [--out results/readings.csv] [--workers 2]

Design.  Each factor of ``FACTORS`` flips one choice of conf/reading/default.yaml to its alternative
(REPORT.md section 3 names them D-...).  All 2^n readings of the n factors are evaluated (a full factorial:
every main effect and interaction is estimable).  A choice steers only the runs whose law or path has the
field it interpolates into (the AITSMC choices only Group 2, the exponents only the proposed law, the
eight's start only eight runs); which factors steer which table cell is *discovered* by composing the cell
with each factor alone and comparing the validated parameters.  Since each reading key feeds distinct
fields, a factor that does not steer a cell alone does not steer it in combination either, and a
combination's parameters are the cell's with each factor's changed fields put in (combine(); a field two
factors change is an error; tests/test_readings.py composes a sample of combinations through Hydra and
compares).  Every distinct run is one (cell, subset of its steering factors), simulated once (or taken
from the run store) and reduced to its features; the readings are assembled from them.

Per reading the figures of merit of readings.py and every claim's verdict, each within the band of the
factors it flips (band.reading_band).  The best-fit reading is chosen by readings.choose, a rule fixed
before the search was looked at, and cross-validated by readings.held_out.
Writes results/readings.csv (one row per reading, factor columns 0/1), results/readings_factors.csv (the
cells each factor steers), results/readings_cv.csv (the rule's folds and its choice on all cells),
results/readings_best_fit.csv (the 54 RMS pairs of the chosen reading) and conf/reading/best_fit.yaml
(that reading, selectable as ``reading=best_fit``).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import itertools
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd

from ..engine.params import RunParams
from ..layout import CONF_DIR
from ..outputs import write_text
from ..paper import METRICS, STRATEGIES
from ..paper import N_CELL_METRICS as N
from ..running.compose import cell_key, compose_all, table_overrides
from .band import BANDS_CSV, reading_band
from .claim_functions import Cells, cells_of
from .claims import CLAIMS, judge
from .features import feature_frame, paper_features
from .readings import FACTORS, NAMES, best_fit_yaml, cell_scores, choose, generalises, held_out, summary
from .store import features_of


def diff(a, b) -> dict:
    """The fields in which dataclass ``b`` differs from ``a`` (same type): {name: nested diff of a block of
    the same type, or the new value}."""
    out = {}
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if x != y:
            same = dataclasses.is_dataclass(x) and type(x) is type(y)
            out[f.name] = diff(x, y) if same else _Value(y)
    return out


@dataclasses.dataclass(frozen=True)
class _Value:
    value: object


def _merge(d: dict, e: dict, where: str = "") -> dict:
    out = dict(d)
    for k, v in e.items():
        if k not in out:
            out[k] = v
        elif isinstance(v, dict) and isinstance(out[k], dict):
            out[k] = _merge(out[k], v, f"{where}{k}.")
        else:
            raise ValueError(f"two factors of the search change {where}{k}: compose the reading instead")
    return out


def _apply(a, d: dict):
    return dataclasses.replace(
        a, **{k: _apply(getattr(a, k), v) if isinstance(v, dict) else v.value for k, v in d.items()}
    )


def combine(base, diffs: list[dict]):
    """``base`` (a frozen parameter dataclass) with every diff of ``diffs`` put in (diff())."""
    merged = {}
    for d in diffs:
        merged = _merge(merged, d)
    return _apply(base, merged)


def steering(cells_overrides: list[list[str]]) -> tuple[list, list[dict[int, dict]]]:
    """For each cell, its validated parameters and {index of a factor that changes them: the change}."""
    base = [RunParams.from_cfg(c) for c in compose_all(cells_overrides)]
    changes = []
    for o, b in zip(cells_overrides, base):
        alone = [RunParams.from_cfg(c) for c in compose_all([o + list(f.overrides) for f in FACTORS])]
        changes.append({i: diff(b, p) for i, p in enumerate(alone) if p != b})
    return base, changes


def distinct_runs(cells_overrides, steer) -> list[tuple[int, tuple[int, ...]]]:
    """(cell index, active factors) for every subset of each cell's steering factors."""
    runs = []
    for k, s in enumerate(steer):
        for n in range(len(s) + 1):
            runs += [(k, sub) for sub in itertools.combinations(s, n)]
    return runs


def simulate(base, changes, runs, workers: int) -> dict:
    """{(cell index, active factors): features (diverged: RMS nan)}, from the run store (store.py)."""
    params = [combine(base[k], [changes[k][j] for j in sub]) for k, sub in runs]
    return dict(zip(runs, features_of(params, workers, "readings")))


def every_reading(n_factors: int) -> Iterator[tuple[int, ...]]:
    """The readings' factor bits (the defaults first) as they are scored, with a progress line: a line per
    tenth and, while one takes long, every HEARTBEAT_S seconds (the scoring takes minutes after the runs)."""
    from ..running.batch import Progress

    readings = list(itertools.product((0, 1), repeat=n_factors))
    with Progress(len(readings), unit="readings scored", label="readings", failures=False) as bar:
        for bits in readings:
            yield bits
            bar.update(True)


def search(workers: int = 2) -> tuple[pd.DataFrame, dict, pd.DataFrame]:
    """(one row per reading, {reading bits: its feature table}, one row per factor with the cells it
    steers); see the module docstring."""
    cells_overrides = table_overrides()
    cfgs = compose_all(cells_overrides)
    keys = [cell_key(c) for c in cfgs]
    base, changes = steering(cells_overrides)
    steer = [tuple(sorted(c)) for c in changes]
    runs = distinct_runs(cells_overrides, steer)
    print(
        f"[readings] {len(FACTORS)} factors, {2 ** len(FACTORS)} readings, {len(runs)} distinct runs", file=sys.stderr
    )
    feats = simulate(base, changes, runs, workers)
    dt, bands, P = float(cfgs[0].sim.record_dt), pd.read_csv(BANDS_CSV), cells_of(paper_features())
    band_of = functools.cache(lambda flips: reading_band(list(flips), dt, bands))
    rows, A, B, L = [], [], [], []
    for bits in every_reading(len(FACTORS)):  # the defaults first
        on = {i for i, b in enumerate(bits) if b}
        band = band_of(tuple(NAMES[i] for i in sorted(on)))
        T = Cells.of([(key, feats[(k, tuple(i for i in steer[k] if i in on))]) for k, key in enumerate(keys)])
        agree, best, logs = cell_scores(T, P, band)
        A.append(agree), B.append(best), L.append(np.abs(logs))  # the rule compares magnitudes
        row = {**dict(zip(NAMES, bits)), "changes": len(on), **summary(agree, best, logs)}
        rows.append(row | {c.id: judge(c, T, band)[0] for c in CLAIMS})
    R = pd.DataFrame(rows)
    A, L, changes = np.array(A), np.array(L), R.changes.to_numpy()
    log_tie = band_of(()).rel  # the defaults' relative error of an RMS value: its error of a log ratio
    pick = choose(A, L, changes, log_tie)
    cv = held_out(A, L, changes, log_tie)
    cv = pd.concat([cv, pd.DataFrame([{"train": "all", "test": "-", **pick}])], ignore_index=True)
    bits = tuple(int(R.loc[pick["chosen"], n]) for n in NAMES)
    on = {i for i, b in enumerate(bits) if b}
    best_fit = [(key, feats[(k, tuple(i for i in steer[k] if i in on))]) for k, key in enumerate(keys)]
    factors = pd.DataFrame(
        {
            "factor": f.name,
            "deviation": f.id,
            "alternative": f.alternative,
            "overrides": " ".join(f.overrides),
            "cells": sum(i in s for s in steer),
            "strategies": " ".join(
                c for c in STRATEGIES if any(i in s and keys[k][1] == c for k, s in enumerate(steer))
            ),
            "paths": " ".join(sorted({keys[k][0] for k, s in enumerate(steer) if i in s})),
        }
        for i, f in enumerate(FACTORS)
    )
    cv["chosen_flips"] = [" ".join(n for n in NAMES if R.loc[int(c), n]) or "(defaults)" for c in cv.chosen]
    return R, cv, best_fit, factors


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/readings.csv")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    R, cv, best_fit, factors = search(a.workers)
    out = Path(a.out)
    write_text(out, R.to_csv(index=False, float_format="%.6g"))
    write_text(out.with_name("readings_factors.csv"), factors.to_csv(index=False))
    write_text(out.with_name("readings_cv.csv"), cv.to_csv(index=False, float_format="%.6g"))
    F = feature_frame(best_fit)
    write_text(
        out.with_name("readings_best_fit.csv"),
        F[["trajectory", "strategy", "speed", "neso", *METRICS]].to_csv(index=False),
    )
    best = R.loc[int(cv[cv.train == "all"].chosen.iloc[0])]
    write_text(CONF_DIR / "reading" / "best_fit.yaml", best_fit_yaml(best))
    print(
        f"best-fit reading: {[n for n in NAMES if best[n]]}: agree {best.agree}/{N}, median |log| {best.med_log:.3f}; "
        f"generalises: {generalises(cv[cv.train != 'all'])}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
