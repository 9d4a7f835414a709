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

Per reading (every comparison within the measured tie band, claims.default_band; the paper's values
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
import itertools
import math
import sys
from pathlib import Path

import pandas as pd

from ..engine.params import RunParams
from ..engine.result import SimResult
from ..layout import CONF_DIR
from ..outputs import write_text
from ..paper import N_CELL_METRICS as N
from ..paper import STRATEGIES
from ..running.batch import simulate_many
from ..running.compose import cell_key, compose_all, table_overrides
from .band import default_band
from .features import features, paper_features
from .readings import FACTORS, METRICS, NAMES, best_fit_yaml, best_reading, score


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


def simulate(cells_overrides, runs, workers: int, chunk: int = 96) -> dict:
    """{(cell index, active factors): features (diverged: RMS nan)}; signals are dropped chunk by chunk."""
    out = {}
    for i in range(0, len(runs), chunk):
        part = runs[i : i + chunk]
        sets = [cells_overrides[k] + [o for j in sub for o in FACTORS[j].overrides] for k, sub in part]
        params = [RunParams.from_cfg(c) for c in compose_all(sets)]
        results = simulate_many(params, [" ".join(s) for s in sets], workers, keep_going=True)
        for key, res in zip(part, results):
            out[key] = features(res) if isinstance(res, SimResult) else {m: math.nan for m in METRICS}
        print(f"[readings] {min(i + chunk, len(runs))}/{len(runs)} runs", file=sys.stderr, flush=True)
    return out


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
    band, P = default_band(float(cfgs[0].sim.record_dt), float(cfgs[0].sim.step)), paper_features()
    rows, tables = [], {}
    for bits in itertools.product((0, 1), repeat=len(FACTORS)):
        on = {i for i, b in enumerate(bits) if b}
        F = pd.DataFrame(
            [
                {
                    "trajectory": t,
                    "strategy": s,
                    "speed": v,
                    "neso": n,
                    **feats[(k, tuple(i for i in steer[k] if i in on))],
                }
                for k, (t, s, v, n) in enumerate(keys)
            ]
        )
        tables[bits] = F
        rows.append({**dict(zip(NAMES, bits)), "changes": len(on), **score(F, P, band)})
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
    return pd.DataFrame(rows), tables, factors


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/readings.csv")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    R, tables, factors = search(a.workers)
    best = best_reading(R)
    F = tables[tuple(int(best[n]) for n in NAMES)]
    write_text(a.out, R.to_csv(index=False, float_format="%.6g"))
    write_text(Path(a.out).with_name("readings_factors.csv"), factors.to_csv(index=False))
    write_text(
        "results/readings_best_fit.csv", F[["trajectory", "strategy", "speed", "neso", *METRICS]].to_csv(index=False)
    )
    write_text(CONF_DIR / "reading" / "best_fit.yaml", best_fit_yaml(best))
    print(f"best reading: {[n for n in NAMES if best[n]]}: agree {best.agree}/{N}, proposed best {best.best}/{N}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
