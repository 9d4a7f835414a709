"""The tie band: the numerical error each compared value carries.  Two values are a tie when they differ
by no more than the sum of their errors; a claim decided only by ties is a "tie".  Our runs' band is
measured per reading (errors.py: the step error against a converged reference step, the seed spread over
seeds), never derived from an assumed order; the paper's tables carry half a unit of their coarsest
printed digit."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import pandas as pd

TIE = "tie"  # a claim whose deciding comparisons are all inside the tie band (neither holds nor fails)


# The RMS values the claims compare, by family: each family's numerical error is measured on its own
# (errors.py), since an interval's RMS converges differently from the whole run's.
FAMILIES = {
    "RMS": ("RMS_xy", "RMS_theta"),
    "steady": ("steady_xy", "steady_theta"),
    "window": ("win_err", "win_theta", "pre_err"),
}
FAMILY_OF = {f: fam for fam, fs in FAMILIES.items() for f in fs}


@dataclass(frozen=True)
class Band:
    """The numerical error of each compared value: two values are a tie when they differ by no more than
    the sum of their errors.  An RMS value x has error ``rel |x| + abs_`` (``rel`` for the whole-run RMS;
    ``rel_of`` for the other families of FAMILIES); a settling time ``dt``.

    Our runs (errors.py, results/bands.csv): ``rel`` = the measured difference between the default step and
    a converged reference step (h/8), the largest over the 54 cells, plus twice the largest relative seed
    spread of the reading; ``dt`` = one record interval.  The paper's tables: ``abs_`` = half a unit of the
    coarsest printed digit (some cells have 4 decimals)."""

    rel: float = 0.0
    abs_: float = 0.0
    dt: float = 0.0  # [s]
    source: str = "exact comparison"
    rel_of: tuple[tuple[str, float], ...] = ()  # ((family, rel), ...) for the families other than "RMS"

    def of(self, feature: str) -> "Band":
        """The band for values of ``feature`` (its family's relative error)."""
        rel = dict(self.rel_of).get(FAMILY_OF.get(feature, "RMS"))
        return self if rel is None else replace(self, rel=rel, rel_of=())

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
        parts += [f"+-{100 * r:.2g} % per {fam} RMS" for fam, r in self.rel_of]
        parts += [f"+-{self.abs_:g} per value"] if self.abs_ else []
        parts += [f"+-{self.dt:g} s per settling time"] if self.dt else []
        return (", ".join(parts) or "none") + f" ({self.source})"


EXACT = Band()
PAPER_BAND = Band(abs_=5e-5, source="half a unit of the paper's coarsest printed digit, 1e-4")

BANDS_CSV = "results/bands.csv"


def band_from(step: dict, seed: dict, dt: float, source: str) -> Band:
    """A band from measured errors: ``step`` {family: {"step_err": ...}}, ``seed`` {family: (seed_err, seeds)};
    each family's error is the sum of the two."""
    total = {fam: step[fam]["step_err"] + seed[fam][0] for fam in FAMILIES}
    return Band(rel=total.pop("RMS"), dt=dt, source=source, rel_of=tuple(sorted(total.items())))


def reading_band(flips: list[str], dt: float, bands: pd.DataFrame) -> Band:
    """The band of a reading of the search that flips the factors ``flips``: in each family the largest of the
    defaults' and of each flipped factor's measured alone (errors.py; ``bands``: results/bands.csv)."""
    names = ["default", *(f"factor:{f}" for f in flips)]
    B = bands[bands.reading.isin(names)]
    worst = B.groupby("family")[["step_err", "seed_err"]].max()
    seeds = int(B.seeds.min())
    step = {fam: {"step_err": float(worst.loc[fam, "step_err"])} for fam in FAMILIES}
    seed = {fam: (float(worst.loc[fam, "seed_err"]), seeds) for fam in FAMILIES}
    return band_from(step, seed, dt, f"the largest of the bands of {', '.join(names)}")


def load_band(reading: str, dt: float, path: str = BANDS_CSV) -> Band:
    """The measured band of ``reading`` (a conf/reading option, ``factor:<name>`` or ``variant:<choice>``,
    errors.sample) for values recorded every ``dt`` [s] (errors.py)."""
    if not Path(path).is_file():
        raise SystemExit(f"error: {path} is missing: run `make {path}`")
    B = pd.read_csv(path)
    rows = B[B.reading == reading].set_index("family")
    if rows.empty:
        raise SystemExit(f"error: {path} has no band for reading '{reading}': run `make results/bands.csv`")
    r = rows.loc["RMS"]
    source = (
        f"step error {100 * r.step_err:.2g} % (h = {r.step:g} s against h/{r.refinement:g}, the largest over "
        f"{r.step_cells:g} cells) + seed spread {100 * r.seed_err:.2g} % (2 sd over {r.seeds:g} seeds)"
    )
    step = {fam: {"step_err": float(rows.loc[fam, "step_err"])} for fam in FAMILIES}
    seed = {fam: (float(rows.loc[fam, "seed_err"]), int(rows.loc[fam, "seeds"])) for fam in FAMILIES}
    return band_from(step, seed, dt, source)


def _verdict(wins: int, ties: int, losses: int):
    """holds (every comparison decided for the claim), fails (one decided against it), else a tie; None (not
    judged) when there is nothing to compare: a claim with no evidence does not hold vacuously."""
    if wins + ties + losses == 0:
        return None
    return False if losses else (True if not ties else TIE)


def _counts(wins: int, ties: int, n: int) -> str:
    return f"{wins}/{n}" + (f" ({ties} tied)" if ties else "")
