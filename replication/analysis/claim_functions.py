"""The claim functions of the ledger: each takes a feature table (features.py; our runs, or the paper's
Tables 3-8 with RMS only) and returns (True / False / TIE / None, evidence).  The table's values carry their
errors (band.Measured: our runs' measured per cell, errors.py; a uniform band.Band for the paper's tables and
test tables), and every comparison goes through ``band.cmp`` (a difference within the two values' errors is a
tie, counted as such); a claim decided only by ties is a TIE.  A value that is missing or NaN (a cell the
table lacks, a window a run does not reach) is left out of the comparisons, never counted against the claim.
claims.py registers them with the sentence each tests.

The functions read the table through ``Cells`` (dictionary lookups: the reading search judges every claim
on thousands of tables); they accept a DataFrame and a Band too and wrap them.
"""

from __future__ import annotations

import math
import statistics

from ..paper import PATHS, STRATEGIES
from .band import EXACT, TIE, Band, Evidence, _counts, _verdict, cmp, mean
from .cells import Cells, cells_of
from .features import IMPACT, NESO_TOL, POS_TOL

BASELINES = tuple(s for s in STRATEGIES if s != "proposed")


def _known(*xs) -> bool:
    return not any(math.isnan(float(x)) for x in xs)


def lowest_counts(T: Cells, values, neso=None, paths=None) -> tuple[int, int, int]:
    """(wins, ties, compared): in how many cell-metrics (cells of ``paths`` with ``neso``, None: all, times
    ``values``) the proposed strategy's value is the lowest of the three, each compared within the two values'
    errors."""
    n = wins = ties = 0
    for p, v, ne in T.cells(neso, paths):
        for m in values:
            a, b = T(m, p, "proposed", v, ne), T.best_other(m, p, v, ne)
            if not _known(a, b):
                continue
            c = cmp(a, b)
            n, wins, ties = n + 1, wins + (c < 0), ties + (c == 0)
    return wins, ties, n


def _lowest(F, neso, band: Band, values=("RMS_xy", "RMS_theta"), what: str = "cell-metrics", paths=None):
    """The proposed strategy's value lowest of the three in every cell (neso: False, True or None for both) of
    ``paths`` (all if None), for each of ``values``."""
    wins, ties, n = lowest_counts(cells_of(F, band), values, neso, paths)
    return _verdict(wins, ties, n - wins - ties), Evidence(
        f"proposed lowest in {_counts(wins, ties, n)} {what}", wins, ties, n
    )


def c_lowest_without(F, band=EXACT):
    return _lowest(F, False, band)


def c_lowest_with(F, band=EXACT):
    return _lowest(F, True, band)


def c_lowest_position_without(F, band=EXACT):
    """C1 with "RMS error" read as the position RMS alone (RMS_xy)."""
    return _lowest(F, False, band, ("RMS_xy",), "position cell-metrics")


def c_lowest_position_with(F, band=EXACT):
    """C2 with "RMS error" read as the position RMS alone (RMS_xy)."""
    return _lowest(F, True, band, ("RMS_xy",), "position cell-metrics")


def _steady(F, band, path: str):
    return _lowest(
        F, None, band, ("steady_xy", "steady_theta"), f"cell-metrics on the {path} after convergence", [path]
    )


def c_accuracy_steady_circle(F, band=EXACT):
    """4.1 ("the proposed strategy still has better accuracy than the other two groups", the zoomed plots of
    the circle), after the initial transient: the proposed strategy's position and heading RMS after its own
    convergence, outside the disturbance window (features.steady_*), lowest of the three in every circle cell,
    NESO off and on."""
    return _steady(F, band, "circle")


def c_accuracy_steady_square(F, band=EXACT):
    """4.3 ("from the zoomed-in plot ... the proposed control strategy has higher tracking accuracy"): as
    c_accuracy_steady_circle, on the right-angle path."""
    return _steady(F, band, "square")


def c_accuracy_window(F, band=EXACT):
    """4.1 (the zoomed plots): inside the disturbance window the proposed strategy's position and heading RMS
    lowest of the three in every cell, NESO off and on (cells whose run does not reach the window are left out)."""
    return _lowest(F, None, band, ("win_err", "win_theta"), "cell-metrics inside the window")


def c_neso_reduces(F, band=EXACT):
    """Every strategy's RMS lower with NESO, beyond the band, in a majority of its comparisons (a cell
    missing on either side, as in the paper's tables without the D-TABLES cells, is left out)."""
    T = cells_of(F, band)
    parts, ok, total = [], True, [0, 0, 0]
    for c in STRATEGIES:
        cs = []
        for p, v, _ in T.cells(False):
            for m in ("RMS_xy", "RMS_theta"):
                on, off = T(m, p, c, v, True), T(m, p, c, v, False)
                if _known(on, off):
                    cs.append(cmp(on, off))
        lower, tied = cs.count(-1), cs.count(0)
        ok &= lower > len(cs) / 2
        parts.append(f"{c} {_counts(lower, tied, len(cs))}")
        total = [total[0] + lower, total[1] + tied, total[2] + len(cs)]
    return ok, Evidence("RMS lower with NESO: " + ", ".join(parts), *total)


