"""``make clean`` keeps the files git tracks (it deleted 100 of them: REPORT.md, the figures, tables, the result
tables and conf/reading/best_fit.yaml) and the compiled kernels, but not the stamp that says they were compiled
(so the committed band is measured again), and says how to restore the committed versions; a missing best_fit.yaml says
how to get it back (``reading=best_fit`` failed without a word on it)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _git(tmp: Path, *args: str) -> str:
    cmd = ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args]
    return subprocess.run(cmd, cwd=tmp, check=True, capture_output=True, text=True).stdout


@pytest.mark.skipif(shutil.which("git") is None or shutil.which("make") is None, reason="needs git and make")
def test_make_clean_keeps_the_tracked_outputs_and_removes_the_rest(tmp_path):
    for f in ("Makefile", "targets.mk", ".gitignore"):
        shutil.copy2(ROOT / f, tmp_path / f)
    tracked = ["figures/fig04.png", "figures/ablations/eps.png", "tables/table3.csv", "REPORT.md"]
    tracked += ["conf/reading/best_fit.yaml", "results/band.csv"]
    untracked = ["figures/mine.png", "tables/digital_1khz/table3.csv", "results/runs/cell/result.npz"]
    untracked += [".build/stages.tsv", ".numba_cache/0123/.warm"]
    kept = [".numba_cache/0123/x.nbi", "results/store/0123/run.json"]
    for f in tracked + untracked + kept:
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / f).write_text(f)
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", "Makefile", "targets.mk", ".gitignore", *tracked)
    _git(tmp_path, "commit", "-qm", "outputs")
    (tmp_path / "REPORT.md").write_text("rebuilt")  # a build changed a tracked output: kept as it is
    env = {k: v for k, v in os.environ.items() if k != "REPLICATION_CACHE_DIR"}  # the copy's own .numba_cache
    done = subprocess.run(["make", "clean"], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert all((tmp_path / f).exists() for f in tracked + kept), [f for f in tracked if not (tmp_path / f).exists()]
    assert not any((tmp_path / f).exists() for f in untracked), [f for f in untracked if (tmp_path / f).exists()]
    assert (tmp_path / "REPORT.md").read_text() == "rebuilt"
    assert "git checkout -- figures tables results REPORT.md conf/reading/best_fit.yaml" in done.stdout, done.stdout
    assert _git(tmp_path, "status", "--short").split() == ["M", "REPORT.md"]


def test_a_missing_generated_reading_says_how_to_get_it_back():
    """Hydra's words for a missing option, with the reading search's output named (the Makefile's
    GENERATED_CONF)."""
    from replication.running.compose import compose_all
    from replication.running.errors import CONFIG_ERRORS, GENERATED, one_line

    with pytest.raises(CONFIG_ERRORS) as composed:
        compose_all([["reading=no_such_reading"]])
    exc = composed.value
    exc.args = (str(exc).replace("no_such_reading", "best_fit"),)
    text = one_line(exc)
    assert "make readings" in text and "git checkout -- conf/reading/best_fit.yaml" in text, text
    makefile = (ROOT / "Makefile").read_text()
    assert all(f"GENERATED_CONF := {file}" in makefile for _, file in GENERATED.values())
