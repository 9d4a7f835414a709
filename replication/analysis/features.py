"""Per-run features of the claims ledger (RMS, settling times, heading overshoot, in-window error, NESO
estimation error, control peaks, the square's corners), the feature table of a set of runs in the tables'
cell order, and the paper's Tables 3-8 as a feature table (RMS only).  Reads result files only."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..engine.result import SimResult, load_cell
from ..model.metrics import RMSParams, disturbance_window, interval_rms, rms_metrics, settle_time
from ..paper import PAPER_TABLES, PATHS, STRATEGIES, cells

POS_TOL = 0.05  # [m]   position error that counts as "converged"
VEL_TOL = 0.01  # [m/s] and [rad/s] for e_v, e_omega
IMPACT = 1.2  # in-window / pre-window error above which the disturbance has a measurable impact
CORNER_WINDOW = 1.0  # [s] after a corner of the square in which its control peak is measured
NESO_TOL = 0.2  # relative RMS estimation error of F_m that counts as "NESO estimates the disturbance"


def features(res: SimResult) -> dict:
    """Per-run features.

    RMS_xy_sum_world  RMS_xy as RMS(x_ref - x) + RMS(y_ref - y) over the record (rms.position = sum_world,
                  D-RMS): the search's post-hoc factor rms_sum_world reads it in RMS_xy's place [m]
    t_pos, t_vel  settling times of the initial transient, measured before the disturbance window
                  opens (and, on the square, before the first corner) [s]
    overshoot     -min e_theta [rad]: on the square e_theta steps by +pi/2 at each corner, so a negative
                  e_theta is the swing past the new heading (the "oscillation" of Section 4.3)
    osc_early     back-and-forth of the heading error over the same initial period: its total variation
                  minus its net change [rad] (0 for a monotone transient; Section 4.1's "oscillation in
                  the early control stages")
    win_err, win_theta   RMS position [m] and heading [rad] error inside the disturbance window
    pre_err       RMS position error [m] in an equally long window just before it
    steady_xy, steady_theta  RMS position [m] and heading [rad] error after convergence: from the run's own
                  t_pos (from the window's end if it never settled before the window) to the end, outside
                  the window (the accuracy that whole-run RMS, dominated by the initial transient, hides)
    neso_err      NESO's relative RMS estimation error of F_m inside the window, the worse channel:
                  RMS(x3^ - F_m) / RMS(F_m) (the observer always runs, so with or without feedforward)
    u_peak        max |u_r|, |u_l| over the record [V] (a spike between two records is missed: the 100 Hz record
                  reads the square's corner spikes low; the studies that read it record at 1 kHz)
    square only (corners at t_k = k side / speed, k >= 1; the start's 90-degree turn is the first turn):
    turn2_err     RMS position error [m] over the side after the second turn (t_1 to t_2)
    u_corner      max |u| within CORNER_WINDOW after each corner, the largest over the corners [V]
    t_recover     mean over the corners of the time until the position error stays below POS_TOL for
                  the rest of that side [s] (inf: never)
    The interval RMS values come from the running integrals the integrator records (exact between records).
    """
    s, cfg = res.signals, res.config
    t = s["t"]
    T = t[-1]
    t1, t2 = disturbance_window(cfg["disturbance"], T)
    square = cfg["trajectory"]["name"] == "square"
    pre = initial_period(t, cfg)
    pos = np.hypot(s["e_x"], s["e_y"])
    win = (t >= t1) & (t < t2)
    xy = lambda *iv: interval_rms(t, s["int_e_xy2"], iv)  # noqa: E731
    th = lambda *iv: interval_rms(t, s["int_e_th2"], iv)  # noqa: E731
    u = np.maximum(np.abs(s["u_r"]), np.abs(s["u_l"]))
    eth = s["e_theta"][pre]
    t_pos = settle_time(t[pre], pos[pre], POS_TOL)
    start = t_pos if math.isfinite(t_pos) else t2
    steady = [(start, min(t1, T) if start < t1 else start), (max(start, t2), T)]
    out = {
        "RMS_xy": res.metrics["RMS_xy"],
        "RMS_xy_sum_world": rms_metrics(s, T, math.nan, math.nan, RMSParams(position="sum_world"))[0],
        "RMS_theta": res.metrics["RMS_theta"],
        "t_pos": t_pos,
        "t_vel": max(settle_time(t[pre], s["e_v"][pre], VEL_TOL), settle_time(t[pre], s["e_omega"][pre], VEL_TOL)),
        "overshoot": float(max(0.0, -s["e_theta"].min())),
        "osc_early": float(np.abs(np.diff(eth)).sum() - abs(eth[-1] - eth[0])) if len(eth) > 1 else math.nan,
        "win_err": xy((t1, t2)),
        "win_theta": th((t1, t2)),
        "pre_err": xy((2 * t1 - t2, t1)),
        "steady_xy": xy(*steady),
        "steady_theta": th(*steady),
        "neso_err": _neso_error(s, win),
        "u_peak": float(u.max()),
    }
    if square:
        out.update(_corners(t, pos, u, cfg["trajectory"]["side"] / cfg["speed"]))
    return out


def initial_period(t: np.ndarray, cfg: dict) -> np.ndarray:
    """Mask of the initial transient of a run recorded at t [s]: before the disturbance window opens and,
    on the square, before the first corner (where the settling times of the ledger are measured)."""
    end = disturbance_window(cfg["disturbance"], t[-1], when_off=True)[0]
    if cfg["trajectory"]["name"] == "square":
        end = min(end, cfg["trajectory"]["side"] / cfg["speed"])
    return t < end


def _neso_error(s, win) -> float:
    worst = math.nan
    for c in ("v", "w"):
        f, est = s[f"F_m_{c}"][win], s[f"F_hat_{c}"][win]
        ref = float(np.sqrt(np.mean(f**2))) if win.any() else 0.0
        if ref > 0:
            e = float(np.sqrt(np.mean((est - f) ** 2))) / ref
            worst = e if math.isnan(worst) else max(worst, e)
    return worst


def _corners(t, pos, u, side_time: float) -> dict:
    corners = np.arange(1, int(t[-1] / side_time + 1e-9) + 1) * side_time
    corners = corners[corners < t[-1]]
    peaks, recover = [], []
    for tk in corners:
        side = (t >= tk) & (t < tk + side_time)
        peaks.append(float(u[(t >= tk) & (t < tk + CORNER_WINDOW)].max()))
        recover.append(max(settle_time(t[side], pos[side], POS_TOL) - tk, 0.0))  # 0: settled throughout
    after2 = (t >= side_time) & (t < 2 * side_time)
    return {
        "turn2_err": float(np.sqrt(np.mean(pos[after2] ** 2))) if after2.any() else math.nan,
        "u_corner": max(peaks) if peaks else math.nan,
        "t_recover": float(np.mean(recover)) if recover else math.nan,
    }


def feature_table(results: dict) -> pd.DataFrame:
    """results: {(trajectory, strategy, speed, neso): SimResult or None (diverged)} -> one row per run."""
    return feature_frame([(k, features(r) if isinstance(r, SimResult) else None) for k, r in results.items()])


def feature_frame(rows: list[tuple[tuple, dict | None]]) -> pd.DataFrame:
    """[((trajectory, strategy, speed, neso), features or None for a diverged run)] -> one row per run, in the
    tables' cell order whatever order the runs came in (ties are then broken the same way)."""
    out = []
    for (traj, ctrl, speed, neso), f in rows:
        f = f if f is not None else {"RMS_xy": math.nan, "RMS_theta": math.nan}
        out.append({"trajectory": traj, "strategy": ctrl, "speed": speed, "neso": neso, **f})
    return _cell_order(pd.DataFrame(out))


def _cell_order(F: pd.DataFrame) -> pd.DataFrame:
    key = {**{p: i for i, p in enumerate(PATHS)}, **{s: i for i, s in enumerate(STRATEGIES)}}
    by = ["trajectory", "strategy", "speed", "neso"]
    return F.sort_values(by, key=lambda c: c.map(key) if c.name in ("trajectory", "strategy") else c).reset_index(
        drop=True
    )


def paper_features() -> pd.DataFrame:
    """The paper's Tables 3-8 (data/paper_tables.csv) as a feature table with RMS_xy and RMS_theta only:
    every claim that needs nothing else is judged on the paper's own numbers too."""
    P = pd.read_csv(PAPER_TABLES)
    F = P.pivot_table(index=["trajectory", "strategy", "speed", "neso"], columns="metric", values="value")
    F = F.reset_index()
    F.columns.name = None
    F["neso"] = F["neso"].astype(bool)
    return _cell_order(F)


def load_results(root: str | Path) -> dict:
    return {cell: load_cell(root, *cell) for cell in cells()}
