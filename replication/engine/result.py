"""The one result type: recorded signals, metrics, and the resolved config that produced them; and the
files of the table runner (one per cell of Tables 3-8), found by cell and checked on loading.

Saved as a single ``.npz`` (signals as arrays, metrics and config as JSON), written to a temporary name
and renamed, so an interrupted run never leaves a file that looks complete.  In the spirit of
python-control's ``TimeResponseData``: named signals with units (state.py), ``params`` (the validated
RunParams of the run) and ``to_pandas()``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from ..model.state import UNITS


@dataclass
class SimResult:
    signals: dict[str, np.ndarray]  # "t" [s] plus every state and output signal, sampled at record_dt
    metrics: dict[str, float]  # RMS_xy [m], RMS_theta [rad], T_sim [s], steps
    config: dict  # the resolved parameters (RunParams.as_dict())

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    @cached_property
    def params(self):
        """The run's validated RunParams, rebuilt from the stored config."""
        import importlib  # by name: readers of result files never load the parameter classes (and numba)

        return importlib.import_module(".params", __package__).RunParams.from_cfg(self.config)

    def to_pandas(self):
        """The signals as a DataFrame indexed by t [s]; ``df.attrs["units"]`` maps each column to its unit."""
        import pandas as pd

        df = pd.DataFrame(
            {k: v for k, v in self.signals.items() if k != "t"}, index=pd.Index(self.signals["t"], name="t")
        )
        df.attrs["units"] = {k: UNITS.get(k, "") for k in self.signals}
        df.attrs["metrics"] = dict(self.metrics)
        return df

    def save(self, path: str | os.PathLike) -> Path:
        """Write the .npz atomically (outputs.atomic_write)."""
        from ..outputs import atomic_write

        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez(
                    fh,
                    __metrics__=json.dumps(self.metrics, sort_keys=True),
                    __config__=json.dumps(self.config, sort_keys=True),
                    **self.signals,
                )

        return atomic_write(path, write)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "SimResult":
        with np.load(path, allow_pickle=False) as z:
            signals = {k: z[k] for k in z.files if not k.startswith("__")}
            return cls(signals, json.loads(str(z["__metrics__"])), json.loads(str(z["__config__"])))


# ------------------------------------------------------------------ the table runner's result files
def run_name(path: str, strategy: str, speed: float, neso: bool) -> str:
    """Folder name of a table-cell run; conf/config.yaml's ``run_name`` spells the same (a test checks)."""
    return f"{path}_{strategy}_v{speed}_neso{neso}"


def run_file(root: str | Path, path: str, strategy: str, speed: float, neso: bool) -> Path:
    return Path(root) / run_name(path, strategy, speed, neso) / "result.npz"


def load_cell(root: str | Path, path: str, strategy: str, speed: float, neso: bool):
    """The table runner's result of one cell, checked: written by replication.batch (no sweep overrides)
    for this very cell; anything else stops with a message naming the file."""
    f = run_file(root, path, strategy, speed, neso)
    if not f.exists():
        raise SystemExit(f"error: {f} is missing: run `make results` (or python -m replication batch)")
    res = SimResult.load(f)
    c = res.config
    got = (c["trajectory"]["name"], c["controller"]["name"], float(c["speed"]), bool(c["neso"]))
    if got != (path, strategy, float(speed), bool(neso)) or "overrides" in c:
        raise SystemExit(
            f"error: {f} is not the table runner's result for cell {(path, strategy, speed, neso)} "
            f"(it holds {got}{', written by a sweep' if 'overrides' in c else ''}): "
            "rerun `make results` after removing it"
        )
    return res
