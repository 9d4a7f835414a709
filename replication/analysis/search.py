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
import itertools
import math
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd

from ..engine.params import RunParams
from ..layout import CONF_DIR, options
from ..outputs import write_text
from ..paper import METRICS, STRATEGIES
from ..paper import N_CELL_METRICS as N
from ..running.compose import cell_key, compose_all, table_overrides
from .band import ALTERNATIVES_CSV, BAND_CSV, K_SD, KEY, PAPER_BAND, errors_of, load_errors, seed_sd
from .cells import Cells, cells_of
from .claim_functions import lowest_counts
from .claims import CLAIMS, judge
from .features import feature_frame, paper_features
from .readings import (
    FACTORS,
    NAMES,
    best_fit_yaml,
    cell_scores,
    choose,
    design,
    generalises,
    held_out,
    resolution,
    summary,
)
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


RUN_FACTORS = [i for i, f in enumerate(FACTORS) if not f.post_hoc]  # the factors that change how a run runs


def steering(cells_overrides: list[list[str]]) -> tuple[list, list[dict[int, dict]]]:
    """For each cell, its validated parameters and {index of a factor that changes them: the change} (the
    post-hoc factors change how a run is measured, not the run: none)."""
    base = [RunParams.from_cfg(c) for c in compose_all(cells_overrides)]
    changes = []
    for o, b in zip(cells_overrides, base):
        alone = [RunParams.from_cfg(c) for c in compose_all([o + list(FACTORS[i].overrides) for i in RUN_FACTORS])]
        changes.append({i: diff(b, p) for i, p in zip(RUN_FACTORS, alone) if p != b})
    return base, changes


def distinct_runs(cells_overrides, steer, readings=None) -> list[tuple[int, tuple[int, ...]]]:
    """(cell index, active factors) of every run the readings (design() rows) ask of each cell: the readings'
    bits projected on the cell's steering factors."""
    readings = design() if readings is None else readings
    runs = []
    for k, s in enumerate(steer):
        subs = sorted({tuple(i for i in s if bits[i]) for bits in readings}, key=lambda sub: (len(sub), sub))
        runs += [(k, sub) for sub in subs]
    return runs


def measured_as(features: dict, errors: dict, on: set[int]) -> tuple[dict, dict]:
    """A run's features and errors as the post-hoc factors in ``on`` measure it (each replaces a feature by
    another computed from the same record)."""
    maps = [m for i in on for m in FACTORS[i].post_hoc]
    if not maps:
        return features, errors
    features, errors = dict(features), dict(errors)
    for f, g in maps:  # a diverged run has only its NaN RMS values (store.DIVERGED), and their errors
        features[f], errors[f] = features.get(g, math.nan), errors.get(g, errors.get(f))
    return features, errors


def simulate(base, changes, runs, workers: int) -> dict:
    """{(cell index, active factors): features (diverged: RMS nan)}, from the run store (store.py)."""
    params = [combine(base[k], [changes[k][j] for j in sub]) for k, sub in runs]
    return dict(zip(runs, features_of(params, workers, "readings")))


STEADY = ("steady_xy", "steady_theta")  # the RMS after convergence, outside the window (features.py)


def steady_ratio(T: Cells) -> float:
    """The median over the cells of the proposed law's position RMS after convergence over the lower of the
    baselines' (above 1: its position error after convergence is larger)."""
    r = [T("steady_xy", p, "proposed", v, n).x / T.best_other("steady_xy", p, v, n).x for p, v, n in T.cells()]
    return float(np.nanmedian(r)) if r else math.nan


def run_errors(keys, runs, feats) -> dict[tuple, dict]:
    """{(cell index, active factors): {feature: (step, floor, seeds, spread)}}: the errors of every distinct
    run, measured on the run itself where it was (the defaults: results/band.csv; a factor alone:
    results/band_alternatives.csv), else (two factors or more: a run no band measured) the largest of those
    measured on its cell under the defaults and under each of its factors alone, as a bound without seeds.
    Checks that each measured band belongs to the run the search made (same values)."""
    default = errors_of(load_errors(BAND_CSV))
    F = load_errors(ALTERNATIVES_CSV)
    F = F[F.alternative.isin([f.alternative for f in FACTORS])].replace(
        {"alternative": {f.alternative: f.name for f in FACTORS}}
    )
    alone = {f: errors_of(g) for f, g in F.groupby("alternative")}
    values = {(None, *k): v for k, v in _values(load_errors(BAND_CSV)).items()}
    values |= {(f, *k): v for f, g in F.groupby("alternative") for k, v in _values(g).items()}
    out = {}
    for k, sub in runs:
        key = keys[k]
        parts = [default[key]] + [alone[NAMES[j]][key] for j in sub]
        if len(sub) <= 1:
            out[(k, sub)] = parts[-1]
            where = (NAMES[sub[0]] if sub else None, *key)
            for f, x in feats[(k, sub)].items():
                if not _same(x, values[where].get(f, math.nan)):
                    raise SystemExit(
                        f"error: the band of {key} ({where[0] or 'defaults'}) was measured on another run ({f}: "
                        f"{values[where].get(f)} there, {x} here): rebuild results/band.csv and {ALTERNATIVES_CSV}"
                    )
            continue
        out[(k, sub)] = {
            f: (
                max(p[f][0] for p in parts),
                max(p[f][1] for p in parts),
                None,
                max(seed_sd(p[f][2]) for p in parts),
            )
            for f in parts[0]
        }
    return out


