"""The tie band: the numerical error each compared value carries, measured on the run it belongs to.

A compared value is a ``Measured``: the value x of the table's run (seed 0, step h) with

    step    |x(h) - x(h/8)|, its difference from a converged reference step on the same run (errors.py)
    floor   its resolution: one record interval for a settling time, half the paper's last printed digit
    seeds   x on each of the band's seeds (SEEDS; NaN where that seed was not run, inf where it diverged or
            never settles), the same seeds for every cell, so that two cells' values are differenced seed by seed
    spread  for a value whose seeds were not run (a combination of readings, a derived value whose parts lack
            them): a bound on its standard deviation over seeds

Two values a, b are compared through their difference d = a - b: it is a tie when

    |d| <= d.step + d.floor + K_SD sd_s(d)

where d.step and d.floor add the two values' errors and sd_s(d) is the standard deviation over the seeds of
the paired differences a_s - b_s (strategies share the seed; with K_SD = 2).  Where the pairs are not there it
is bounded by sd(a) + sd(b), never smaller.  A comparison is judged with the two cells' own errors and nothing
else, so a reading that changes one strategy's runs leaves every comparison between the other two as it was.
Derived values (ratios, differences, means) carry their errors to first order in step and floor and exactly
(seed by seed) in the spread.

``Band`` is a uniform error added to every value of a table that has no measured errors: the paper's tables
(half a unit of the coarsest printed digit) and the test tables.  A claim decided only by ties is a "tie".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd

TIE = "tie"  # a claim whose deciding comparisons are all inside the tie band (neither holds nor fails)
K_SD = 2.0  # a difference counts beyond the seed spread when it exceeds this many standard deviations
SEEDS = (0, 1, 2, 3, 4, 5, 6, 7)  # the band's seeds (seed 0: the table's run)
ALTERNATIVE_SEEDS = 4  # an alternative reading's cells: seeds 0-3 of SEEDS (the table cells: all of them)
REFINEMENT = 8  # the reference step is h / REFINEMENT
NAN = math.nan
TIMES = ("t_pos", "t_vel", "t_recover")  # the settling times: read off the record, so they carry its interval
KEY = ["trajectory", "strategy", "speed", "neso"]
SEED_COLS = [f"s{s}" for s in SEEDS]
BAND_CSV = "results/band.csv"  # the 54 table cells' errors (errors.py)
ALTERNATIVES_CSV = "results/band_alternatives.csv"  # the cells each alternative reading changes, alone
# {(path, strategy, speed, neso): {feature: (step, floor, seeds or None, spread)}}: claim_functions.Cells
Errors = dict


def _sd(xs) -> float:
    """Standard deviation (ddof 1) of the finite values of xs; NaN for fewer than two."""
    v = [x for x in xs if math.isfinite(x)]
    if len(v) < 2:
        return NAN
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def seed_sd(seeds, x: float = 0.0) -> float:
    """The standard deviation over the seeds run (NaN: not run); infinite where a finite value x has a seed on
    which it is infinite (never settles, or diverged): no bound; 0 with fewer than two seeds."""
    if seeds is None:
        return 0.0
    if math.isfinite(x) and any(math.isinf(s) for s in seeds):
        return math.inf
    s = _sd(seeds)
    return 0.0 if math.isnan(s) else s


@dataclass(frozen=True, slots=True)
class Measured:
    """A compared value and its numerical error (module docstring): the value [its feature's unit], its step
    error, its resolution, its values over SEEDS (or None) and, without them, a bound on its seed sd."""

    x: float
    step: float = 0.0
    floor: float = 0.0
    seeds: tuple[float, ...] | None = None
    spread: float = 0.0

    def __float__(self) -> float:
        return self.x

    def __format__(self, spec: str) -> str:
        return format(self.x, spec)

    def sd(self) -> float:
        """Its standard deviation over seeds: measured where its seeds are, else the bound ``spread``."""
        return self.spread if self.seeds is None else seed_sd(self.seeds, self.x)

    def _pair(self, other: Measured, f, dfa, dfb) -> Measured:
        """f(self, other) with the errors: step and floor to first order (partial derivatives dfa, dfb at the
        values), the seed values seed by seed where both have them, else the sd bound."""
        x = f(self.x, other.x)
        ga, gb = abs(dfa(self.x, other.x)), abs(dfb(self.x, other.x))
        step = _lin(ga, self.step, gb, other.step)
        floor = _lin(ga, self.floor, gb, other.floor)
        if self.seeds is not None and other.seeds is not None:
            seeds = tuple(0.0 if a == b and f is _sub else f(a, b) for a, b in zip(self.seeds, other.seeds))
            return Measured(x, step, floor, seeds)
        return Measured(x, step, floor, None, _lin(ga, self.sd(), gb, other.sd()))

    def __sub__(self, other) -> Measured:
        return self._pair(measured(other), _sub, lambda a, b: 1.0, lambda a, b: -1.0)

    def __rsub__(self, other) -> Measured:
        return measured(other) - self

    def __add__(self, other) -> Measured:
        return self._pair(measured(other), lambda a, b: a + b, lambda a, b: 1.0, lambda a, b: 1.0)

    __radd__ = __add__

    def __truediv__(self, other) -> Measured:
        return self._pair(measured(other), _div, lambda a, b: 1 / b if b else NAN, lambda a, b: -a / b**2 if b else NAN)

    def __mul__(self, k: float) -> Measured:
        """Scaled by an exact number."""
        seeds = None if self.seeds is None else tuple(k * s for s in self.seeds)
        return Measured(k * self.x, abs(k) * self.step, abs(k) * self.floor, seeds, abs(k) * self.spread)

    __rmul__ = __mul__


def _sub(a, b):
    return a - b


def _div(a, b):
    return a / b if b else (NAN if a == 0 else math.copysign(math.inf, a))


def _lin(ga, ea, gb, eb) -> float:
    """ga ea + gb eb, with 0 x anything = 0 (an exact part adds nothing, even where the other is infinite)."""
    return (ga * ea if ea else 0.0) + (gb * eb if eb else 0.0)


def measured(x) -> Measured:
    return x if isinstance(x, Measured) else Measured(float(x))


def mean(values) -> Measured:
    """The mean of measured values, with its errors (the step and floor the mean of theirs)."""
    vs = [measured(v) for v in values]
    out = vs[0]
    for v in vs[1:]:
        out = out + v
    return out * (1 / len(vs))


def cmp(a, b) -> int:
    """-1 if a < b beyond the band, +1 if a > b beyond it, 0 for a tie (module docstring)."""
    a, b = measured(a), measured(b)
    if a.x == b.x:  # also inf == inf: two runs that never settle
        return 0
    d = a - b
    if math.isnan(d.x):
        return 0
    sign = -1 if d.x < 0 else 1
    if d.seeds is not None and any(math.isinf(s) and s * sign < 0 for s in d.seeds):
        return 0  # on some seed the difference is infinite the other way (one never settles): no decision
    finite = None if d.seeds is None else tuple(s for s in d.seeds if math.isfinite(s))
    sd = d.spread if finite is None else (0.0 if math.isnan(s := _sd(finite)) else s)
    tol = d.step + d.floor + K_SD * sd
    if math.isinf(d.x):
        return sign if not math.isinf(tol) else 0
    return 0 if abs(d.x) <= tol else sign


@dataclass(frozen=True)
class Band:
    """A uniform error for a table without measured errors: a value x carries ``rel |x| + abs_``, a settling
    time ``dt`` [s] (as its floor)."""

    rel: float = 0.0
    abs_: float = 0.0
    dt: float = 0.0  # [s]
    source: str = "exact comparison"

    def value(self, x: float, time: bool = False) -> Measured:
        """x as a Measured carrying this band's error (a settling time: ``dt`` only)."""
        return Measured(x, floor=self.dt if time else self.rel * abs(x) + self.abs_)

    def describe(self) -> str:
        parts = [f"+-{100 * self.rel:.2g} % per value"] if self.rel else []
        parts += [f"+-{self.abs_:g} per value"] if self.abs_ else []
        parts += [f"+-{self.dt:g} s per settling time"] if self.dt else []
        return (", ".join(parts) or "none") + f" ({self.source})"


EXACT = Band()
PAPER_BAND = Band(abs_=5e-5, source="half a unit of the paper's coarsest printed digit, 1e-4")


def _verdict(wins: int, ties: int, losses: int):
    """holds (every comparison decided for the claim), fails (one decided against it), else a tie; None (not
    judged) when there is nothing to compare: a claim with no evidence does not hold vacuously."""
    if wins + ties + losses == 0:
        return None
    return False if losses else (True if not ties else TIE)


def _counts(wins: int, ties: int, n: int) -> str:
    return f"{wins}/{n}" + (f" ({ties} tied)" if ties else "")


class Evidence(str):
    """A claim's evidence: its text, with the counts its verdict rests on as fields (``wins`` comparisons
    that go the claim's way, ``ties``, ``n`` compared; None where a claim counts otherwise), so that what
    reads the ledger reads numbers, not the text."""

    def __new__(cls, text: str, wins: int | None = None, ties: int | None = None, n: int | None = None):
        e = super().__new__(cls, text)
        e.wins, e.ties, e.n = wins, ties, n
        return e


def errors_of(E: pd.DataFrame) -> Errors:
    """{cell: {feature: (step, floor, seeds, spread)}} for claim_functions.Cells from error rows (floor: one
    record interval for a settling time).  A seed that diverged is inf (errors.measure), so its cell's sd is
    unbounded (Measured.sd)."""
    out: Errors = {}
    cols = [c for c in SEED_COLS if c in E]
    for r in E.itertuples(index=False):
        key = (r.trajectory, r.strategy, float(r.speed), bool(r.neso))
        seeds = tuple(float(getattr(r, c)) for c in cols)
        floor = float(r.record_dt) if r.feature in TIMES else 0.0
        step = float(r.step_err) if not math.isnan(r.step_err) else math.inf
        out.setdefault(key, {})[r.feature] = (step, floor, seeds, 0.0)
    return out


def load_errors(path: str = BAND_CSV) -> pd.DataFrame:
    """The error rows of ``path``, or one line saying how to make them."""
    try:
        return pd.read_csv(path)
    except FileNotFoundError:
        raise SystemExit(f"error: {path} is missing: run `make {path}`") from None
