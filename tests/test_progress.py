"""Progress where make and the runners were silent: a long batch or sweep says how far it is
at least every HEARTBEAT_S seconds even while no job finishes, the first compilation says so
(test_cache.py: the compilation recipe is silent otherwise), and the Makefile's long recipes (pip's steps,
the convergence study, the reading search) announce what they do and about how long."""

from __future__ import annotations

import io
import itertools
import re
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_a_batch_says_how_far_it_is_while_no_job_finishes(monkeypatch):
    from replication.running import batch

    monkeypatch.setattr(batch, "HEARTBEAT_S", 0.2)
    buf = io.StringIO()
    with batch.Progress(3, stream=buf) as bar:
        time.sleep(0.7)
        bar.update(True)
        time.sleep(0.5)
    lines = buf.getvalue().replace("\r", "").splitlines()
    assert any("0/3 jobs" in line for line in lines) and any("1/3 jobs" in line for line in lines), lines


def test_a_long_run_of_the_table_runner_says_how_far_it_is(monkeypatch, capsys):
    """simulate_many (the table runner, the convergence study, the reading search): silent while short,
    a line every HEARTBEAT_S seconds once it takes long."""
    from replication.running import batch

    monkeypatch.setattr(batch, "HEARTBEAT_S", 0.2)
    monkeypatch.setattr(batch, "compile_first", lambda params: None)
    monkeypatch.setattr(batch, "run_params", lambda params, label: time.sleep(0.35) or label)
    assert batch.simulate_many([None] * 4, list("abcd"), workers=2) == list("abcd")
    err = capsys.readouterr().err
    assert re.search(r"\[batch\] [0-3]/4 runs", err), err


def _recipe(target_pattern: str) -> list[str]:
    """The recipe lines of the rule whose header matches ``target_pattern`` (a regular expression)."""
    lines = (ROOT / "Makefile").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if re.match(target_pattern, line))
    out = []
    for line in lines[start + 1 :]:
        if not line.startswith("\t"):
            break
        out.append(line.strip())
    return out


def test_every_pip_step_of_the_venv_is_announced():
    recipe = _recipe(r"\$\(VENV\)/\.installed:")
    pips = [i for i, line in enumerate(recipe) if " pip install" in line]
    assert len(pips) == 3, recipe
    for i in pips:
        assert recipe[i - 1].startswith('@echo "[make] pip:'), (recipe[i - 1], recipe[i])


def test_the_long_recipes_say_what_they_do_and_about_how_long():
    for header in (r"results/convergence\.csv:", r"\$\(READINGS\) &:"):
        first = _recipe(header)[0]
        assert first.startswith('@echo "[make]') and re.search(r"(about|min|s\))", first), (header, first)


def test_the_reading_search_says_how_far_its_scoring_is(monkeypatch, capsys):
    """After its runs the search scores every reading (minutes, once silent): a line per tenth and
    a heartbeat while one reading takes long, the defaults first and every reading once."""
    from replication.analysis import search
    from replication.running import batch

    monkeypatch.setattr(batch, "HEARTBEAT_S", 0.2)
    seen = []
    for bits in search.every_reading(list(itertools.product((0, 1), repeat=3))):
        seen.append(bits)
        if len(seen) == 2:
            time.sleep(0.7)  # one slow reading: the heartbeat speaks while it is scored
    err = capsys.readouterr().err.replace("\r", "\n")
    lines = [line for line in err.splitlines() if line.startswith("[readings]")]
    assert seen[0] == (0, 0, 0) and len(set(seen)) == 8 == len(seen), seen
    assert any(line.startswith("[readings] 1/8 readings scored") for line in lines), lines
    assert any(line.startswith("[readings] 8/8 readings scored") for line in lines), lines
    assert sum(line.startswith("[readings] 1/8 ") for line in lines) >= 2, ("no heartbeat while slow", lines)
    assert not any("failed" in line for line in lines), lines