def c_neso_window(F, band=EXACT):
    """Judged for each strategy on the runs where the disturbance measurably raises its error (without
    NESO, in-window > IMPACT x the window before): NESO must cut the in-window error by >= 20 % in most of
    them.  A strategy whose error the disturbance does not visibly raise is no evidence either way and is
    listed as not judged, with what NESO does to its in-window error.  (Both thresholds are far outside the
    tie band.)"""
    T = cells_of(F, band)
    ok, parts, unjudged = None, [], []  # None: the disturbance is visible in no run, so it cannot be judged
    for c in STRATEGIES:
        runs = [(p, v) for p, v, _ in T.cells(False)]
        off = [T("win_err", p, c, v, False) for p, v in runs]
        on = [T("win_err", p, c, v, True) for p, v in runs]
        hit = [w.x > IMPACT * T("pre_err", p, c, v, False).x for (p, v), w in zip(runs, off)]
        cut = [b.x < 0.8 * a.x for a, b in zip(off, on)]
        n_hit, n_cut = sum(hit), sum(h and k for h, k in zip(hit, cut))
        if n_hit:
            ok = (ok is not False) and n_cut > n_hit / 2
            parts.append(f"{c}: disturbance visible in {n_hit}/{len(runs)} runs, NESO cuts it >= 20 % in {n_cut}")
        else:
            change = [b.x / a.x - 1 for a, b in zip(off, on) if _known(a, b)]
            effect = (
                f"NESO changes its in-window error by {100 * min(change):+.2g} to {100 * max(change):+.2g} %"
                if change
                else "no in-window error to compare"
            )
            unjudged.append(f"{c} (disturbance visible in 0/{len(runs)} runs; {effect})")
    return ok, "; ".join(parts) + ("; not judged: " + "; ".join(unjudged) if unjudged else "")


def c_speed(F, band=EXACT):
    T = cells_of(F, band)
    n = rising = tied = 0
    for p in T.paths:
        for c in STRATEGIES:
            for ne in T.neso:
                x = [y for v in T.speeds[p] if not math.isnan((y := T("RMS_xy", p, c, v, ne)).x)]
                steps = [cmp(b, a) for a, b in zip(x[:-1], x[1:])]
                if not steps:
                    continue
                n += 1
                rising += all(s > 0 for s in steps)
                tied += min(steps) == 0 and -1 not in steps
    text = f"RMS_xy increases with speed in {_counts(rising, tied, n)} series"
    return _verdict(rising, tied, n - rising - tied), Evidence(text, rising, tied, n)


def c_fastest(F, band=EXACT, then_group1=("circle",)):
    """As the paper says it: in every run the proposed strategy reaches POS_TOL first ("the fastest
    convergence", 4.1-4.3), and on the paths of ``then_group1`` Group 1 second ("followed by Group 1": 4.1,
    the circle).  c_fastest_every_path is the stricter reading, Group 1 second on every path."""
    T = cells_of(F, band)
    n = first = wins = tied = 0
    for p, v, ne in T.cells():
        t = {s: T("t_pos", p, s, v, ne) for s in STRATEGIES}
        n += 1
        c1 = cmp(t["proposed"], min(t["group1"], t["group2"], key=float))
        c2 = cmp(t["group1"], t["group2"]) if p in then_group1 else -1
        first += c1 < 0
        wins += c1 < 0 and c2 < 0
        tied += c1 <= 0 and c2 <= 0 and 0 in (c1, c2)
    which = ", ".join(then_group1)
    text = (
        f"proposed fastest to {POS_TOL} m in {first}/{n} runs; as claimed (Group 1 second on the {which}) in "
        f"{_counts(wins, tied, n)}"
    )
    return _verdict(wins, tied, n - wins - tied), Evidence(text, wins, tied, n)


def c_fastest_every_path(F, band=EXACT):
    return c_fastest(F, band, then_group1=PATHS)


def c_velocity_fastest(F, band=EXACT):
    T = cells_of(F, band)
    n = k = tied = 0
    for p, v, ne in T.cells():
        n += 1
        c = cmp(T("t_vel", p, "proposed", v, ne), T.best_other("t_vel", p, v, ne))
        k, tied = k + (c < 0), tied + (c == 0)
    text = f"proposed velocity errors settle first in {_counts(k, tied, n)} runs"
    return _verdict(k, tied, n - k - tied), Evidence(text, k, tied, n)


