"""The proposed design deployed at 1 kHz: the first-order variants of the proposed law (REPORT.md section 11.1,
Appendix K) under the digital profile, measured against the continuous law and judged by the claims ledger
in the paper's law's place.

    python -m replication deployed [--out results/deployed]

The variants are the controllers of conf/controller/ whose dynamic law is first-order
(engine.params.FIRST_ORDER_LAWS).  For each, the 18 runs of the paper's protocol under reading=digital_1khz
(3 paths x 3 speeds x NESO off/on; its step, the exponential integrator at the sample period):

- recorded at every sample (1 ms), for what the variant gives up (limits): the voltage peak, the share of
  samples at the limit, the chattering and S's settling against T3;
- measured as every ledger cell is (errors.measure): the features of the run at the profile's 10 ms record,
  of the same run at h/8 and at the first band.ALTERNATIVE_SEEDS of band.SEEDS (as an alternative reading's
  cells: the build's budget), so that each of its values carries its own step error and paired-seed spread
  (band.py; the baselines' cells have all the seeds, compared pairwise on the seeds both have).  Their
  features are features.py's with the variant's own observer where
  they read the NESO's (own_observer: C15 asks of the observer the law runs), so these runs are simulated
  here, not through the run store (which stores features.py's).

The ledger: the profile's feature table (results/digital_1khz/features.csv, the baselines' 36 cells and their
errors results/digital_1khz/band.csv, both made by `make digital`) with the variant's 18 cells and errors in
the paper's law's place (strategy "proposed"), judged by claims.ledger on claims.measured_table.  The
continuous reference: the paper's law's 18 table runs recorded every 1 ms (results/hirate_1khz/runs, the
figures' runs; their metrics are the table's).  Outputs (results/deployed/):
    cells.csv     one row per strategy (each variant; "continuous": the paper's law without the profile) and
                  cell: RMS_xy, RMS_theta, the continuous law's RMS_xy and the ratio, lost (diverged or left the
                  path: largest error above the path's half extent), the limits, and the variant's own band of
                  RMS_xy (step error and 2 sd of its seeds, relative)
    errors.csv    the variants' error rows (errors.py's columns; strategy: the variant's name)
    claims.csv    per variant: the ledger with the variant in the paper's law's place
    features.csv  the ledger's feature tables (the variant's rows as "proposed"), one per variant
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
from ..engine.result import SimResult, load_cell
from ..engine.simulation import SimulationDiverged
from ..model.metrics import excursion, settle_time
from ..outputs import write_text
from ..paper import cells as paper_cells
from ..running.batch import simulate_many
from ..running.compose import cell_key, compose_all, controller_laws, experiment_overrides
from .band import ALTERNATIVE_SEEDS, KEY, SEED_COLS, SEEDS, TIE, load_errors
from .claims import ledger, measured_table, paper_features
from .errors import measure
from .features import features, initial_period
from .store import DIVERGED, key
from .studies.common import S_TOL

PROFILE = "digital_1khz"
PAPER_LAW = "proposed"
OUT = Path("results/deployed")
PROFILE_DIR = Path("results") / PROFILE  # make digital: the profile's features and band
CONTINUOUS_RUNS = Path("results/hirate_1khz/runs")  # the 54 table runs recorded every 1 ms (the figures')
SAMPLE_RECORD = 1e-3  # [s] the limits' record: every sample of the 1 kHz controller
STEADY_FROM = 5.0  # [s] the chattering is measured after the initial transient (T1 + T2 + 1 s)


def variants() -> list[str]:
    """The controllers whose dynamic law is first-order, in conf/controller/'s order."""
    first = {cls.law for cls in FIRST_ORDER_LAWS}
    return [c for c, (_, dyn) in controller_laws().items() if dyn in first]


