"""The error bands of the ledgers, measured (results/bands.csv): for each reading REPORT.md names (every
conf/reading/ option; best_fit, which the search writes, with ``--readings best_fit`` after it), for each
factor of the search alone and for each variant of the sensitivity table, and for each family of compared
values (band.FAMILIES: the whole-run RMS, the RMS after convergence, the RMS in and before the window):

    step_err  max over the cells of |F(h) - F(h_ref)| / |F(h_ref)|, h the reading's step and h_ref = h/8: the
              measured difference from a converged reference step (the default reading: all 54 cells from
              the convergence study's ladder, RK4; a reading with its own step or integrator, the digital one
              (the exponential integrator at its sample period): a sample of cells, the ladder refining its
              own integrator's step); the other readings carry the default's (they share its step and
              integrator)
    step_cell the cell where it is largest (path strategy speed NESO)
    order     the median convergence order log2(|F(h) - F(h/2)| / |F(h/2) - F(h/4)|) where the ladder has it
    seed_err  twice the largest relative standard deviation over seeds of a cell: the default reading from the
              Monte Carlo study (30 seeds), the others from seeds SEEDS of every cell the reading changes
              (a cell it leaves alone has the default's spread); seed_cell: where it is largest

    python -m replication errors [--readings default sample | best_fit] [--out results/bands.csv]

The search judges each reading within the largest band of the defaults and of the factors it flips, each
measured alone (band.reading_band); a combination of factors is not measured as such.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import sys

import numpy as np
import pandas as pd

from ..engine.params import RunParams
from ..layout import options
from ..outputs import write_text
from ..running.compose import cell_key, compose_all, table_overrides
from .band import BANDS_CSV, FAMILIES
from .readings import FACTORS
from .sensitivity import VARIANTS, variant_sets
from .store import features_of

CONVERGENCE_CSV = "results/convergence.csv"
MONTECARLO_CSV = "results/ablations/montecarlo.csv"
SEEDS = (0, 1, 2, 3)  # the seeds of a reading other than the default (seed 0 is its own table run)
REFINEMENT = 8  # h_ref = h / REFINEMENT
KEY = ["trajectory", "strategy", "speed", "neso"]


def named_readings() -> list[str]:
    """The readings REPORT.md names: every option of conf/reading/."""
    return options("reading")


def step_error(ladder: pd.DataFrame, step: float) -> dict[str, dict]:
    """{family: {step_err, step_cell, order, step_cells}} from rows (KEY..., step, features) of runs at steps
    step, step/2, ..., step/REFINEMENT: the largest relative difference from step/REFINEMENT over the cells
    and the family's values, and the median order from the first three steps."""
    out = {}
    at = {h: g.set_index(KEY) for h, g in ladder.groupby("step")}
    ref = at[min(at, key=lambda h: abs(h - step / REFINEMENT))]
    base = at[min(at, key=lambda h: abs(h - step))]
    halves = [at[min(at, key=lambda h: abs(h - step / 2**k))] for k in (0, 1, 2)]
    for fam, cols in FAMILIES.items():
        rel = (base[list(cols)] - ref[list(cols)]).abs() / ref[list(cols)].abs()
        err = rel.to_numpy()
        d1 = (halves[0][list(cols)] - halves[1][list(cols)]).abs().to_numpy()
        d2 = (halves[1][list(cols)] - halves[2][list(cols)]).abs().to_numpy()
        with np.errstate(divide="ignore", invalid="ignore"):
            order = np.log2(d1 / d2)
        out[fam] = {
            "step_err": float(np.nanmax(err)),
            "step_cell": _cell_name(rel.max(axis=1).idxmax()),
            "order": float(np.nanmedian(order[np.isfinite(order)])) if np.isfinite(order).any() else math.nan,
            "step_cells": int(len(base)),
        }
    return out


def _cell_name(key: tuple) -> str:
    path, strategy, speed, neso = key
    return f"{path} {strategy} {speed:g} m/s NESO {'on' if neso else 'off'}"


def seed_spread(rows: pd.DataFrame) -> dict[str, tuple[float, int, str]]:
    """{family: (2 x the largest relative sd over seeds of a cell, number of seeds, that cell)} of rows
    (KEY..., seed, features)."""
    g = rows.groupby(KEY)
    seeds = int(rows.seed.nunique())
    out = {}
    for fam, cols in FAMILIES.items():
        rel = g[list(cols)].std(ddof=1) / g[list(cols)].mean().abs()
        worst = rel.max(axis=1)
        finite = np.isfinite(worst.to_numpy()).any()
        out[fam] = (2 * float(worst.max()) if finite else 0.0, seeds, _cell_name(worst.idxmax()) if finite else "-")
    return out


def _rows_of(keys: list[tuple], params: list[RunParams], label: str) -> pd.DataFrame:
    feats = features_of(params, label=label)
    return pd.DataFrame(
        [
            dict(zip(KEY, k), seed=p.seed, step=p.sim.step, integrator=p.sim.integrator, **f)
            for k, p, f in zip(keys, params, feats)
        ]
    )


def _runs(sets: list[list[str]], label: str) -> pd.DataFrame:
    """Rows (KEY..., seed, step, features) of the composed override sets, from the run store."""
    cfgs = compose_all(sets)
    return _rows_of([cell_key(c) for c in cfgs], [RunParams.from_cfg(c) for c in cfgs], label)


