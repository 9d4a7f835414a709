"""The proposed design deployed at 1 kHz: the first-order variants of the proposed law (REPORT.md section 11,
Appendix L) under the digital profile, measured against the continuous law and judged by the claims ledger
in the paper's law's place.

    python -m replication deployed [--out results/deployed]

The variants are the controllers of conf/controller/ whose dynamic law is first-order
(engine.params.FIRST_ORDER_LAWS).  For each, the 18 runs of the paper's protocol under reading=digital_1khz
(3 paths x 3 speeds x NESO off/on; its step, the exponential integrator), recorded at every sample (1 ms;
the ledger reads every tenth row, the profile's 10 ms record, which is what a 10 ms record holds: the
integrator records at step multiples); the reference: the continuous proposed law's 18 table runs, simulated
again with the same 1 ms record (their metrics equal the table's: the record does not change a run).

The band (results/deployed/band.csv; until a per-cell band replaces it): for each family of compared values
(band.FAMILIES), the largest over the variant's 18 runs of the step error |F(h) - F(h/8)| / |F(h/8)| plus twice
the largest relative standard deviation over the seeds errors.SEEDS; the same over the 54 cells the ledger
compares (the baselines' 36 under the profile too) judges each verdict again.  Each run is simulated once, in
the run store (store.py; the baselines' seed runs are the error bands' own).  Outputs (results/deployed/):
    cells.csv   one row per strategy (each variant; "continuous": the paper's law without the profile) and
                cell: RMS_xy, RMS_theta, the continuous law's RMS_xy and the ratio, lost (diverged or left
                the path: largest error above the path's half extent), what the variant gives up (u_peak, the
                share of samples at the voltage limit, the chattering, S's settling against T3)
    band_cells.csv  per strategy, cell and family: the step error and the seed spread (2 sd) of that cell
    band.csv    per variant, set of cells (its own 18; the 54 the ledger compares) and family: the largest step
                error and seed spread, where
    claims.csv  per variant: the ledger with the variant's rows as strategy "proposed", within the band of its
                own 18 runs (verdict), and within the 54 cells' band (verdict_wide: what survives the baselines'
                own spread under the profile)
    features.csv  the ledger's feature tables (strategy: the variant's rows renamed), one per variant
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from ..engine.params import FIRST_ORDER_LAWS, RunParams
from ..engine.result import SimResult
from ..engine.simulation import SimulationDiverged
from ..outputs import write_text
from ..paper import STRATEGIES
from ..running.batch import simulate_many
from ..running.compose import cell_key, compose_all, controller_laws, experiment_overrides
from .band import FAMILIES, Band, band_from
from .claims import ledger, paper_features
from .errors import KEY, REFINEMENT, SEEDS
from .features import feature_frame, features, initial_period
from .store import features_of
from .studies.common import S_TOL, excursion

PROFILE = "digital_1khz"
PAPER_LAW = "proposed"
OUT = Path("results/deployed")
SAMPLE_RECORD = 1e-3  # [s] the base runs' record: every sample of the 1 kHz controller
STEADY_FROM = 5.0  # [s] the chattering is measured after the initial transient (T1 + T2 + 1 s)


def variants() -> list[str]:
    """The controllers whose dynamic law is first-order, in conf/controller/'s order."""
    first = {cls.law for cls in FIRST_ORDER_LAWS}
    return [c for c, (_, dyn) in controller_laws().items() if dyn in first]


def profile_jobs(controllers: list[str], extra: tuple[str, ...] = ()) -> dict[tuple, RunParams]:
    """{cell (path, controller, speed, neso): its validated parameters} of the paper's protocol (conf/experiment/
    rms.yaml) under the profile, for ``controllers``."""
    jobs = experiment_overrides("rms", [f"reading={PROFILE}", *extra])
    out = {}
    for cfg in compose_all(jobs):
        if str(cfg.controller.name) in controllers:
            out[cell_key(cfg)] = RunParams.from_cfg(cfg)
    return out


def continuous_jobs(extra: tuple[str, ...] = ()) -> dict[tuple, RunParams]:
    """The paper's law's 18 table runs (the default reading, continuous), with ``extra`` overrides."""
    jobs = experiment_overrides("rms", list(extra))
    cfgs = [c for c in compose_all(jobs) if str(c.controller.name) == PAPER_LAW]
    return {cell_key(c): RunParams.from_cfg(c) for c in cfgs}


def every(res: SimResult, n: int) -> SimResult:
    """The run as a record every n-th row would hold it (the running RMS integrals are recorded at each row)."""
    cfg = dict(res.config, sim=dict(res.config["sim"], record_dt=res.config["sim"]["record_dt"] * n))
    return SimResult({k: v[::n] for k, v in res.signals.items()}, res.metrics, cfg)


def own_observer(res: SimResult) -> SimResult:
    """A variant's run with its own observer's estimate of its design model's disturbance (F0^ of F_0) where the
    features read the NESO's (x3^ of F_m): what claim C15 asks of the observer the variant runs."""
    s = res.signals
    swap = {f"F_m_{c}": s[f"F0_{c}"] for c in ("v", "w")} | {f"F_hat_{c}": s[f"F0_hat_{c}"] for c in ("v", "w")}
    return SimResult({**s, **swap}, res.metrics, res.config)


