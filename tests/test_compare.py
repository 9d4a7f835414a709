"""replication.compare finds any byte of difference between two result trees, and none between copies; it
compares the union of the jobs of both trees (a result or a failure per job folder), and refuses what is
not two trees of jobs."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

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


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """A tree of two jobs: one result, one failure."""
    from replication.running.compose import compose_all

    root = tmp_path_factory.mktemp("tree") / "a"
    run(compose_all([["sim.laps=0.01"]])[0]).save(root / "cell" / "result.npz")
    (root / "bad").mkdir()
    (root / "bad" / "failed.json").write_text(json.dumps({"error": "SimulationDiverged", "reason": "at t = 1 s"}))
    return root


def _main(capsys, *args) -> tuple[int, str, str]:
    from replication.reporting.compare import main

    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_compare_refuses_what_is_not_two_trees_of_jobs(tree, tmp_path, capsys):
    """A missing folder, a file, or two trees without a single job: exit 2 and one line (it said "0
    differences" and exited 0)."""
    empty = tmp_path / "empty"
    empty.mkdir()
    for args, said in (
        ((tmp_path / "does-not-exist", tree), "does not exist"),
        ((tree / "cell" / "result.npz", tree / "cell" / "result.npz"), "is not a folder"),
        ((empty, empty), "neither"),
    ):
        code, out, err = _main(capsys, *args)
        assert code == 2 and len(err.strip().splitlines()) == 1 and said in err, (args, code, err)


def test_compare_compares_the_union_of_both_trees(tree, tmp_path, capsys):
    """An empty first tree, a job only in the second, a result that became a failure, a failure for another
    reason: each is a difference (exit 1), named; identical trees exit 0."""
    b = tmp_path / "b"
    shutil.copytree(tree, b)
    assert _main(capsys, tree, b)[0] == 0
    empty = tmp_path / "empty"
    empty.mkdir()
    code, out, _ = _main(capsys, empty, b)
    assert code == 1 and "cell: only in" in out and "2 jobs compared" in out, out
    shutil.copytree(b / "cell", b / "extra")
    code, out, _ = _main(capsys, tree, b)
    assert code == 1 and f"extra: only in {b}" in out, out
    shutil.rmtree(b / "extra")
    (b / "cell" / "result.npz").unlink()
    (b / "cell" / "failed.json").write_text(json.dumps({"error": "SimulationDiverged", "reason": "at t = 2 s"}))
    code, out, _ = _main(capsys, tree, b)
    assert code == 1 and "cell: result.npz in" in out and "failed.json in" in out, out
    shutil.rmtree(b / "cell")
    shutil.copytree(tree / "cell", b / "cell")
    (b / "bad" / "failed.json").write_text(json.dumps({"error": "ConfigError", "reason": "bad key"}))
    code, out, _ = _main(capsys, tree, b)
    assert code == 1 and "bad: failed for different reasons" in out, out


def test_the_provenance_is_printed_but_is_no_difference(tree, tmp_path, capsys):
    """A refactor changes the source hash: compare says so and still finds the signals identical."""
    from replication.engine.result import provenance

    res = SimResult.load(tree / "cell" / "result.npz")
    assert res.provenance == provenance() and set(res.provenance) == {"source", "python", "numpy", "numba"}
    b = tmp_path / "b"
    shutil.copytree(tree, b)
    with np.load(b / "cell" / "result.npz") as z:
        entries = {k: z[k] for k in z.files}
    entries["__provenance__"] = np.array(json.dumps({**res.provenance, "source": "0123456789abcdef"}))
    np.savez(b / "cell" / "result.npz", **entries)
    code, out, _ = _main(capsys, tree, b)
    assert code == 0 and "provenance source:" in out and "0123456789abcdef" in out, out
