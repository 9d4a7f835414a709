"""Sensitivity of the claims ledger to the choices the paper leaves open.

    python -m replication sensitivity [--out results/sensitivity.csv]   # + results/sensitivity_features.csv

For each alternative reading (one deviation of REPORT.md at a time, everything else at its default) the
54 table runs are simulated again (or taken from the run store, which the reading search fills with most
of them) and every claim of claims.py re-evaluated with each run's own measured errors (errors.py,
band.py).  The result is the choice x claim -> verdict table of REPORT.md.
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from ..engine.params import RunParams
from ..outputs import write_text
from ..paper import STRATEGIES
from ..running.compose import cell_key, compose_all, table_overrides
from .band import ALTERNATIVES_CSV, BAND_CSV, KEY, load_errors
from .claims import ledger, measured_table
from .features import feature_frame
from .readings import FACTORS
from .store import features_of

ALL = STRATEGIES
# (deviation id, description, overrides, strategies they apply to, trajectories they apply to): the
# defaults, each factor of the reading search alone (a reading key steers only the runs that use it, so
# it applies to all), and the choices that are not binary readings
VARIANTS = [
    ("-", "defaults", [], ALL, None),
    *[(f.id, f.alternative, list(f.overrides), ALL, None) for f in FACTORS],
    ("D-DIST", "disturbance enters as wheel torques", ["disturbance.entry=wheel_torque"], ALL, None),
    ("D-DIST", "disturbance window [0.1, 0.3]", ["disturbance.t1=0.1", "disturbance.t2=0.3"], ALL, None),
    ("D-DIST", "no disturbance", ["disturbance.enabled=false"], ALL, None),
    # the noise's sample time with the force entry: why it is a factor of the search
    ("D-DIST", "force entry, noise drawn at every step", ["reading.disturbance_entry=force", "+noise=step"], ALL, None),
    ("D-TSIM", "two laps", ["sim.laps=2"], ALL, None),
    ("D-SAT", "sign instead of sat (layer 0)", ["controller.dynamic.sat_layer=0.0"], ("proposed",), None),
    ("D-SAT", "wide sat layer 0.2", ["controller.dynamic.sat_layer=0.2"], ("proposed",), None),
    ("D-VCDOT", "command filter 50 rad/s", ["command_filter.omega=50"], ALL, None),
    ("K2", "no y-error term in omega_c (k2 = 0)", ["controller.kinematic.k2=0"], ("proposed",), None),
]


def variant_sets(variant) -> list[list[str]]:
    """The 54 table runs' override sets under one variant (its overrides on the runs it applies to)."""
    _, _, overrides, strategies, trajectory = variant
    sets = []
    for o, cfg in zip(table_overrides(), compose_all(table_overrides())):
        traj, ctrl = cell_key(cfg)[:2]
        applies = ctrl in strategies and (trajectory is None or traj == trajectory)
        sets.append(o + (overrides if applies else []))
    return sets


def evaluate(variant, default: pd.DataFrame, alternatives: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The features and the ledger of the 54 table runs under one variant (runs from the run store, store.py),
    each cell judged within its own measured errors: those of its run under the variant where the variant
    changes it (results/band_alternatives.csv), the defaults' (results/band.csv) where it does not."""
    cfgs = compose_all(variant_sets(variant))
    feats = features_of([RunParams.from_cfg(c) for c in cfgs], label=f"sensitivity {variant[1]}")
    F = feature_frame([(cell_key(c), f) for c, f in zip(cfgs, feats)])
    mine = alternatives[alternatives.alternative == variant[1]].drop(columns="alternative")
    changed = set(map(tuple, mine[KEY].itertuples(index=False)))
    kept = default[[tuple(k) not in changed for k in default[KEY].itertuples(index=False)]]
    E = pd.concat([mine, kept], ignore_index=True)
    for f, g in next((fa.post_hoc for fa in FACTORS if fa.alternative == variant[1]), ()):
        # a post-hoc factor's runs are the defaults', measured otherwise: their errors of the feature it reads
        E = pd.concat([E[E.feature != f], E[E.feature == g].assign(feature=f)], ignore_index=True)
    return F, ledger(measured_table(F, E, f"the band of '{variant[1]}' ({ALTERNATIVES_CSV})"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/sensitivity.csv")
    a = ap.parse_args(argv)
    rows, frames = [], []
    default, alternatives = load_errors(BAND_CSV), load_errors(ALTERNATIVES_CSV)
    for v in VARIANTS:
        dev, desc, overrides, _, _ = v
        F, L = evaluate(v, default, alternatives)
        frames.append(F.assign(deviation=dev, choice=desc))
        for r in L.itertuples():
            rows.append(
                {
                    "deviation": dev,
                    "choice": desc,
                    "overrides": " ".join(overrides),
                    "claim": r.id,
                    "verdict": r.verdict,
                    "evidence": r.evidence,
                    "wins": r.wins,
                    "ties": r.ties,
                    "compared": r.compared,
                }
            )
        print(f"{dev:9s} {desc:40s} " + " ".join(f"{r.id}:{r.verdict}" for r in L.itertuples()), flush=True)
    write_text(a.out, pd.DataFrame(rows).to_csv(index=False))
    # the runs' features under each variant (REPORT.md's measured effects of the deviations, section 5)
    features_out = a.out.removesuffix(".csv") + "_features.csv"
    write_text(features_out, pd.concat(frames, ignore_index=True).to_csv(index=False, float_format="%.6g"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