def protocol_jobs(controller: str, extra: tuple[str, ...] = (), **fixed: str) -> list[list[str]]:
    """The override lists of the paper's protocol (conf/experiment/rms.yaml, which sweeps the paper's three)
    for ``controller`` with ``extra``: in each job the controller, and every swept key of ``fixed``
    (``speed_level="1"``), replaced; each job once."""
    fixed = {"controller": controller, **fixed}
    jobs = experiment_overrides("rms", list(extra))
    mine = ([o for o in job if o.split("=")[0] not in fixed] + [f"{k}={v}" for k, v in fixed.items()] for job in jobs)
    return [list(j) for j in dict.fromkeys(tuple(j) for j in mine)]


def profile_jobs(controllers: list[str], extra: tuple[str, ...] = ()) -> dict[tuple, RunParams]:
    """{cell (path, controller, speed, neso): its validated parameters} of the paper's protocol under the
    profile, for ``controllers``, at the paper's cells (speeds, NESO off/on)."""
    protocol = {(p, v, n) for p, _, v, n in paper_cells()}
    out = {}
    for c in controllers:
        for cfg in compose_all(protocol_jobs(c, (f"reading={PROFILE}", *extra))):
            k = cell_key(cfg)
            if (k[0], k[2], k[3]) in protocol:
                out[k] = RunParams.from_cfg(cfg)
    return out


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
    return {
        "u_peak": float(u.max()),
        "at_limit": float(np.mean(u >= u_max * (1 - 1e-12))) if math.isfinite(u_max) else 0.0,
        "chatter": float(np.sqrt(np.mean(du**2))) if du.size else math.nan,
        "t_S": max(settle_time(t[pre], s[f"S_{c}"][pre], S_TOL) for c in ("v", "w")),
        "T3": float(cfg["controller"]["dynamic"]["T3"]),
    }


def simulate(jobs: dict[tuple, RunParams], label: str) -> dict[tuple, SimResult | None]:
    """Each job recorded at every sample (SAMPLE_RECORD); None for a run that diverged."""
    keys = list(jobs)
    params = [dataclasses.replace(jobs[k], sim=dataclasses.replace(jobs[k].sim, record_dt=SAMPLE_RECORD)) for k in keys]
    out = simulate_many(params, [f"{label} {k}" for k in keys], keep_going=True)
    return {k: (None if isinstance(r, SimulationDiverged) else r) for k, r in zip(keys, out)}


def cell_row(name: str, key: tuple, res: SimResult | None, ref_xy: float) -> dict:
    path, _, speed, neso = key
    row = {"strategy": name, "trajectory": path, "speed": speed, "neso": neso, "ref_RMS_xy": ref_xy}
    if res is None:
        return row | {"RMS_xy": math.nan, "RMS_theta": math.nan, "ratio": math.nan, "lost": True}
    ex = excursion(res.signals)
    return row | {
        "RMS_xy": res.metrics["RMS_xy"],
        "RMS_theta": res.metrics["RMS_theta"],
        "ratio": res.metrics["RMS_xy"] / ref_xy,
        "lost": bool(ex["e_max"] > ex["path_R"]),
        **limits(res),
    }


def own_observer(res: SimResult) -> SimResult:
    """A variant's run with its own observer's estimate F0^ of its design model's disturbance F_0 where the
    features read the NESO's x3^ of F_m (the NESO does not run under a first-order law)."""
    s = res.signals
    swap = {f"F_m_{c}": s[f"F0_{c}"] for c in ("v", "w")} | {f"F_hat_{c}": s[f"F0_hat_{c}"] for c in ("v", "w")}
    return SimResult({**s, **swap}, res.metrics, res.config)


def own_features(params: list[RunParams], label: str) -> list[dict]:
    """The features of each run with the variant's own observer (own_observer); a diverged run's: NaN.  Each
    distinct run once (errors.measure asks for seed 0, the run itself, again)."""
    unique = {key(p): p for p in params}
    out = simulate_many(list(unique.values()), list(unique), keep_going=True)
    got = {k: features(own_observer(r)) if isinstance(r, SimResult) else dict(DIVERGED) for k, r in zip(unique, out)}
    return [dict(got[key(p)]) for p in params]


