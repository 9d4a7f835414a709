"""What Figures 4-18 and their captions share: the result files of one path (the table runs, and the same
runs recorded at 1 kHz), the disturbance window, the panel letters, the shading of the window, the min-max
envelope the time series are drawn as, and the captions' ways of writing a range of values."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..engine.result import SimResult, load_cell
from ..model.metrics import disturbance_window
from ..paper import STRATEGIES, speeds
from ..style import WINDOW

PANEL = "abcdefghijkl"
RESULTS = "results/runs"
HIRATE = "results/hirate_1khz/runs"  # the table runs recorded every 1 ms (make: the figures block)
HIRATE_HALF = "results/hirate_halfstep/runs"  # the same runs at half the step, recorded every 1 ms


class Runs:
    """Lazy loader of the table runner's result files of one path under ``root``."""

    def __init__(self, root: str | Path, traj: str):
        self.root, self.traj, self._cache = Path(root), traj, {}

    def __call__(self, ctrl: str, speed: float, neso: bool) -> SimResult:
        key = (ctrl, speed, neso)
        if key not in self._cache:
            self._cache[key] = load_cell(self.root, self.traj, ctrl, speed, neso)
        return self._cache[key]

    def speeds(self) -> tuple[float, ...]:
        return speeds(self.traj)

    def _pairs(self, other: Runs):
        """(cell, self's run, other's run) for every table cell of the path."""
        for c in STRATEGIES:
            for v in self.speeds():
                for neso in (False, True):
                    yield (self.traj, c, v, neso), self(c, v, neso), other(c, v, neso)

    def same_runs_as(self, other: Runs) -> Runs:
        """self, once every run of it is checked to be ``other``'s run recorded at another rate: same
        metrics (computed at every step, whatever the record) and same config but for the record interval."""
        for cell, a, b in self._pairs(other):
            # the record interval, and the override that set it (the runner records its overrides)
            if a.metrics != b.metrics or _config_but(a, ("record_dt",)) != _config_but(b, ("record_dt",)):
                raise SystemExit(
                    f"error: {self.root} holds another run than {other.root} for {cell}: rerun `make figures`"
                )
        return self

    def same_runs_at_another_step(self, other: Runs) -> Runs:
        """self, once every run of it is checked to be ``other``'s run at another integration step: the same
        config but for the step, the record interval, the duration rounded to the step and the overrides
        that set them."""
        but = ("step", "record_dt"), ("duration",)
        for cell, a, b in self._pairs(other):
            if _config_but(a, *but) != _config_but(b, *but) or a.config["sim"]["step"] == b.config["sim"]["step"]:
                raise SystemExit(
                    f"error: {self.root} does not hold {other.root}'s run at another step for {cell}: "
                    "rerun `make figures`"
                )
        return self


def _config_but(r: SimResult, sim: tuple = (), derived: tuple = ()) -> dict:
    """r's config without the table entry (the runner's overrides) and with the named keys of its sim and
    derived blocks blanked: what two runs of one cell share when they differ only there."""
    c = {k: v for k, v in r.config.items() if k != "table"}
    out = {**c, "sim": {**c["sim"], **dict.fromkeys(sim)}}
    if derived:
        out["derived"] = {**c.get("derived", {}), **dict.fromkeys(derived)}
    return out


def window(r: SimResult) -> tuple[float, float] | None:
    """The disturbance window [t1, t2) of a run [s] (None if the disturbance is off), as the run used it
    (model.metrics.disturbance_window: fractions of the run or seconds)."""
    t1, t2 = disturbance_window(r.config["disturbance"], float(r["t"][-1]))
    return (t1, t2) if t2 > t1 else None


def window_fractions(r: SimResult) -> tuple[float, float] | None:
    """The disturbance window as fractions (t1, t2) of the run."""
    w, T = window(r), float(r["t"][-1])
    return (w[0] / T, w[1] / T) if w else None


def shade(ax, r: SimResult, label: bool = False) -> None:
    w = window(r)
    if w:
        ax.axvspan(*w, **WINDOW, label="disturbance window" if label else None)


def neso_text(neso: bool) -> str:
    return "with NESO" if neso else "without NESO"


BIN = 10  # samples of the 1 kHz record per min-max bin of the drawn traces (10 ms)


def envelope(t, u, k: int = BIN):
    """(t, u) reduced to the min and the max of every k samples, in time order within each bin."""
    n = t.size // k * k
    tb, ub = t[:n].reshape(-1, k), u[:n].reshape(-1, k)
    lo, hi = ub.argmin(axis=1), ub.argmax(axis=1)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    rows = np.arange(tb.shape[0])
    ts = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    us = np.column_stack([ub[rows, first], ub[rows, second]]).ravel()
    return np.append(ts, t[n:]), np.append(us, u[n:])


def span(values, fmt: str = ".2g", unit: str = "") -> str:
    """'a' or 'a-b' (the range of values) with an optional unit."""
    lo, hi = min(values), max(values)
    text = f"{lo:{fmt}}" if f"{lo:{fmt}}" == f"{hi:{fmt}}" else f"{lo:{fmt}}-{hi:{fmt}}"
    return f"{text} {unit}".rstrip()


def by_speed(runs: Runs, values: dict, fmt: str, unit: str = "") -> str:
    """'a / b / c unit' over the path's speeds, in the panels' order."""
    return "/".join(f"{values[v]:{fmt}}" for v in runs.speeds()) + (f" {unit}" if unit else "")


def record_rate(runs: Runs) -> float:
    """[Hz] how often ``runs`` were recorded (one run's record_dt: the folder's runs share it)."""
    return 1 / float(runs(STRATEGIES[0], runs.speeds()[0], False).config["sim"]["record_dt"])


def hirate_text(table: Runs, how: str) -> str:
    """How a figure drawn from the 1 kHz record says so: ``how`` it is drawn and why not the tables'
    record (its rate from ``table``'s runs)."""
    return (
        f"drawn from the table runs' 1 kHz record (same runs, same metrics as Tables 3-8; their "
        f"{record_rate(table):g} Hz record "
        f"aliases the proposed law's limit cycle), {how}"
    )
