"""The tie band: the numerical error each compared value carries.  Two values are a tie when they differ
by no more than the sum of their errors; a claim decided only by ties is a "tie".  Our runs' band is
measured (the step error from the convergence study, the seed spread from the Monte Carlo study); the
paper's tables carry half a unit of their coarsest printed digit."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from ..paper import STRATEGIES

TIE = "tie"  # a claim whose deciding comparisons are all inside the tie band (neither holds nor fails)


@dataclass(frozen=True)
class Band:
    """The numerical error of each compared value: two values are a tie when they differ by no more than
    the sum of their errors.  An RMS value x has error ``rel |x| + abs_``; a settling time ``dt``.

    Our runs: ``rel`` = the step error at the default step (Richardson: 16/15 of the largest relative
    change when h is halved, results/convergence.csv) plus twice the largest relative seed spread of the
    Monte Carlo study; ``dt`` = one record_dt.  The paper's tables: ``abs_`` = half a unit of the coarsest
    printed digit (some cells have 4 decimals)."""

    rel: float = 0.0
    abs_: float = 0.0
    dt: float = 0.0  # [s]
    source: str = "exact comparison"

    def err(self, x: float) -> float:
        return self.rel * abs(x) + self.abs_

    def cmp(self, a: float, b: float, ea: float | None = None, eb: float | None = None) -> int:
        """-1 if a < b beyond the band, +1 if a > b beyond it, 0 for a tie (ea, eb: errors if not err())."""
        if a == b:  # also inf == inf: two runs that never settle
            return 0
        tol = (self.err(a) if ea is None else ea) + (self.err(b) if eb is None else eb)
        return 0 if abs(a - b) <= tol else (-1 if a < b else 1)

    def cmp_time(self, a: float, b: float) -> int:
        return self.cmp(a, b, self.dt, self.dt)

    def ratio(self, num: float, den: float) -> tuple[float, float]:
        """num / den and its error."""
        r = num / den
        return r, abs(r) * (self.err(num) / abs(num) + self.err(den) / abs(den))

    def describe(self) -> str:
        parts = [f"+-{100 * self.rel:.2g} % per RMS value"] if self.rel else []
        parts += [f"+-{self.abs_:g} per value"] if self.abs_ else []
        parts += [f"+-{self.dt:g} s per settling time"] if self.dt else []
        return (", ".join(parts) or "none") + f" ({self.source})"


EXACT = Band()
PAPER_BAND = Band(abs_=5e-5, source="half a unit of the paper's coarsest printed digit, 1e-4")


CONVERGENCE_CSV = "results/convergence.csv"
MONTECARLO_CSV = "results/ablations/montecarlo.csv"


def default_band(dt: float, step: float | None = None) -> Band:
    """The band of REPORT.md's ledgers for runs recorded every ``dt`` [s] at integration step ``step``
    (None: the default step, which the convergence study marks): from CONVERGENCE_CSV and MONTECARLO_CSV
    (make builds both first)."""
    conv = pd.read_csv(CONVERGENCE_CSV)
    if step is None:
        (step,) = conv.loc[conv.default, "step"].unique()
    return measured_band(conv, pd.read_csv(MONTECARLO_CSV), float(step), dt)


def measured_band(convergence: pd.DataFrame, montecarlo: pd.DataFrame | None, step: float, dt: float) -> Band:
    """Band from the step-convergence study (rows at the default ``step``) and the Monte Carlo study."""
    at = convergence[convergence.step == step]
    step_err = 16 / 15 * float(at[["rel_change_RMS_xy", "rel_change_RMS_theta"]].max().max())
    source = f"step error {100 * step_err:.2g} % at h = {step:g} s"
    seed = 0.0
    if montecarlo is not None and len(montecarlo):
        ok = montecarlo[(montecarlo.status == "ok") & montecarlo.strategy.isin(STRATEGIES)]  # the paper's cells
        g = ok.groupby(["trajectory", "strategy", "speed", "neso_on"])[["RMS_xy", "RMS_theta"]]
        seed = 2 * float((g.std() / g.mean()).max().max())
        source += f" + seed spread {100 * seed:.2g} % (2 sd over {ok.seed.nunique()} seeds)"
    return Band(rel=step_err + seed, dt=dt, source=source)


def _verdict(wins: int, ties: int, losses: int):
    """holds (every comparison decided for the claim), fails (one decided against it), else a tie."""
    return False if losses else (True if not ties else TIE)


def _counts(wins: int, ties: int, n: int) -> str:
    return f"{wins}/{n}" + (f" ({ties} tied)" if ties else "")
