"""The claim functions of the ledger: each takes a feature table F (features.py; our runs, or the paper's
Tables 3-8 with RMS only) and a tie band, and returns (True / False / TIE / None, evidence).  Every
comparison goes through ``band.cmp`` (a difference within the two values' errors is a tie, counted as
such); a claim decided only by ties is a TIE.  claims.py registers them with the sentence each tests."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..paper import PATHS, STRATEGIES, speeds
from .band import EXACT, Band, _counts, _verdict
from .features import IMPACT, NESO_TOL, POS_TOL


def _cells(F: pd.DataFrame, neso=None):
    d = F if neso is None else F[F.neso == neso]
    return d.groupby(["trajectory", "speed", "neso"])


def _lowest(F: pd.DataFrame, neso: bool, band: Band):
    n = wins = ties = 0
    for _, g in _cells(F, neso):
        g = g.set_index("strategy")
        for m in ("RMS_xy", "RMS_theta"):
            n += 1
            c = band.cmp(g.loc["proposed", m], g[m].drop("proposed").min())
            wins, ties = wins + (c < 0), ties + (c == 0)
    return _verdict(wins, ties, n - wins - ties), f"proposed lowest in {_counts(wins, ties, n)} cell-metrics"


def c_lowest_without(F, band=EXACT):
    return _lowest(F, False, band)


def c_lowest_with(F, band=EXACT):
    return _lowest(F, True, band)


def c_neso_reduces(F, band=EXACT):
    """Every strategy's RMS lower with NESO, beyond the band, in a majority of its 18 comparisons."""
    parts, ok = [], True
    for c in STRATEGIES:
        d = F[F.strategy == c].pivot_table(
            index=["trajectory", "speed"], columns="neso", values=["RMS_xy", "RMS_theta"]
        )
        on, off = d.xs(True, axis=1, level=1).to_numpy().ravel(), d.xs(False, axis=1, level=1).to_numpy().ravel()
        cmp = [band.cmp(a, b) for a, b in zip(on, off)]
        lower, tied = cmp.count(-1), cmp.count(0)
        ok &= lower > len(cmp) / 2
        parts.append(f"{c} {_counts(lower, tied, len(cmp))}")
    return ok, "RMS lower with NESO: " + ", ".join(parts)


def c_neso_window(F, band=EXACT):
    """Where the disturbance measurably raises the error (without NESO, in-window > IMPACT x the
    window before), NESO must cut the in-window error by >= 20 % in most runs of every strategy.
    (Both thresholds are far outside the tie band.)"""
    ok, parts = None, []  # None: the disturbance is visible in no run, so the claim cannot be judged
    for c in STRATEGIES:
        d = F[F.strategy == c].pivot_table(index=["trajectory", "speed"], columns="neso", values=["win_err", "pre_err"])
        hit = d[("win_err", False)] > IMPACT * d[("pre_err", False)]
        cut = d[("win_err", True)] < 0.8 * d[("win_err", False)]
        if hit.any():
            ok = (ok is not False) and int((cut & hit).sum()) > hit.sum() / 2
        parts.append(
            f"{c}: disturbance visible in {int(hit.sum())}/9 runs, NESO cuts it >= 20 % in {int((cut & hit).sum())}"
        )
    return ok, "; ".join(parts)


def c_speed(F, band=EXACT):
    n = rising = tied = 0
    for _, g in F.groupby(["trajectory", "strategy", "neso"]):
        n += 1
        x = g.sort_values("speed")["RMS_xy"].to_numpy()
        steps = [band.cmp(b, a) for a, b in zip(x[:-1], x[1:])]
        rising += all(c > 0 for c in steps)
        tied += min(steps) == 0 and -1 not in steps
    return _verdict(
        rising, tied, n - rising - tied
    ), f"RMS_xy increases with speed in {_counts(rising, tied, n)} series"


def c_fastest(F, band=EXACT):
    n = first = second = tied = 0
    for _, g in _cells(F):
        n += 1
        t = g.set_index("strategy")["t_pos"]
        c1 = band.cmp_time(t["proposed"], min(t["group1"], t["group2"]))
        c2 = band.cmp_time(t["group1"], t["group2"])
        first += c1 < 0
        second += c1 < 0 and c2 < 0
        tied += c1 <= 0 and c2 <= 0 and 0 in (c1, c2)
    return (
        _verdict(second, tied, n - second - tied),
        f"proposed fastest to {POS_TOL} m in {first}/{n} runs, then Group 1 in {_counts(second, tied, n)}",
    )


