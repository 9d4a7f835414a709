"""REPORT.md's section 4 (numerics and the tie band): the per-cell band of the table runs and of the
alternative readings' cells (results/band.csv, results/band_alternatives.csv, analysis/errors.py) and the step
convergence study, from result files only."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.band import ALTERNATIVES_CSV, BAND_CSV, K_SD, SEED_COLS
from ..paper import STRATEGIES, STRATEGY_LABEL

# the strategies as the report's prose names them (the proposed law is the paper's "This Paper")
SHORT = {s: ("proposed" if s == "proposed" else STRATEGY_LABEL[s].split(" (")[0]) for s in STRATEGIES}


def pct(x: float, digits: int = 2) -> str:
    """100 x in per cent with ``digits`` significant digits, never in exponent notation."""
    v = 100 * x
    return f"{v:.0f} %" if abs(v) >= 10**digits else f"{v:.{digits}g} %"


def _relative_errors(E: pd.DataFrame) -> pd.DataFrame:
    """Per row of error rows (errors.py) with a finite value: the relative step error and K_SD seed sd's over
    the seeds run (infinite where a seed never settles or diverged: no bound, as band.seed_sd has it)."""
    E = E[np.isfinite(E.value)]
    seeds = E[[c for c in SEED_COLS if c in E]]
    ref = E.value.abs().replace(0, np.nan)
    sd = seeds.where(np.isfinite(seeds)).std(axis=1, ddof=1).fillna(0.0)
    sd[np.isinf(seeds).any(axis=1)] = np.inf
    return E.assign(rel_step=E.step_err / ref, rel_seed=K_SD * sd / ref)


COMPARED = ("RMS_xy", "RMS_theta", "steady_xy", "steady_theta", "win_err", "win_theta", "pre_err")


def _pct(x: float) -> str:
    return "unbounded (a seed never settles)" if np.isinf(x) else pct(x)


def _cell_of(r) -> str:
    return f"{r.trajectory} {SHORT[r.strategy]} {r.speed:g} m/s NESO {'on' if r.neso else 'off'}"


def _band_table(E: pd.DataFrame, features=None) -> list[str]:
    """Per compared value (``features``, or all): the median and the largest over the cells of the relative
    step error against h/REFINEMENT and of K_SD seed sd's, and where the largest is."""
    seeds = int(E[[c for c in SEED_COLS if c in E]].notna().sum(axis=1).max())
    lines = [
        f"| compared value | cells | step error vs h/{int(E.refinement.iloc[0])}: median | largest (where) | "
        f"{K_SD:g} sd over {seeds} seeds: median | largest (where) |",
        "|---|---|---|---|---|---|",
    ]
    order = {f: i for i, f in enumerate(COMPARED)}
    for f, g in sorted(E.groupby("feature"), key=lambda fg: (order.get(fg[0], len(order)), fg[0])):
        g = g.dropna(subset=["rel_step"])
        if g.empty or (features is not None and f not in features):
            continue
        i, j = g.rel_step.idxmax(), g.rel_seed.idxmax()
        lines.append(
            f"| {f} | {len(g)} | {_pct(g.rel_step.median())} | {_pct(g.rel_step[i])} ({_cell_of(g.loc[i])}) | "
            f"{_pct(g.rel_seed.median())} | {_pct(g.rel_seed[j])} ({_cell_of(g.loc[j])}) |"
        )
    return lines


def bands_block() -> str:
    """Section 4: the whole-run RMS values' per-cell errors over the 54 table runs (results/band.csv; every
    compared value: bands_full_block), then the same for the cells of the alternative readings
    (results/band_alternatives.csv)."""
    lines = _band_table(_relative_errors(pd.read_csv(BAND_CSV)), COMPARED[:2])
    A = _relative_errors(pd.read_csv(ALTERNATIVES_CSV))
    rms = A[A.feature.isin(COMPARED[:2])]
    lines += [
        "",
        f"The cells of the {A.alternative.nunique()} alternative readings (each alone; {len(rms) // 2} runs): the "
        f"whole-run RMS values' step error median {_pct(rms.rel_step.median())}, largest "
        f"{_pct(rms.rel_step.max())}; {K_SD:g} sd over seeds median {_pct(rms.rel_seed.median())}, largest "
        f"{_pct(rms.rel_seed.max())}.",
    ]
    return "\n".join(lines) + "\n"


def bands_full_block() -> str:
    """Appendix: the per-cell errors of every value the ledger compares, over the 54 table runs."""
    return "\n".join(_band_table(_relative_errors(pd.read_csv(BAND_CSV)))) + "\n"


def convergence_block() -> str:
    df = pd.read_csv("results/convergence.csv")
    steps = sorted(df.step.unique(), reverse=True)
    lines = ["| h [s] | h/2 [s] | worst relative RMS change | run |", "|---|---|---|---|"]
    for a, b in zip(steps[:-1], steps[1:]):
        d = df[df.step == a].set_index("run")
        worst = d[["rel_change_RMS_xy", "rel_change_RMS_theta"]].max(axis=1)
        diverged = df[df.step.isin([a, b]) & df.diverged].run.tolist()
        if diverged:
            lines.append(f"| {a:g} | {b:g} | diverged | {', '.join(sorted(set(diverged)))} |")
        else:
            lines.append(f"| {a:g} | {b:g} | {100 * worst.max():.3f} % | {worst.idxmax()} |")
    return "\n".join(lines) + "\n"