@functools.cache
def _default_cells() -> dict[tuple, RunParams]:
    """{cell: the default reading's parameters} of the 54 table cells (composed once: every reading asks)."""
    return {cell_key(c): RunParams.from_cfg(c) for c in compose_all(table_overrides())}


def steered_seed_runs(sets: list[list[str]], label: str) -> pd.DataFrame:
    """Seed runs (seeds SEEDS) of every cell a reading (its 54 override sets) changes; a cell it leaves
    alone has the default reading's spread.  The seed is one field of the run's parameters (RunParams.seed;
    tests/test_bands.py checks that replacing it is composing ``seed=<s>``)."""
    base = _default_cells()
    steered = [(k, p) for c in compose_all(sets) if (p := RunParams.from_cfg(c)) != base[(k := cell_key(c))]]
    runs = [(k, dataclasses.replace(p, seed=s)) for k, p in steered for s in SEEDS]
    if not runs:
        return pd.DataFrame(columns=[*KEY, "seed", "step", "integrator"])
    return _rows_of([k for k, _ in runs], [p for _, p in runs], label)


def _rows(reading: str, step: dict, seed: dict, h: float) -> list[dict]:
    return [
        {
            "reading": reading,
            "family": fam,
            "step": h,
            "refinement": REFINEMENT,
            **step[fam],
            "seed_err": seed[fam][0],
            "seeds": seed[fam][1],
            "seed_cell": seed[fam][2],
        }
        for fam in FAMILIES
    ]


def sample() -> dict[str, list[list[str]]]:
    """The readings whose bands are measured, by name: every conf/reading/ option but the defaults (whose
    spread is the Monte Carlo study's) and best_fit (after the search), each factor of the search alone
    (factor:<name>) and every variant of the sensitivity table (variant:<choice>)."""
    out = {r: table_overrides([f"reading={r}"]) for r in named_readings() if r not in ("default", "best_fit")}
    out |= {f"factor:{f.name}": table_overrides(list(f.overrides)) for f in FACTORS}
    out |= {f"variant:{v[1]}": variant_sets(v) for v in VARIANTS if v[2]}
    return out


def bands(readings: list[str]) -> pd.DataFrame:
    """One row per reading and family: the step error and the seed spread (see the module docstring)."""
    conv = pd.read_csv(CONVERGENCE_CSV)
    h0 = float(conv.loc[conv.default, "step"].iloc[0])
    i0 = RunParams.from_cfg(compose_all([[]])[0]).sim.integrator  # the default's, the convergence study's
    default_step = step_error(conv, h0)
    mc = pd.read_csv(MONTECARLO_CSV)  # the cell from each run's config, not from its swept values
    mc = mc.drop(columns=[c for c in ("trajectory", "neso") if c in mc]).rename(
        columns={"trajectory_name": "trajectory", "neso_on": "neso"}
    )
    default_seed = seed_spread(mc[mc.status == "ok"])
    rows = _rows("default", default_step, default_seed, h0) if "default" in readings else []
    sets = {r: table_overrides([f"reading={r}"]) for r in readings if r not in ("default", "sample")}
    if "sample" in readings:
        sets |= sample()
    for r, rs in sets.items():
        runs = steered_seed_runs(rs, f"bands {r}")
        seed = default_seed if runs.empty else seed_spread(runs)
        # the cells the reading leaves alone keep the default's spread
        wide = {f: max(seed[f], default_seed[f], key=lambda t: t[0]) for f in FAMILIES}
        seed = {f: (wide[f][0], min(seed[f][1], default_seed[f][1]), wide[f][2]) for f in FAMILIES}
        h = float(runs.step.iloc[0]) if len(runs) else h0
        integrator = str(runs.integrator.iloc[0]) if len(runs) else i0
        step = default_step
        # its own step or integrator (the digital reading: the exponential integrator at the 1 ms sample period,
        # the default's step but not its integrator): its own step error, the ladder refining that integrator
        if not math.isclose(h, h0) or integrator != i0:
            # a sample of its cells (the middle speed, NESO on): a ladder down to h/8 of all 54 would cost more
            # than the rest of the build
            keyed = [(o, cell_key(c)) for o, c in zip(rs, compose_all(rs))]
            cells = [o for o, (p, _, v, n) in keyed if n and v == _middle(p)]
            ladder = _runs([[*o, f"sim.step={h / 2**k!r}"] for o in cells for k in range(4)], f"bands {r} steps")
            step = step_error(ladder, h)
        rows += _rows(r, step, seed, h)
    return pd.DataFrame(rows)


def _middle(path: str) -> float:
    from ..paper import speeds

    levels = speeds(path)
    return levels[len(levels) // 2]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--readings", nargs="+", default=["default", "sample"], help="'sample': see sample()")
    ap.add_argument("--out", default=BANDS_CSV)
    a = ap.parse_args(argv)
    B = bands(a.readings)
    write_text(a.out, B.to_csv(index=False, float_format="%.6g"))
    for r in B.itertuples():
        print(
            f"{r.reading:50s} {r.family:7s} step {100 * r.step_err:.3f} % (order {r.order:.2f}) "
            f"seeds {100 * r.seed_err:.3f} % ({r.seeds} seeds)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