def c_velocity_fastest(F, band=EXACT):
    n = k = tied = 0
    for _, g in _cells(F):
        n += 1
        t = g.set_index("strategy")["t_vel"]
        c = band.cmp_time(t["proposed"], min(t["group1"], t["group2"]))
        k, tied = k + (c < 0), tied + (c == 0)
    return _verdict(k, tied, n - k - tied), f"proposed velocity errors settle first in {_counts(k, tied, n)} runs"


def c_square_oscillation(F, band=EXACT):
    d = F[F.trajectory == "square"]
    wins = ties = n = 0
    parts = []
    for neso in (False, True):
        g = d[d.neso == neso].pivot_table(index="speed", columns="strategy", values="overshoot")
        for base in ("group1", "group2"):
            cmp = [band.cmp(b, p) for b, p in zip(g[base], g["proposed"])]  # baseline more than the proposed
            cmp += [band.cmp(b, a) for a, b in zip(g[base].to_numpy()[:-1], g[base].to_numpy()[1:])]  # grows
            n, wins, ties = n + len(cmp), wins + cmp.count(1), ties + cmp.count(0)
        parts.append(
            f"NESO {'on' if neso else 'off'}: heading overshoot [rad] by speed "
            + "; ".join(f"{c} " + "/".join(f"{x:.3f}" for x in g[c]) for c in STRATEGIES)
        )
    return _verdict(wins, ties, n - wins - ties), f"{_counts(wins, ties, n)} comparisons as claimed | " + " | ".join(
        parts
    )


def c_group2_square(F, band=EXACT):
    d = F[(F.trajectory == "square") & (F.speed == max(speeds("square")))]
    cmp, worst = [], []
    for n in (False, True):
        r = d[d.neso == n].set_index("strategy")["RMS_xy"]
        worst.append(r.idxmax())
        cmp.append(band.cmp(r["group2"], r.drop("group2").max()))
    wins, ties = cmp.count(1), cmp.count(0)
    return _verdict(wins, ties, 2 - wins - ties), (
        f"highest RMS_xy on the square at {max(speeds('square'))} m/s: {worst} (NESO off, on)"
        + (f"; {ties} within the tie band" if ties else "")
    )


def c_low_speed_advantage(F, band=EXACT):
    """proposed / best baseline RMS_xy (without NESO) smallest at the lowest speed on every path."""
    wins = ties = 0
    parts = []
    d = F[F.neso == False]  # noqa: E712
    for traj in PATHS:
        g = d[d.trajectory == traj].pivot_table(index="speed", columns="strategy", values="RMS_xy")
        r = [band.ratio(row["proposed"], min(row["group1"], row["group2"])) for _, row in g.iterrows()]
        cmp = [band.cmp(r[0][0], x, r[0][1], e) for x, e in r[1:]]
        wins, ties = wins + all(c < 0 for c in cmp), ties + (0 in cmp and 1 not in cmp)
        parts.append(f"{traj} " + "/".join(f"{x:.2f}" for x, _ in r))
    n = len(PATHS)
    return _verdict(wins, ties, n - wins - ties), "proposed / best baseline RMS_xy by speed: " + ", ".join(parts)


def c_group2_early_oscillation(F, band=EXACT):
    """Circle (4.1): Group 2 oscillates most in the early stage, more so at higher speed, and converges last."""
    d = F[F.trajectory == "circle"]
    wins = ties = n = 0
    parts = []
    for neso in (False, True):
        g = d[d.neso == neso].pivot_table(index="speed", columns="strategy", values=["osc_early", "t_pos"])
        osc, tp = g["osc_early"], g["t_pos"]
        cmp = [band.cmp(o["group2"], o.drop("group2").max()) for _, o in osc.iterrows()]  # most oscillation
        cmp += [band.cmp(b, a) for a, b in zip(osc["group2"].to_numpy()[:-1], osc["group2"].to_numpy()[1:])]
        cmp += [band.cmp_time(r["group2"], r.drop("group2").max()) for _, r in tp.iterrows()]  # converges last
        n, wins, ties = n + len(cmp), wins + cmp.count(1), ties + cmp.count(0)
        if not neso:
            parts.append(
                "early heading back-and-forth [rad] by speed: "
                + "; ".join(f"{c} " + "/".join(f"{x:.3f}" for x in osc[c]) for c in STRATEGIES)
            )
    return _verdict(wins, ties, n - wins - ties), f"{_counts(wins, ties, n)} comparisons as claimed | " + parts[0]


