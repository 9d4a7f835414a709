"""The Makefile: its lists are readable without running anything and cheap to rewrite, a dry run writes
nothing, and make never deletes a committed file.

- targets.mk (committed) is what `python -m replication make targets` writes from the package; a dry run
  (make -n, make -q) in a fresh copy of the tree, or with stale lists, changes no file; an edit of a value
  in conf/ keeps the conf lists of targets.mk (no composition), an edit of conf/'s structure composes
  them again.
- make never deletes a committed file (with .DELETE_ON_ERROR a truncated result file made make delete
  the tracked figures and tables, and a Ctrl-C during the reading search deleted the tracked
  conf/reading/best_fit.yaml).  In a copy of the tree: the 54 table runs, every target marked up to date,
  one result file truncated; make of the figure that reads it (Figure 15) fails with one line naming the
  file and how to rebuild it, and every tracked file is still there.  Every target is .PRECIOUS (kept on
  Ctrl-C too).
- no tracker issue is named in the code, the Makefile or the tests (the tracker is not in the repository).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from replication import make
from replication.jit import cache_dir

slow = pytest.mark.slow  # see pyproject.toml: make test leaves these out, make test-all (CI) runs them
ROOT = Path(__file__).resolve().parent.parent
CORRUPT = "results/runs/square_proposed_v0.6_nesoTrue/result.npz"
FIG15 = "figures/fig15_square_paths_neso.png"  # drawn from the square's table runs, this one among them


def _tree(tmp: Path) -> list[str]:
    """Copy the tree's files (tracked and new, not ignored), with their times, and link its .venv."""
    out = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.decode()
    files = [f for f in out.split("\0") if f and (ROOT / f).is_file()]
    for f in files:
        (tmp / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, tmp / f)
    (tmp / ".venv").symlink_to(ROOT / ".venv")
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout.decode()
    return [f for f in tracked.split("\0") if f and (ROOT / f).is_file()]


def _make(tmp: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, REPLICATION_CACHE_DIR=str(cache_dir().parent))
    return subprocess.run(["make", *args], cwd=tmp, env=env, capture_output=True, text=True, timeout=900)


@slow
def test_a_failed_recipe_deletes_no_committed_file_and_names_the_corrupt_input(tmp_path):
    tracked = _tree(tmp_path)
    env = dict(os.environ, REPLICATION_CACHE_DIR=str(cache_dir().parent))
    for extra in ([], ["sim.record_dt=1e-3", "out_dir=results/hirate_1khz/runs"]):
        # the square's table runs and their 1 kHz records: what Fig. 15 reads
        batch = [".venv/bin/python", "-m", "replication", "batch", "--experiment", "square", *extra]
        subprocess.run(batch, cwd=tmp_path, env=env, check=True, capture_output=True)
    # every target of the figures marked up to date, none rebuilt (make -t cannot create the folders of stamps)
    for line in _make(tmp_path, "-t", "-n", "figures").stdout.splitlines():
        if line.startswith("touch "):
            (tmp_path / line.split(maxsplit=1)[1]).parent.mkdir(parents=True, exist_ok=True)
    touched = _make(tmp_path, "-t", "figures")
    assert touched.returncode == 0, touched.stderr[-2000:]
    f = tmp_path / CORRUPT
    f.write_bytes(f.read_bytes()[:1000])  # now newer than the square's figures: make redraws them
    done = _make(tmp_path, FIG15)  # it reads the table runs and their 1 kHz records (no floors)
    assert done.returncode != 0, done.stdout[-2000:]
    python_lines = [line for line in done.stderr.splitlines() if not line.startswith("make")]
    assert "Traceback" not in done.stderr and len(python_lines) == 1, done.stderr[-3000:]
    assert CORRUPT in python_lines[0] and "make results" in python_lines[0], python_lines
    missing = [t for t in tracked if not (tmp_path / t).exists()]
    assert not missing, f"make deleted {len(missing)} committed files: {missing[:5]}"


@slow
def test_every_target_is_precious_and_none_is_deleted_on_error(tmp_path):
    """make's database: no .DELETE_ON_ERROR, and every committed file that a rule makes is .PRECIOUS."""
    tracked = set(_tree(tmp_path))
    db = _make(tmp_path, "-pq", "all").stdout
    assert not re.search(r"^\.DELETE_ON_ERROR:", db, re.M), "make deletes the targets of failed recipes"
    precious = set()
    for line in re.findall(r"^\.PRECIOUS: (.*)$", db, re.M):
        precious |= set(line.split())
    lines = db.splitlines()
    targets = {  # files with a rule (make's database marks the others "# Not a target:")
        m.group(1)
        for prev, line in zip(lines, lines[1:])
        if (m := re.match(r"([^\s#%:.][^\s:=]*):(?!=)", line)) and m.group(1) in tracked and prev != "# Not a target:"
    }
    assert len(targets) > 50, sorted(targets)[:10]
    assert targets <= precious, f"committed targets make may delete on Ctrl-C: {sorted(targets - precious)[:10]}"


