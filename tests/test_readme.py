"""The README for a newcomer: how to run Python (activate .venv or prefix) said once and every
command written the same way; the sweep example runs each path at its own speeds; a user's sweep is
tabulated with summarize; the result type is imported from the package, with its units."""

from __future__ import annotations

import csv
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_activate_or_prefix_is_said_once_and_used_consistently():
    assert "source .venv/bin/activate" in README
    assert README.count(".venv/bin/python") == 1, "the README mixes .venv/bin/python and python"
    commands = re.findall(r"[(`]*([^\s(`]*python) -m replication", README)
    assert commands and set(commands) == {"python"}, set(commands)


def test_the_sweep_example_uses_each_path_s_speed_levels():
    sweeps = [line for line in README.splitlines() if "trajectory=circle,eight,square" in line]
    assert sweeps and all("speed=" not in line for line in sweeps), sweeps
    assert "speed_level=0,1,2" in README


def test_a_user_s_sweep_is_tabulated_in_one_command():
    assert re.search(r"python -m replication summarize results/t2 --plot RMS_xy controller\.kinematic\.T2", README)
    assert "controller.kinematic.T2=" in README


def test_the_result_type_and_its_units_are_documented_and_importable():
    assert "from replication import SimResult" in README and 'df.attrs["units"]' in README
    from replication import SimResult
    from replication.engine.result import SimResult as Direct

    assert SimResult is Direct


def test_the_first_screen_points_to_the_answer_and_shows_one_run_before_any_reference_table():
    """A newcomer's first screen: where the answer is, the two commands, one run; the reference tables after
    it (one run started at line 76, after two dense tables)."""
    top = "\n".join(README.splitlines()[:40])
    assert "(REPORT.md#the-answer)" in top and "## The answer" in (ROOT / "REPORT.md").read_text()
    assert "make all" in top and "make test" in top
    assert "python -m replication simulate trajectory=" in top.split("## One run", 1)[1]
    assert "|---|" not in top, "a reference table on the first screen"


def test_the_stated_times_are_the_recorded_measurements():
    """The first screen says how long make all and the tests take on two cores: the values of
    data/timings.csv (a measurement in the unit its phrase names, with where and when it was made), rounded."""
    top = "\n".join(README.splitlines()[:40])
    with (ROOT / "data" / "timings.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) >= 3
    for r in rows:
        phrase = r["phrase"].format(round(float(r["value"])))
        assert phrase in " ".join(top.split()), f"README's first screen does not say '{phrase}' (data/timings.csv)"