def limits(res: SimResult) -> dict:
    """What a run gives up, from its record at every sample: the largest |u| [V], the share of samples with a
    wheel at the voltage limit, the chattering (RMS of the sample-to-sample change of u_r and u_l after
    STEADY_FROM) [V], and the time S last leaves its layer S_TOL over the initial transient [s]."""
    s, cfg = res.signals, res.config
    t = s["t"]
    u = np.maximum(np.abs(s["u_r"]), np.abs(s["u_l"]))
    u_max = cfg["sim"]["u_max"]
    late = t[1:] >= STEADY_FROM
    du = np.concatenate([np.diff(s["u_r"])[late], np.diff(s["u_l"])[late]])
    pre = initial_period(t, cfg)
    t_S = max(settle_time_of(t[pre], s[f"S_{c}"][pre]) for c in ("v", "w"))
    return {
        "u_peak": float(u.max()),
        "at_limit": float(np.mean(u >= u_max * (1 - 1e-12))) if math.isfinite(u_max) else 0.0,
        "chatter": float(np.sqrt(np.mean(du**2))) if du.size else math.nan,
        "t_S": t_S,
        "T3": float(cfg["controller"]["dynamic"]["T3"]),
    }


def settle_time_of(t: np.ndarray, S: np.ndarray) -> float:
    from ..model.metrics import settle_time

    return settle_time(t, S, S_TOL)


def simulate(jobs: dict[tuple, RunParams], label: str) -> dict[tuple, SimResult | None]:
    """Each job recorded at every sample (SAMPLE_RECORD); None for a run that diverged."""
    keys = list(jobs)
    params = [dataclasses.replace(jobs[k], sim=dataclasses.replace(jobs[k].sim, record_dt=SAMPLE_RECORD)) for k in keys]
    out = simulate_many(params, [f"{label} {k}" for k in keys], keep_going=True)
    return {k: (None if isinstance(r, SimulationDiverged) else r) for k, r in zip(keys, out)}


def cell_rows(name: str, runs: dict[tuple, SimResult | None], ref: dict[tuple, float]) -> list[dict]:
    rows = []
    for (path, _, speed, neso), res in runs.items():
        row = {"strategy": name, "trajectory": path, "speed": speed, "neso": neso}
        ref_xy = ref[(path, PAPER_LAW, speed, neso)]
        if res is None:
            rows.append(row | {"RMS_xy": math.nan, "RMS_theta": math.nan, "ref_RMS_xy": ref_xy, "lost": True})
            continue
        ex = excursion(res.signals)
        rows.append(
            row
            | {
                "RMS_xy": res.metrics["RMS_xy"],
                "RMS_theta": res.metrics["RMS_theta"],
                "ref_RMS_xy": ref_xy,
                "ratio": res.metrics["RMS_xy"] / ref_xy,
                "lost": bool(ex["e_max"] > ex["path_R"]),
                **limits(res),
            }
        )
    return rows


def band_runs(base: dict[tuple, RunParams]) -> pd.DataFrame:
    """Rows (KEY..., seed, step, features) of every run the band needs: each cell at the seeds SEEDS and at
    h/REFINEMENT (seed 0), from the run store."""
    keys, params = [], []
    for k, p in base.items():
        for s in SEEDS:
            keys.append(k)
            params.append(dataclasses.replace(p, seed=s))
        keys.append(k)
        params.append(dataclasses.replace(p, sim=dataclasses.replace(p.sim, step=p.sim.step / REFINEMENT)))
    feats = features_of(params, label="deployed band")
    return pd.DataFrame([dict(zip(KEY, k), seed=p.seed, step=p.sim.step, **f) for k, p, f in zip(keys, params, feats)])


def cell_errors(rows: pd.DataFrame, h: float) -> pd.DataFrame:
    """Per cell and family (band_runs' rows): the step error |F(h) - F(h/8)| / |F(h/8)| and twice the relative
    standard deviation over the seeds, each the largest over the family's values (band_cells.csv)."""
    at_h = rows[np.isclose(rows.step, h)]
    fine = rows[np.isclose(rows.step, h / REFINEMENT)].set_index(KEY)
    base = at_h[at_h.seed == SEEDS[0]].set_index(KEY)
    g = at_h.groupby(KEY)
    out = []
    for fam, cols in FAMILIES.items():
        cols = list(cols)
        step = ((base[cols] - fine.loc[base.index, cols]).abs() / fine.loc[base.index, cols].abs()).max(axis=1)
        seed = 2 * (g[cols].std(ddof=1) / g[cols].mean().abs()).max(axis=1)
        out.append(pd.DataFrame({"family": fam, "step_err": step, "seed_err": seed.loc[step.index]}))
    return pd.concat(out).reset_index()