def _series(T: Cells, feature, path, strategy, neso) -> list[float]:
    return [T(feature, path, strategy, v, neso) for v in T.speeds.get(path, [])]


def _shown(T: Cells, feature, path, neso, fmt=".3f") -> str:
    return "; ".join(f"{c} " + "/".join(f"{x:{fmt}}" for x in _series(T, feature, path, c, neso)) for c in STRATEGIES)


def c_square_oscillation(F, band=EXACT, every_step=False):
    """4.3: both baselines overshoot the new heading more than the proposed law at every speed, and more at
    the highest speed than at the lowest (every_step: the stricter reading, more at each faster speed)."""
    T = cells_of(F, band)
    wins = ties = n = 0
    parts = []
    for ne in (False, True):
        prop = _series(T, "overshoot", "square", "proposed", ne)
        for base in BASELINES:
            x = _series(T, "overshoot", "square", base, ne)
            cs = [cmp(b, q) for b, q in zip(x, prop)]  # the baseline more than the proposed
            steps = zip(x[:-1], x[1:]) if every_step else [(x[0], x[-1])]
            cs += [cmp(b, a) for a, b in steps]  # grows with speed
            n, wins, ties = n + len(cs), wins + cs.count(1), ties + cs.count(0)
        parts.append(
            f"NESO {'on' if ne else 'off'}: heading overshoot [rad] by speed " + _shown(T, "overshoot", "square", ne)
        )
    text = f"{_counts(wins, ties, n)} comparisons as claimed | " + " | ".join(parts)
    return _verdict(wins, ties, n - wins - ties), Evidence(text, wins, ties, n)


def c_square_oscillation_every_step(F, band=EXACT):
    return c_square_oscillation(F, band, every_step=True)


def c_group2_square(F, band=EXACT):
    T = cells_of(F, band)
    top = T.speeds["square"][-1]
    cs, worst = [], []
    for ne in (False, True):
        r = {s: T("RMS_xy", "square", s, top, ne) for s in STRATEGIES}
        worst.append(max(r, key=lambda s: r[s].x))
        cs.append(cmp(r["group2"], T.best_other("RMS_xy", "square", top, ne, "group2", max)))
    wins, ties = cs.count(1), cs.count(0)
    text = f"highest RMS_xy on the square at {top} m/s: {worst} (NESO off, on)" + (
        f"; {ties} within the tie band" if ties else ""
    )
    return _verdict(wins, ties, 2 - wins - ties), Evidence(text, wins, ties, 2)


def c_low_speed_advantage(F, band=EXACT):
    """proposed / best baseline RMS_xy (without NESO) smallest at the lowest speed on every path."""
    T = cells_of(F, band)
    wins = ties = 0
    parts = []
    for p in T.paths:
        r = [T("RMS_xy", p, "proposed", v, False) / T.best_other("RMS_xy", p, v, False) for v in T.speeds[p]]
        cs = [cmp(r[0], x) for x in r[1:]]
        wins, ties = wins + all(c < 0 for c in cs), ties + (0 in cs and 1 not in cs)
        parts.append(f"{p} " + "/".join(f"{x:.2f}" for x in r))
    n = len(T.paths)
    text = "proposed / best baseline RMS_xy by speed: " + ", ".join(parts)
    return _verdict(wins, ties, n - wins - ties), Evidence(text, wins, ties, n)


def c_group2_early_oscillation(F, band=EXACT):
    """Circle (4.1): Group 2 oscillates most in the early stage, more so at higher speed, and converges last."""
    T = cells_of(F, band)
    wins = ties = n = 0
    speeds = T.speeds["circle"]
    for ne in (False, True):
        osc = _series(T, "osc_early", "circle", "group2", ne)
        cs = [cmp(o, T.best_other("osc_early", "circle", v, ne, "group2", max)) for v, o in zip(speeds, osc)]
        cs += [cmp(b, a) for a, b in zip(osc[:-1], osc[1:])]  # more at higher speed
        cs += [
            cmp(T("t_pos", "circle", "group2", v, ne), T.best_other("t_pos", "circle", v, ne, "group2", max))
            for v in speeds
        ]  # converges last
        n, wins, ties = n + len(cs), wins + cs.count(1), ties + cs.count(0)
    shown = "early heading back-and-forth [rad] by speed: " + _shown(T, "osc_early", "circle", False)
    text = f"{_counts(wins, ties, n)} comparisons as claimed | " + shown
    return _verdict(wins, ties, n - wins - ties), Evidence(text, wins, ties, n)


