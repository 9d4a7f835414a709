"""The one result type: recorded signals, metrics, and the resolved config that produced them.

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

from .state import UNITS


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
        from .params import RunParams

        return RunParams.from_cfg(self.config)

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
        from .outputs import atomic_write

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