def measured_band(E: pd.DataFrame, h: float, dt: float, who: str, over: str) -> tuple[Band, list[dict]]:
    """The band of the cells E (cell_errors' rows): in each family the largest step error plus the largest
    seed spread, and its parts (band.csv rows); ``over`` says which cells, ``who`` the variant."""
    parts, step, seed = [], {}, {}
    for fam in FAMILIES:
        e = E[E.family == fam].set_index(KEY)
        step[fam] = {"step_err": float(e.step_err.max())}
        seed[fam] = (float(e.seed_err.max()), len(SEEDS))
        parts.append(
            {
                "variant": who,
                "cells": over,
                "family": fam,
                "step": h,
                "refinement": REFINEMENT,
                "step_err": step[fam]["step_err"],
                "step_cell": " ".join(map(str, e.step_err.idxmax())),
                "seed_err": seed[fam][0],
                "seed_cell": " ".join(map(str, e.seed_err.idxmax())),
                "seeds": len(SEEDS),
            }
        )
    r = parts[0]
    source = (
        f"measured on {over}: step error {100 * r['step_err']:.2g} % (h = {h:g} s against h/{REFINEMENT}) + seed "
        f"spread {100 * r['seed_err']:.2g} % (2 sd over {len(SEEDS)} seeds)"
    )
    return band_from(step, seed, dt, source), parts


def ledger_table(feats: dict[tuple, dict | None], variant: str) -> pd.DataFrame:
    """The ledger's feature table of the profile's 54 cells with ``variant`` in the paper's law's place."""
    rows = [((p, PAPER_LAW if s == variant else s, v, n), f) for (p, s, v, n), f in feats.items()]
    return feature_frame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    out = Path(a.out)
    names = variants()
    baselines = [s for s in STRATEGIES if s != PAPER_LAW]
    jobs = profile_jobs([*names, *baselines])
    cont = simulate(continuous_jobs(), "continuous")
    ref = {k: r.metrics["RMS_xy"] for k, r in cont.items()}
    rows = cell_rows("continuous", cont, ref)
    var_runs = simulate({k: p for k, p in jobs.items() if k[1] in names}, "deployed")
    every_n = round(next(iter(jobs.values())).sim.record_dt / SAMPLE_RECORD)  # the profile's record / ours
    base_feats = {k: features(own_observer(every(r, every_n))) if r is not None else None for k, r in var_runs.items()}
    for name in names:
        rows += cell_rows(name, {k: r for k, r in var_runs.items() if k[1] == name}, ref)
    allband = band_runs(jobs)
    h = next(iter(jobs.values())).sim.step
    dt = next(iter(jobs.values())).sim.record_dt
    base_store = allband[(allband.seed == SEEDS[0]) & np.isclose(allband.step, h)].set_index(KEY)
    errors = cell_errors(allband, h)
    claims, band_rows, tables = [], [], []
    for name in names:
        feats = {}
        for k in jobs:
            if k[1] == name:
                feats[k] = base_feats[k]
                stored = base_store.loc[k, "RMS_xy"]  # the same run, recorded every 10 ms by the store
                if feats[k] is not None and not math.isclose(stored, feats[k]["RMS_xy"], rel_tol=1e-12):
                    raise SystemExit(f"error: {k}: the 1 ms record's RMS_xy differs from the store's run")
            elif k[1] in baselines:
                f = base_store.loc[k].to_dict()
                feats[k] = None if math.isnan(f["RMS_xy"]) else {c: v for c, v in f.items() if c not in ("step",)}
        # the band of the variant's own 18 runs; and, as a check, the band of all 54 cells compared (the
        # baselines' runs under the profile included), which a verdict must survive to be robust
        band, parts = measured_band(errors[errors.strategy == name], h, dt, name, f"the 18 runs of {name}")
        wide, wide_parts = measured_band(
            errors[errors.strategy.isin([name, *baselines])], h, dt, name, f"the 54 cells with {name}"
        )
        band_rows += parts + wide_parts
        F = ledger_table(feats, name)
        L = ledger(F, band, paper_features())
        W = ledger(F, wide)
        L = L.assign(variant=name, verdict_wide=W.verdict, evidence_wide=W.evidence, band_wide=W.band)
        claims.append(L)
        tables.append(F.assign(variant=name))
        print(f"[deployed] {name}: band {band.describe()}; 54-cell band {wide.describe()}", file=sys.stderr)
    write_text(out / "cells.csv", pd.DataFrame(rows).to_csv(index=False, float_format="%.6g"))
    write_text(out / "band.csv", pd.DataFrame(band_rows).to_csv(index=False, float_format="%.6g"))
    write_text(out / "band_cells.csv", errors.to_csv(index=False, float_format="%.6g"))
    write_text(out / "claims.csv", pd.concat(claims).to_csv(index=False))
    write_text(out / "features.csv", pd.concat(tables).to_csv(index=False, float_format="%.6g"))
    C = pd.DataFrame(rows)
    for name in names:
        r = C[C.strategy == name]
        print(
            f"{name}: RMS_xy / continuous median {r.ratio.median():.3f}, max {r.ratio.max():.3f}, "
            f"lost {int(r.lost.sum())}/{len(r)}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