def c_second_turn(F, band=EXACT):
    """Square (4.3): after the second right-angle turn Group 2's position error is the highest, at every speed."""
    T = cells_of(F, band)
    cs = [
        cmp(T("turn2_err", p, "group2", v, ne), T.best_other("turn2_err", p, v, ne, "group2", max))
        for p, v, ne in T.cells(paths=["square"])
    ]
    wins, ties = cs.count(1), cs.count(0)
    top = T.speeds["square"][-1]
    text = (
        f"Group 2 highest after the second turn in {_counts(wins, ties, len(cs))} runs; at {top} m/s "
        "without NESO [m]: " + ", ".join(f"{c} {T('turn2_err', 'square', c, top, False):.3f}" for c in STRATEGIES)
    )
    return _verdict(wins, ties, len(cs) - wins - ties), Evidence(text, wins, ties, len(cs))


def c_corner_response(F, band=EXACT):
    """Square (4.3, Fig. 18): at the corners the proposed law gives a larger control output and recovers sooner."""
    T = cells_of(F, band)
    wins = ties = n = 0
    for p, v, ne in T.cells(paths=["square"]):
        cs = [-cmp(T("u_corner", p, "proposed", v, ne), T.best_other("u_corner", p, v, ne, pick=max))]  # larger
        cs += [cmp(T("t_recover", p, "proposed", v, ne), T.best_other("t_recover", p, v, ne))]  # sooner
        n, wins, ties = n + 2, wins + cs.count(-1), ties + cs.count(0)
    top = T.speeds["square"][-1]
    at = lambda f, c: T(f, "square", c, top, False)  # noqa: E731
    return _verdict(wins, ties, n - wins - ties), Evidence(
        f"{_counts(wins, ties, n)} comparisons as claimed; at {top} m/s without NESO, corner peak |u| [V] "
        + ", ".join(f"{c} {at('u_corner', c):.3g}" for c in STRATEGIES)
        + "; mean recovery [s] "
        + ", ".join(f"{c} {at('t_recover', c):.2f}" for c in STRATEGIES),
        wins,
        ties,
        n,
    )


def _majority(wins: int, ties: int, losses: int):
    """holds when most decided comparisons go the claim's way, fails when most go against it, else a tie."""
    return True if wins > losses else (False if losses > wins else TIE)


def c_neso_where(F, band=EXACT, every=False):
    """4.4: NESO's reduction of RMS_xy larger at the highest speed than at the lowest (each path and strategy)
    and larger on the eight and the square than on the circle (each strategy, mean over speeds): as the
    sentence says it, in most of these comparisons (a majority of those decided); every=True: the stricter
    reading, in all of them."""
    T = cells_of(F, band)
    wins = ties = n = 0
    gain = {}
    for p in T.paths:
        for c in STRATEGIES:
            gain[p, c] = [1 - T("RMS_xy", p, c, v, True) / T("RMS_xy", p, c, v, False) for v in T.speeds[p]]
            cm = cmp(gain[p, c][-1], gain[p, c][0])
            n, wins, ties = n + 1, wins + (cm > 0), ties + (cm == 0)
    for c in STRATEGIES:
        circ = mean(gain["circle", c])
        for p in ("eight", "square"):
            cm = cmp(mean(gain[p, c]), circ)
            n, wins, ties = n + 1, wins + (cm > 0), ties + (cm == 0)
    shown = ", ".join(f"{c} " + "/".join(f"{100 * x.x:.2g}" for x in gain["square", c]) for c in STRATEGIES)
    verdict = _verdict(wins, ties, n - wins - ties) if every else _majority(wins, ties, n - wins - ties)
    text = (
        f"{_counts(wins, ties, n)} comparisons as claimed; NESO's RMS_xy reduction [%] on the square by speed: {shown}"
    )
    return verdict, Evidence(text, wins, ties, n)


def c_neso_where_all(F, band=EXACT):
    return c_neso_where(F, band, every=True)


def c_neso_estimates(F, band=EXACT):
    """Section 3.2.1 in closed loop: inside the disturbance window NESO's x3^ follows F_m within NESO_TOL
    (relative RMS, the worse channel) in every run."""
    T = cells_of(F, band)
    e = {(p, s, v, ne): T("neso_err", p, s, v, ne).x for p, v, ne in T.cells() for s in STRATEGIES}
    known = {k: x for k, x in e.items() if not math.isnan(x)}
    if not known:
        return None, "no disturbance inside the window"
    ok = sum(x < NESO_TOL for x in known.values())
    (p, s, v, ne), worst = max(known.items(), key=lambda kv: kv[1])
    return ok == len(known), Evidence(
        f"relative RMS error of x3^ below {NESO_TOL:g} in {ok}/{len(known)} runs; "
        f"median {statistics.median(known.values()):.3g}, worst {worst:.3g} "
        f"({p} {s} {v} m/s, NESO {'on' if ne else 'off'})",
        ok,
        0,
        len(known),
    )
