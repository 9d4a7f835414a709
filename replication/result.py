"""The one result type: recorded signals, metrics, and the resolved config that produced them.

Saved as a single ``.npz`` (signals as arrays, metrics and config as JSON), written to a temporary name
and renamed, so an interrupted run never leaves a file that looks complete.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class SimResult:
    signals: dict[str, np.ndarray]   # "t" [s] plus every state and output signal, sampled at record_dt
    metrics: dict[str, float]        # RMS_xy [m], RMS_theta [rad], T_sim [s], steps
    config: dict                     # the resolved parameters (RunParams.as_dict())

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def save(self, path: str | os.PathLike) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as fh:
            np.savez(fh, __metrics__=json.dumps(self.metrics, sort_keys=True),
                     __config__=json.dumps(self.config, sort_keys=True), **self.signals)
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> "SimResult":
        with np.load(path, allow_pickle=False) as z:
            signals = {k: z[k] for k in z.files if not k.startswith("__")}
            return cls(signals, json.loads(str(z["__metrics__"])), json.loads(str(z["__config__"])))