def c_second_turn(F, band=EXACT):
    """Square (4.3): after the second right-angle turn Group 2's position error is the highest, at every speed."""
    d = F[F.trajectory == "square"]
    cmp = []
    for _, g in d.groupby(["speed", "neso"]):
        r = g.set_index("strategy")["turn2_err"]
        cmp.append(band.cmp(r["group2"], r.drop("group2").max()))
    wins, ties = cmp.count(1), cmp.count(0)
    top = d[(d.speed == d.speed.max()) & ~d.neso].set_index("strategy")["turn2_err"]
    return _verdict(wins, ties, len(cmp) - wins - ties), (
        f"Group 2 highest after the second turn in {_counts(wins, ties, len(cmp))} runs; at {d.speed.max()} m/s "
        "without NESO [m]: " + ", ".join(f"{c} {top[c]:.3f}" for c in STRATEGIES)
    )


def c_corner_response(F, band=EXACT):
    """Square (4.3, Fig. 18): at the corners the proposed law gives a larger control output and recovers sooner."""
    d = F[F.trajectory == "square"]
    wins = ties = n = 0
    for _, g in d.groupby(["speed", "neso"]):
        r = g.set_index("strategy")
        cmp = [band.cmp(r.loc["proposed", "u_corner"], r["u_corner"].drop("proposed").max()) * -1]  # larger
        cmp += [band.cmp_time(r.loc["proposed", "t_recover"], r["t_recover"].drop("proposed").min())]  # sooner
        n, wins, ties = n + 2, wins + cmp.count(-1), ties + cmp.count(0)
    top = d[(d.speed == d.speed.max()) & ~d.neso].set_index("strategy")
    return _verdict(wins, ties, n - wins - ties), (
        f"{_counts(wins, ties, n)} comparisons as claimed; at {d.speed.max()} m/s without NESO, corner peak |u| [V] "
        + ", ".join(f"{c} {top.loc[c, 'u_corner']:.3g}" for c in STRATEGIES)
        + "; mean recovery [s] "
        + ", ".join(f"{c} {top.loc[c, 't_recover']:.2f}" for c in STRATEGIES)
    )


def c_neso_where(F, band=EXACT):
    """4.4: NESO's reduction of RMS_xy is larger at the highest speed than at the lowest (every path and
    strategy) and larger on the eight and the square than on the circle (every strategy, mean over speeds)."""
    wins = ties = n = 0
    gain = {}
    for (traj, c), g in F.groupby(["trajectory", "strategy"]):
        d = g.pivot_table(index="speed", columns="neso", values="RMS_xy")
        rs = [band.ratio(row[True], row[False]) for _, row in d.iterrows()]  # on / off and its error
        gain[traj, c] = [(1 - r, e) for r, e in rs]
        (lo, elo), (hi, ehi) = gain[traj, c][0], gain[traj, c][-1]
        cm = band.cmp(hi, lo, ehi, elo)
        n, wins, ties = n + 1, wins + (cm > 0), ties + (cm == 0)
    for c in STRATEGIES:
        circ = np.mean([x for x, _ in gain["circle", c]]), np.mean([e for _, e in gain["circle", c]])
        for traj in ("eight", "square"):
            m = np.mean([x for x, _ in gain[traj, c]]), np.mean([e for _, e in gain[traj, c]])
            cm = band.cmp(m[0], circ[0], m[1], circ[1])
            n, wins, ties = n + 1, wins + (cm > 0), ties + (cm == 0)
    shown = ", ".join(f"{c} " + "/".join(f"{100 * x:.2g}" for x, _ in gain["square", c]) for c in STRATEGIES)
    return _verdict(wins, ties, n - wins - ties), (
        f"{_counts(wins, ties, n)} comparisons as claimed; NESO's RMS_xy reduction [%] on the square by speed: {shown}"
    )


def c_neso_estimates(F, band=EXACT):
    """Section 3.2.1 in closed loop: inside the disturbance window NESO's x3^ follows F_m within NESO_TOL
    (relative RMS, the worse channel) in every run."""
    e = F["neso_err"]
    if e.isna().all():
        return None, "no disturbance inside the window"
    ok = int((e < NESO_TOL).sum())
    worst = F.loc[e.idxmax()]
    where = f"{worst.trajectory} {worst.strategy} {worst.speed} m/s, NESO {'on' if worst.neso else 'off'}"
    return bool(ok == e.notna().sum()), (
        f"relative RMS error of x3^ below {NESO_TOL:g} in {ok}/{int(e.notna().sum())} runs; "
        f"median {e.median():.3g}, worst {e.max():.3g} ({where})"
    )
