"""replication.compare finds any byte of difference between two result trees, and none between copies."""

from __future__ import annotations

import shutil

import numpy as np

from replication.engine.result import SimResult
from replication.reporting.compare import compare
from replication.running.simulate import run


def test_compare_detects_a_changed_bit(compose_cfg, tmp_path):
    res = run(compose_cfg("sim.laps=0.02"))
    res.save(tmp_path / "a" / "cell" / "result.npz")
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    assert compare(tmp_path / "a", tmp_path / "b")[:2] == (1, 0)
    res.signals["e_x"] = np.nextafter(res.signals["e_x"], np.inf)  # one ulp everywhere
    res.save(tmp_path / "b" / "cell" / "result.npz")
    assert compare(tmp_path / "a", tmp_path / "b")[1] == 1
    back = SimResult.load(tmp_path / "a" / "cell" / "result.npz")
    back.metrics["RMS_xy"] *= 1 + 1e-9
    back.save(tmp_path / "b" / "cell" / "result.npz")
    n, bad, worst, config = compare(tmp_path / "a", tmp_path / "b")
    assert bad == 1 and 0.5e-9 < worst < 2e-9 and not config
    # a changed config is listed by key, apart from the signals
    back.metrics["RMS_xy"] /= 1 + 1e-9
    back.config["sim"]["step"] = 5e-4
    back.config["new_key"] = 1
    back.save(tmp_path / "b" / "cell" / "result.npz")
    n, bad, worst, config = compare(tmp_path / "a", tmp_path / "b")
    assert bad == 0 and set(config) == {"~ sim.step", "- new_key"}, config