def _all_up_to_date(tmp: Path) -> None:
    """Every target of `make all` marked up to date without running it (make -t; the stamps' folders first)."""
    for line in _make(tmp, "-t", "-n", "all").stdout.splitlines():
        if line.startswith("touch "):
            (tmp / line.split(maxsplit=1)[1]).parent.mkdir(parents=True, exist_ok=True)
    touched = _make(tmp, "-t", "all")
    assert touched.returncode == 0, touched.stderr[-2000:]
    left = [x for x in _make(tmp, "-n", "all").stdout.splitlines() if ".venv/bin/python" in x]
    assert not left, left[:5]


def _would_run(tmp: Path, edited: str) -> str:
    """The recipes `make all` would run after an edit of ``edited`` (make -n -W: as if it were newer)."""
    return "\n".join(x for x in _make(tmp, "-n", "-W", edited, "all").stdout.splitlines() if ".venv/bin/python" in x)


@slow
def test_a_config_edit_reruns_what_reads_it_and_nothing_else(tmp_path):
    """A target depends on the conf files its compositions read (replication/make.py conf_reads): the
    digital reading's file reruns the digital runs and the targets that compose every reading (tie bands,
    search, sensitivity), not a study or the convergence runs; a controller's file reruns every study that
    runs it; a sensing file only the digital study among the studies."""
    _tree(tmp_path)
    _all_up_to_date(tmp_path)
    digital = _would_run(tmp_path, "conf/reading/digital_1khz.yaml")
    for wanted in ("out_dir=results/digital_1khz", "analysis.errors", "analysis.search", "analysis.sensitivity"):
        assert wanted in digital, (wanted, digital)
    for unwanted in ("+study=", "analysis.convergence", "out_dir=results/hirate_1khz"):
        assert unwanted not in digital, (unwanted, digital)
    group2 = _would_run(tmp_path, "conf/controller/group2.yaml")
    ran = set(re.findall(r"\+study=(\w+)", group2))
    assert {"montecarlo", "digital", "step", "disturbance"} <= ran and "eps" not in ran, (ran, group2)
    assert "analysis.convergence" in group2, group2
    sensing = set(re.findall(r"\+study=(\w+)", _would_run(tmp_path, "conf/sensing/qbot2.yaml")))
    assert sensing == {"digital"}, sensing


@slow
def test_an_edit_of_the_exploration_or_a_figure_reruns_none_of_the_core(tmp_path):
    """The core (the 54 table runs, Tables 3-8, the band measured on them, the ledger) reads no module of the
    exploration: an edit of the reading factors reruns the search, not the band or the ledger; an edit of
    the path figures' drawing reruns the figures, not the band.  And an edit elsewhere in the package, which
    names a new compilation cache, must not remeasure the band by itself: the compilation is an order-only
    prerequisite of the band (make's database)."""
    _tree(tmp_path)
    _all_up_to_date(tmp_path)
    core = ("analysis.errors", "analysis.claims", "reporting.tables", "running.batch --experiment circle")
    for edited, reruns in (
        ("replication/analysis/readings.py", "analysis.search"),
        ("replication/reporting/pathplots.py", "reporting.figures 04"),
    ):
        lines = _would_run(tmp_path, edited).splitlines()
        assert any(x.endswith(reruns) for x in lines), (edited, lines)
        ran = [c for c in core if any(x.endswith(f"-m replication.{c}") for x in lines)]
        assert not ran, (edited, ran)
    db = _make(tmp_path, "-pq", "results/band.csv").stdout
    (rule,) = [x for x in db.splitlines() if x.startswith("results/band.csv:")]
    normal, _, order_only = rule.partition("|")
    assert ".warm" not in normal and ".warm" in order_only and "results/runs/" in normal, rule


def test_the_committed_target_lists_are_the_package_s():
    """The design's lists, and conf lists composed for conf/'s present structure (the slow test composes them)."""
    committed = (ROOT / "targets.mk").read_text()
    assert committed == make.targets(ROOT / "targets.mk"), "targets.mk is stale: run make (it rewrites it)"
    assert make.STRUCTURE.search(committed).group(1) == make.structure()


@pytest.mark.slow
def test_the_committed_conf_lists_are_what_the_compositions_read():
    assert (ROOT / "targets.mk").read_text() == make.targets(), "targets.mk is stale: run make targets.mk"


def _snapshot(root: Path) -> dict[str, tuple[int, int]]:
    return {
        str(f.relative_to(root)): (f.stat().st_mtime_ns, f.stat().st_size)
        for f in root.rglob("*")
        if f.is_file() and ".venv" not in f.parts
    }


