"""A feature table for lookups: each value of a run's feature (features.py; our runs, or the paper's Tables
3-8 with RMS only) as a band.Measured carrying its errors (our runs' measured per cell, errors.py; a uniform
band.Band for the paper's tables and test tables).  Dictionary lookups: the reading search judges every claim
on thousands of tables."""

from __future__ import annotations

import math

import pandas as pd

from ..paper import PATHS, STRATEGIES
from .band import EXACT, TIMES, Band, Errors, Measured


class Cells:
    """A feature table for lookups: ``T(feature, path, strategy, speed, neso)`` is a band.Measured (NaN for a
    missing cell; a missing feature raises KeyError, which claims.judge reports as "not in the tables").  Its
    errors: ``errors`` measured per cell (errors.py) where given, else the uniform ``band``."""

    def __init__(self, F: pd.DataFrame, band: Band = EXACT, errors: Errors | None = None):
        rows = {(r["trajectory"], r["strategy"], float(r["speed"]), bool(r["neso"])): r for r in F.to_dict("records")}
        self._index(rows, set(F.columns), band, errors)

    @classmethod
    def of(cls, items, band: Band = EXACT, errors: Errors | None = None) -> "Cells":
        """From ((path, strategy, speed, neso), features) pairs without a DataFrame (the reading search)."""
        T = cls.__new__(cls)
        rows = {(p, s, float(v), bool(n)): f for (p, s, v, n), f in items}
        T._index(rows, set().union(*(f.keys() for f in rows.values())), band, errors)
        return T

    def _index(self, rows: dict, columns: set, band: Band, errors: Errors | None) -> None:
        self.rows, self.columns, self.band, self.errors = rows, columns, band, errors
        keys = rows.keys()
        self.paths = [p for p in PATHS if any(k[0] == p for k in keys)]
        self.speeds = {p: sorted({k[2] for k in keys if k[0] == p}) for p in self.paths}
        self.neso = sorted({k[3] for k in keys})

    def __call__(self, feature: str, path: str, strategy: str, speed: float, neso: bool) -> Measured:
        if feature not in self.columns:
            raise KeyError(feature)
        key = (path, strategy, speed, neso)
        r = self.rows.get(key)
        x = math.nan if r is None else float(r.get(feature, math.nan))
        if self.errors is None or r is None or math.isnan(x):
            return self.band.value(x, feature in TIMES)
        try:
            step, floor, seeds, spread = self.errors[key][feature]
        except KeyError:
            raise ValueError(
                f"no measured error for {feature} of {key}: rerun the band (make results/band.csv)"
            ) from None
        return Measured(x, step, floor, seeds, spread)

    def cells(self, neso=None, paths=None):
        """(path, speed, neso) of every cell, NESO off and on (or only ``neso``), on ``paths`` (or all)."""
        for p in paths or self.paths:
            for v in self.speeds.get(p, []):
                for n in self.neso if neso is None else [neso]:
                    yield p, v, n

    def best_other(self, feature, p, v, n, strategy="proposed", pick=min) -> Measured:
        """The lowest (or with pick=max the highest) value of the other strategies in a cell (NaN if none)."""
        vals = [x for s in STRATEGIES if s != strategy and not math.isnan((x := self(feature, p, s, v, n)).x)]
        return pick(vals, key=float) if vals else Measured(math.nan)


def cells_of(F, band: Band = EXACT) -> Cells:
    return F if isinstance(F, Cells) else Cells(F, band)
