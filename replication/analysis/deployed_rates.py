"""The lowest sample rate of each strategy and deployed variant (REPORT.md section 11.1): the profile
reading=digital_1khz (Qbot 2 sensing, +-12 V, 1 ms driver lag, measured dV/dt) with its sample period swept
from 10 kHz down to 100 Hz, for the paper's three strategies and the proposed law's first-order variants,
on the three paths at the middle speed, NESO on.  Each run integrates the plant at its own sample period
(the profile's exponential integrator), as the digital study's runs do; this sweep is that study's sensing
and actuator row for five controllers at one speed, small enough for `make all`.

    python -m replication.analysis.deployed_rates [--out results/deployed/rates.csv]

One row per run: controller, sensing (qbot2: the profile's; exact: for the variants' bounds), path, rate [Hz],
status (ok, diverged), lost (left the path: its largest
position error above the path's half extent), RMS_xy, RMS_theta, and over the initial transient the settling
of zeta below 1e-3 m (against Theorem 1's T2) and of S into its layer (against T3), for the strategies whose
laws have them (NaN otherwise).  ``tracking`` summarises it per controller (the lowest rate down to which,
from the fastest, every path finishes on the path within DEGRADE x its fastest run's RMS_xy).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..model.metrics import excursion, settle_time
from ..outputs import write_text
from ..paper import PATHS, STRATEGIES, speeds
from .features import initial_period
from .studies.common import S_TOL

if TYPE_CHECKING:
    from ..engine.params import RunParams

# the simulating imports are made where the runs are (jobs, main): REPORT.md's reader (reporting/deployment.py)
# imports ``tracking`` and must load neither numba nor Hydra (tests/test_architecture.py)

SAMPLE_TIMES = (1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2)  # [s]: 10 kHz .. 100 Hz
DEGRADE = 2.0  # a rate "stops tracking" where a path's RMS_xy exceeds DEGRADE x the controller's fastest run
MIDDLE = 1  # speed_level of the middle speed (paper.speeds(path)[MIDDLE])
ZETA_TOL = 1e-3  # [m] zeta "reached" (Theorem 1's T2), as the digital study measures it
OUT = Path("results/deployed/rates.csv")


EXACT = ("digital.encoder_counts=0", "digital.pose_noise_xy=0", "digital.pose_noise_theta=0")


def jobs() -> list[tuple[str, str, str, float, RunParams]]:
    """(controller, sensing, path, rate [Hz], parameters) of every run: the middle speed, NESO on; the
    profile's Qbot 2 sensing for every controller, and exact sensing for the variants' bounds (stated on exact
    measurements: the pose noise alone keeps zeta above 1 mm; the paper's law's: the digital study's)."""
    from ..engine.params import RunParams
    from ..running.compose import cell_key, compose_all
    from .deployed import PROFILE, protocol_jobs, variants

    out = []
    for Ts in SAMPLE_TIMES:
        for sensing, extra in (("qbot2", ()), ("exact", EXACT)):
            for c in [*STRATEGIES, *variants()] if sensing == "qbot2" else variants():
                over = (f"reading={PROFILE}", f"digital.sample_time={Ts:g}", *extra)
                for cfg in compose_all(protocol_jobs(c, over, speed_level=str(MIDDLE), neso="true")):
                    path, _, v, _ = cell_key(cfg)
                    if path in PATHS and v == speeds(path)[MIDDLE]:
                        out.append((c, sensing, path, 1.0 / Ts, RunParams.from_cfg(cfg)))
    return out


def bounds(res) -> dict:
    """Settling over the initial transient: zeta below ZETA_TOL against T2, S in its layer against T3 [s]."""
    s, cfg = res.signals, res.config
    t = s["t"]
    pre = initial_period(t, cfg)
    kin, dyn = cfg["controller"]["kinematic"], cfg["controller"]["dynamic"]
    out = {"t_zeta": math.nan, "T2": math.nan, "t_S": math.nan, "T3": math.nan}
    if "T2" in kin:
        out |= {"t_zeta": settle_time(t[pre], s["zeta"][pre], ZETA_TOL), "T2": float(kin["T2"])}
    if "T3" in dyn:
        out |= {"t_S": max(settle_time(t[pre], s[f"S_{c}"][pre], S_TOL) for c in ("v", "w")), "T3": float(dyn["T3"])}
    return out


def tracking(df: pd.DataFrame) -> pd.DataFrame:
    """Per controller, with the profile's sensing: the lowest rate [Hz] down to which (from the fastest, to the
    first failure) every path finishes on the path within DEGRADE x its fastest run (NaN: not even the
    fastest); with exact sensing, the lowest rate down to which T2 and T3 hold on every path (from the fastest;
    NaN: not at the fastest, or no such bound); the worst ratio at 1 kHz."""
    rows = []
    exact = df[df.sensing == "exact"]
    for c, g in df[df.sensing == "qbot2"].groupby("controller", sort=False):
        fastest = g[g.rate == g.rate.max()].set_index("trajectory").RMS_xy
        g = g.assign(ratio=g.RMS_xy / g.trajectory.map(fastest))
        row = {"controller": c, "lowest_rate": math.nan, "lowest_rate_T2": math.nan, "lowest_rate_T3": math.nan}
        for rate, gr in sorted(g.groupby("rate"), key=lambda x: -x[0]):
            if not ((gr.status == "ok").all() and not gr.lost.any() and (gr.ratio <= DEGRADE).all()):
                break
            row["lowest_rate"] = rate
        for b, t in (("T2", "t_zeta"), ("T3", "t_S")):
            for rate, gr in sorted(exact[exact.controller == c].groupby("rate"), key=lambda x: -x[0]):
                if not ((gr.status == "ok").all() and gr[b].notna().all() and (gr[t] <= gr[b]).all()):
                    break
                row[f"lowest_rate_{b}"] = rate
        at1k = g[np.isclose(g.rate, 1000.0)]
        row["worst_ratio_1khz"] = float(at1k.ratio.max()) if (at1k.status == "ok").all() else math.inf
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    from ..engine.simulation import SimulationDiverged
    from ..running.batch import simulate_many

    js = jobs()
    labels = [f"rates {c} {sen} {p} {r:g} Hz" for c, sen, p, r, _ in js]
    res = simulate_many([p for *_, p in js], labels, keep_going=True)
    rows = []
    for (c, sensing, path, rate, p), r in zip(js, res):
        row = {"controller": c, "sensing": sensing, "trajectory": path, "speed": p.speed, "rate": rate}
        if isinstance(r, SimulationDiverged):
            rows.append(row | {"status": "diverged", "lost": True, "RMS_xy": math.nan, "RMS_theta": math.nan})
            continue
        ex = excursion(r.signals)
        rows.append(
            row
            | {"status": "ok", "lost": bool(ex["e_max"] > ex["path_R"])}
            | {"RMS_xy": r.metrics["RMS_xy"], "RMS_theta": r.metrics["RMS_theta"]}
            | bounds(r)
        )
    df = pd.DataFrame(rows)
    write_text(a.out, df.to_csv(index=False, float_format="%.6g"))
    print(tracking(df).to_string(index=False), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