@pytest.mark.parametrize("venv", [False, True])
def test_a_dry_run_writes_nothing(tmp_path, venv):
    """make -n and make -q in a fresh copy of the tree (no .venv, no .build: nothing is built, the venv is
    not created) and in one with a .venv and stale lists (a source newer than .build/deps.mk: the lists
    are left as they are) write no file."""
    _tree(tmp_path)
    if not venv:
        (tmp_path / ".venv").unlink()
    else:
        (tmp_path / ".build").mkdir()
        (tmp_path / ".build" / "deps.mk").write_text("# stale\n")
        os.utime(tmp_path / ".build" / "deps.mk", (0, 0))
    before = _snapshot(tmp_path)
    for args in (["-n"], ["-n", "tables"], ["-n", "figures"], ["-q", "all"], ["-n", "-W", "conf/config.yaml"]):
        done = _make(tmp_path, *args)
        assert done.returncode in (0, 1) and "Error" not in done.stderr, (args, done.stderr[-1000:])
        assert _snapshot(tmp_path) == before, f"make {' '.join(args)} wrote {set(_snapshot(tmp_path)) ^ set(before)}"
    listed = _make(tmp_path, "-n", "tables").stdout
    assert listed.count("replication.running.batch --experiment") == 3 and "reporting.tables" in listed, listed


def test_a_value_edit_keeps_the_conf_lists_and_a_structural_edit_composes_them(tmp_path, monkeypatch):
    """Which conf/ files a composition reads depends on conf/'s files, defaults lists, sweeps and runs, not
    on its values: a value edit keeps the conf lists of targets.mk, any of the others composes them."""
    shutil.copytree(ROOT / "conf", tmp_path / "conf")
    monkeypatch.setattr(make, "CONF_DIR", tmp_path / "conf")
    monkeypatch.setattr(make, "GENERATED_CONF", tmp_path / "conf" / "reading" / "best_fit.yaml")
    base = make.structure()
    group2, eps = tmp_path / "conf" / "controller" / "group2.yaml", tmp_path / "conf" / "study" / "eps.yaml"
    text, eps_text = group2.read_text(), eps.read_text()
    assert "trajectory: circle,eight,square" in eps_text
    group2.write_text(text.replace("name: group2", "name: group2\nextra_value: 3"))
    assert make.structure() == base, "a value edit changed the structure"
    edits = {
        "a defaults entry": lambda: group2.write_text(text.replace("  - _self_", "  - /sensing/qbot2\n  - _self_")),
        "a sweep": lambda: eps.write_text(eps_text.replace("trajectory: circle,eight,square", "trajectory: circle")),
        "a new option": lambda: (tmp_path / "conf" / "controller" / "group3.yaml").write_text(text),
    }
    seen = {base}
    for what, edit in edits.items():
        edit()
        assert make.structure() not in seen, f"{what} left the structure unchanged"
        seen.add(make.structure())
    # the conf lists are taken over from the previous file when the structure is its own, composed otherwise
    previous = tmp_path / "targets.mk"
    header = "# the conf/ files each target's runs read, for conf/ structure"
    previous.write_text(f"PATHS := x\n{header} {make.structure()}\nCONF_TABLE := conf/a.yaml\n")
    monkeypatch.setattr(make, "conf_lines", lambda: ["CONF_TABLE := composed"])
    assert make.targets(previous).endswith("CONF_TABLE := conf/a.yaml\n")
    previous.write_text(f"{header} 0123\nCONF_TABLE := conf/a.yaml\n")
    assert make.targets(previous).endswith("CONF_TABLE := composed\n")


def test_no_tracker_issue_is_named_in_the_code_the_makefile_or_the_tests():
    pattern = re.compile(r"\b" + "iss" + r"ues?\s+\d+", re.I)  # spelled in parts: this line is not one
    files = [
        ROOT / "Makefile",
        *ROOT.glob("replication/**/*.py"),
        *ROOT.glob("tests/*.py"),
        *ROOT.glob("hydra_plugins/**/*.py"),
    ]
    named = [
        f"{f.relative_to(ROOT)}:{i}"
        for f in files
        for i, line in enumerate(f.read_text().splitlines(), 1)
        if pattern.search(line)
    ]
    assert not named, named


def test_make_help_names_every_target_it_describes(tmp_path):
    _tree(tmp_path)
    lines = _make(tmp_path, "help").stdout.splitlines()
    names = [line.split()[0] for line in lines]
    assert {"all", "results", "tables", "figures", "test", "bench", "clean"} <= set(names), lines[:5]
    assert not (tmp_path / ".build").exists(), "make help wrote the lists"