def _values(E: pd.DataFrame) -> dict[tuple, dict[str, float]]:
    return {k: dict(zip(g.feature, g.value)) for k, g in E.groupby(KEY, sort=False)}


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b or math.isclose(a, b, rel_tol=1e-7)


def log_error(errs: dict, n_cells: int, feats) -> float:
    """The defaults' typical error of a log ratio: the median over the 108 cells of an RMS value's relative
    error (step + K_SD sd) / value, its error on log(ours / paper) to first order."""
    rel = []
    for k in range(n_cells):
        for m in METRICS:
            step, floor, seeds, _ = errs[(k, ())][m]
            x = feats[(k, ())][m]
            rel.append((step + floor + K_SD * seed_sd(seeds)) / abs(x))
    return float(np.median(rel))


def named_bits(base, changes, steer) -> dict[str, tuple[int, ...]]:
    """{conf/reading option: its factor bits} for every named reading whose 54 runs are one of the search's
    readings (the defaults, the literal reading; not best_fit, the search's own output, nor a reading that
    changes what no factor changes, such as the digital profile)."""
    out = {}
    for name in options("reading"):
        if name == "best_fit":
            continue
        mine = [RunParams.from_cfg(c) for c in compose_all(table_overrides([f"reading={name}"]))]
        bits = set()
        for k, p in enumerate(mine):
            sub = next(
                (
                    sub
                    for n in range(len(steer[k]) + 1)
                    for sub in itertools.combinations(steer[k], n)
                    if combine(base[k], [changes[k][j] for j in sub]) == p
                ),
                None,
            )
            if sub is None:
                break
            bits |= set(sub)
        else:
            out[name] = tuple(int(i in bits) for i in range(len(FACTORS)))
    return out


def every_reading(readings: list[tuple[int, ...]] | None = None) -> Iterator[tuple[int, ...]]:
    """The readings' factor bits (``readings``, design() by default: the defaults first) as they are scored,
    with a progress line: a line per tenth and, while one takes long, every HEARTBEAT_S seconds (the scoring
    takes minutes after the runs)."""
    from ..running.batch import Progress

    readings = design() if readings is None else readings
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
        f"[readings] {len(FACTORS)} factors, {len(design())} readings (resolution {resolution()}), {len(runs)} "
        "distinct runs",
        file=sys.stderr,
    )
    feats = simulate(base, changes, runs, workers)
    errs = run_errors(keys, runs, feats)
    P = cells_of(paper_features(), PAPER_BAND)
    rows, A, B, L = [], [], [], []
    for bits in every_reading():  # the defaults first
        on = {i for i, b in enumerate(bits) if b}
        sub = [tuple(i for i in steer[k] if i in on) for k in range(len(keys))]
        measured = [measured_as(feats[(k, sub[k])], errs[(k, sub[k])], on) for k in range(len(keys))]
        T = Cells.of(
            [(key, m[0]) for key, m in zip(keys, measured)], errors={key: m[1] for key, m in zip(keys, measured)}
        )
        agree, best, logs = cell_scores(T, P)
        A.append(agree), B.append(best), L.append(logs)
        row = {**dict(zip(NAMES, bits)), "changes": len(on), **summary(agree, best, logs)}
        wins, ties, n = lowest_counts(T, STEADY)
        row |= {"steady_best": wins, "steady_best_tied": ties, "steady_judged": n}
        wins, ties, n = lowest_counts(T, STEADY[:1])
        row |= {"steady_xy_best": wins, "steady_xy_best_tied": ties, "steady_xy_judged": n}
        row["steady_xy_ratio"] = steady_ratio(T)
        rows.append(row | {c.id: judge(c, T)[0] for c in CLAIMS})
    R = pd.DataFrame(rows)
    A, L, n_changes = np.array(A), np.array(L), R.changes.to_numpy()
    log_tie = log_error(errs, len(keys), feats)
    pick = choose(A, L, n_changes, log_tie)
    R["plausible"] = np.isin(np.arange(len(R)), pick.pop("tied_readings")).astype(int)
    names = {bits: name for name, bits in named_bits(base, changes, steer).items()}
    R["named"] = [names.get(tuple(int(x) for x in r), "") for r in R[NAMES].itertuples(index=False)]
    R.loc[pick["chosen"], "named"] = (
        "best_fit" if not R.loc[pick["chosen"], "named"] else R.loc[pick["chosen"], "named"] + " best_fit"
    )
    cv = held_out(A, L, n_changes, log_tie)
    cv = pd.concat([cv, pd.DataFrame([{"train": "all", "test": "-", **pick}])], ignore_index=True)
    bits = tuple(int(R.loc[pick["chosen"], n]) for n in NAMES)
    on = {i for i, b in enumerate(bits) if b}
    best_fit = [
        (key, measured_as(feats[(k, sub)], errs[(k, sub)], on)[0])
        for k, key in enumerate(keys)
        for sub in [tuple(i for i in steer[k] if i in on)]
    ]
    factors = pd.DataFrame(
        {
            "factor": f.name,
            "deviation": f.id,
            "alternative": f.alternative,
            "overrides": " ".join(f.overrides),
            "cells": len(keys) if f.post_hoc else sum(i in s for s in steer),
            "how": "post hoc (the same runs, measured otherwise)" if f.post_hoc else "the runs it changes",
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
