"""Importing the package changes nothing in the process (no environment variable, no numba setting, no
other library's cache folder), while its own compiled functions still cache in the folder of this exact
source tree (replication/jit.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SCRIPT = """
import json, os, sys
import numba
before_env = dict(os.environ)
before_cfg = (numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES)
import replication, replication.engine.simulation, replication.running.compose  # the kernels are decorated
from replication.jit import cache_folder
from replication.model.nonlinearities import sig
sys.path.insert(0, sys.argv[1])
import other_library  # another library's cached function, defined after the package's
sig(0.5, 0.5), other_library.twice(2.0)  # compiled, and cached
after_cfg = (numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES)
print(json.dumps({"env": [k for k in set(before_env) | set(os.environ) if before_env.get(k) != os.environ.get(k)],
                  "cfg": [before_cfg, after_cfg], "ours": str(cache_folder())}))
"""


def test_importing_the_package_changes_nothing_and_its_kernels_cache_in_their_own_folder(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "other_library.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef twice(x):\n    return 2 * x\n"
    )
    theirs, ours_root = tmp_path / "their_cache", tmp_path / "our_cache"
    env = {
        k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
    }
    env.update(NUMBA_CACHE_DIR=str(theirs), REPLICATION_CACHE_DIR=str(ours_root))
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(tmp_path / "lib")], env=env, cwd=ROOT, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["env"] == [], f"importing the package changed the environment: {got['env']}"
    assert got["cfg"][0] == got["cfg"][1] == [str(theirs), ""], got["cfg"]
    ours = Path(got["ours"])
    assert ours.parent == ours_root
    assert list(theirs.rglob("other_library.twice-*.nbi")), "the other library's function did not cache in its folder"
    assert not list(ours_root.rglob("other_library.*")), "the other library's function cached in the package's folder"
    assert list(ours.rglob("nonlinearities.sig-*.nbi")), "the package's function did not cache in its own folder"
    assert not list(theirs.rglob("nonlinearities.*")), "the package's function cached in the other library's folder"