def own_band(E: pd.DataFrame) -> pd.DataFrame:
    """Per cell of E (error rows), RMS_xy's relative step error, twice its relative seed sd and the seeds run."""
    r = E[E.feature == "RMS_xy"].set_index(KEY)
    seeds = r[[c for c in SEED_COLS if c in r]]
    return pd.DataFrame(
        {
            "step_rel": r.step_err / r.value.abs(),
            "seed_rel": 2 * seeds.std(axis=1, ddof=1) / r.value.abs(),
            "seeds": seeds.notna().sum(axis=1),
        }
    ).reset_index()


def as_paper_law(D: pd.DataFrame, name: str) -> pd.DataFrame:
    """Rows of D with strategy ``name`` relabelled as the paper's law (the ledger's "proposed")."""
    return D.assign(strategy=D.strategy.replace({name: PAPER_LAW}))


def ledger_inputs(E_var: pd.DataFrame, name: str, F_prof: pd.DataFrame, E_prof: pd.DataFrame):
    """(F, E): the profile's feature table and error rows with the variant's cells in the paper's law's
    place; the variant's features are its error rows' values (the run the band was measured on)."""
    E_v = as_paper_law(E_var[E_var.strategy == name], name)
    F_v = E_v.set_index([*KEY, "feature"]).value.unstack("feature").reset_index()
    F_v.columns.name = None
    F = pd.concat([F_prof[F_prof.strategy != PAPER_LAW], F_v], ignore_index=True)
    E = pd.concat([E_prof[E_prof.strategy != PAPER_LAW], E_v], ignore_index=True)
    return F, E


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    out = Path(a.out)
    names = variants()
    F_prof = pd.read_csv(PROFILE_DIR / "features.csv")
    E_prof = load_errors(str(PROFILE_DIR / "band.csv"))
    cont = {k: load_cell(CONTINUOUS_RUNS, *k) for k in paper_cells() if k[1] == PAPER_LAW}
    ref = {(p, v, n): r.metrics["RMS_xy"] for (p, _, v, n), r in cont.items()}
    rows = [cell_row("continuous", k, r, ref[k[0], k[2], k[3]]) for k, r in cont.items()]
    jobs = profile_jobs(names)
    runs = simulate(jobs, "deployed")
    E_var = measure(list(jobs.items()), "deployed band", SEEDS[:ALTERNATIVE_SEEDS], simulate=own_features)
    band = own_band(E_var).set_index(KEY)
    for k, r in runs.items():
        rows.append(cell_row(k[1], k, r, ref[k[0], k[2], k[3]]) | band.loc[k].to_dict())
    claims, tables = [], []
    for name in names:
        F, E = ledger_inputs(E_var, name, F_prof, E_prof)
        L = ledger(measured_table(F, E, "deployed"), paper_features())
        claims.append(L.assign(variant=name))
        tables.append(F.assign(variant=name))
        print(f"[deployed] {name}: {int((L.verdict == TIE).sum())} of {len(L)} verdicts tied", file=sys.stderr)
    C = pd.DataFrame(rows)
    write_text(out / "cells.csv", C.to_csv(index=False, float_format="%.6g"))
    write_text(out / "errors.csv", E_var.to_csv(index=False, float_format="%.9g"))
    write_text(out / "claims.csv", pd.concat(claims).to_csv(index=False))
    write_text(out / "features.csv", pd.concat(tables).to_csv(index=False, float_format="%.9g"))
    for name in names:
        r = C[C.strategy == name]
        print(
            f"{name}: RMS_xy / continuous median {r.ratio.median():.3f}, range {r.ratio.min():.3f}-{r.ratio.max():.3f},"
            f" lost {int(r.lost.sum())}/{len(r)}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
