"""The search over the paper's open choices: a full factorial over the binary readings of conf/reading/.

    python -m replication search [--out results/readings.csv] [--workers 2]

Design.  Each factor of ``FACTORS`` flips one choice of conf/reading/default.yaml to its alternative
(REPORT.md section 3 names them D-...).  All 2^10 = 1024 readings are evaluated (a full factorial: every
main effect and interaction is estimable).  A choice steers only the runs whose law or path has the field
it interpolates into (the AITSMC choices only Group 2, the exponents only the proposed law, the eight's
start only eight runs); which factors steer which table cell is *discovered* by composing the cell with
each factor alone and comparing the validated parameters.  Since each reading key feeds distinct fields,
a factor that does not steer a cell alone does not steer it in combination either, so every distinct run
is one (cell, subset of its steering factors): 3,024 runs instead of 1024 x 54.  Each is simulated once and
reduced to its features; the readings are assembled from them.

Per reading (every comparison within the measured tie band, band.load_band; the paper's values
within claims.PAPER_BAND):
    best, best_tied      cell-metrics (of 36) where the proposed strategy is lowest / tied for lowest
    agree, agree_tied    cell-metrics where our lowest strategy is the paper's / the two tie sets overlap
    med_log, med_log_<s> median |log(ours / paper)| over the 108 cells and per strategy (36 each)
    C1 ... C10           the claims ledger's verdicts
Writes results/readings.csv (one row per reading, factor columns 0/1), results/readings_factors.csv (the
cells each factor steers), results/readings_best_fit.csv (the
54 RMS pairs of the best-agreeing reading) and conf/reading/best_fit.yaml (that reading, selectable as
``reading=best_fit``).  Best = most agreements, then most proposed wins, then the smallest median
|log ratio|, then the fewest changes from the defaults.
"""

from __future__ import annotations

import argparse
import functools
import itertools
import sys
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


def steering(cells_overrides: list[list[str]]) -> list[tuple[int, ...]]:
    """For each cell, the indices of the factors that change its validated parameters."""
    base = [RunParams.from_cfg(c) for c in compose_all(cells_overrides)]
    out = []
    for o, b in zip(cells_overrides, base):
        alone = compose_all([o + list(f.overrides) for f in FACTORS])
        out.append(tuple(i for i, c in enumerate(alone) if RunParams.from_cfg(c) != b))
    return out


def distinct_runs(cells_overrides, steer) -> list[tuple[int, tuple[int, ...]]]:
    """(cell index, active factors) for every subset of each cell's steering factors."""
    runs = []
    for k, s in enumerate(steer):
        for n in range(len(s) + 1):
            runs += [(k, sub) for sub in itertools.combinations(s, n)]
    return runs


def simulate(cells_overrides, runs, workers: int) -> dict:
    """{(cell index, active factors): features (diverged: RMS nan)}, from the run store (store.py)."""
    sets = [cells_overrides[k] + [o for j in sub for o in FACTORS[j].overrides] for k, sub in runs]
    params = [RunParams.from_cfg(c) for c in compose_all(sets)]
    return dict(zip(runs, features_of(params, workers, "readings")))


def search(workers: int = 2) -> tuple[pd.DataFrame, dict, pd.DataFrame]:
    """(one row per reading, {reading bits: its feature table}, one row per factor with the cells it
    steers); see the module docstring."""
    cells_overrides = table_overrides()
    cfgs = compose_all(cells_overrides)
    keys = [cell_key(c) for c in cfgs]
    steer = steering(cells_overrides)
    runs = distinct_runs(cells_overrides, steer)
    print(
        f"[readings] {len(FACTORS)} factors, {2 ** len(FACTORS)} readings, {len(runs)} distinct runs", file=sys.stderr
    )
    feats = simulate(cells_overrides, runs, workers)
    dt, bands, P = float(cfgs[0].sim.record_dt), pd.read_csv(BANDS_CSV), cells_of(paper_features())
    band_of = functools.cache(lambda flips: reading_band(list(flips), dt, bands))
    rows, A, B, L = [], [], [], []
    for bits in itertools.product((0, 1), repeat=len(FACTORS)):  # the defaults first
        on = {i for i, b in enumerate(bits) if b}
        band = band_of(tuple(NAMES[i] for i in sorted(on)))
        T = Cells.of([(key, feats[(k, tuple(i for i in steer[k] if i in on))]) for k, key in enumerate(keys)])
        agree, best, logs = cell_scores(T, P, band)
        A.append(agree), B.append(best), L.append(logs)
        row = {**dict(zip(NAMES, bits)), "changes": len(on), **summary(agree, best, logs)}
        rows.append(row | {c.id: judge(c, T, band)[0] for c in CLAIMS})
    print(f"[readings] {len(rows)} readings scored", file=sys.stderr, flush=True)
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
