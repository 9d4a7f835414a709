"""Where ``make`` spends its time: the stage report of ``make bench`` (``python -m replication.stages``).

What it measures.  The Makefile exports ``REPLICATION_STAGE_LOG=.build/stages.tsv``; every
``python -m replication.<module>`` process a recipe starts appends one line at exit (replication/__init__.py):
its end time, its wall time from the package's import to exit (interpreter start-up, about 0.05 s, is not
counted), the module and its arguments.  This module groups the newest line of each distinct command into
the make stages (runs, digital, studies, search, bands, ...) and prints each stage's summed wall time.
Under ``make -j2`` two commands overlap, so the stages' sum exceeds the elapsed time; a stage's figure is
what it would cost alone on a loaded core pair.  Nothing is rerun: the report is only as fresh as the last
build that ran the stage (its time is printed), and a stage that make found up to date keeps its old line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

LOG = Path(".build/stages.tsv")

# (module prefix, stage); the first match names the stage of a command
STAGES = (
    ("replication.running.batch --warm", "compile (numba cache)"),
    ("replication.running.batch", "runs (54 table runs)"),
    ("replication.running.simulate -m", "studies (Hydra multiruns)"),
    ("replication.analysis.studies", "studies (aggregation)"),
    ("replication.analysis.search", "reading search"),
    ("replication.analysis.errors", "tie bands"),
    ("replication.analysis.convergence", "step convergence study"),
    ("replication.analysis.sensitivity", "sensitivity"),
    ("replication.analysis.theory", "theory"),
    ("replication.analysis.claims", "claims"),
    ("replication.analysis.scorecard", "scorecard"),
    ("replication.reporting.figures", "figures"),
    ("replication.reporting.tables", "tables"),
    ("replication.reporting.report", "report"),
    ("replication.make ", "target lists (.build/targets.mk)"),
)
# table runs by their output folder (the Makefile's out_dir=...)
RUN_FOLDERS = (("digital_1khz", "digital (54 runs at 1 kHz)"), ("hirate", "figure runs"), ("halfstep", "figure runs"))


def stage_of(module: str, args: str) -> str:
    command = f"{module} {args}"
    if module == "replication.running.batch" and "--warm" not in args:
        for folder, stage in RUN_FOLDERS:
            if f"out_dir=results/{folder}" in args:
                return stage
    if module.startswith("replication.analysis.claims") and "digital" in args:
        return "digital (claims)"
    if module.startswith("replication.reporting.tables") and "digital" in args:
        return "digital (tables)"
    for prefix, stage in STAGES:
        if command.startswith(prefix):
            return stage
    return module.removeprefix("replication.")


def read(log: Path) -> dict[str, tuple[str, float]]:
    """The newest (end time, wall seconds) of each distinct command in the log."""
    newest: dict[str, tuple[str, float]] = {}
    for line in log.read_text().splitlines():
        parts = line.split("\t")
        if len(parts) != 4:
            continue  # a line cut by a full disk: skip it
        end, wall, module, args = parts
        if module in ("replication.stages", "replication.bench"):
            continue  # the report's own commands
        newest[f"{module}\t{args}"] = (end, float(wall))
    return newest


def report(log: Path = LOG, stream=sys.stdout) -> int:
    if not log.is_file():
        print(f"stages: no stage log {log} yet (make writes it as its recipes run; run make first)", file=stream)
        return 1
    stages: dict[str, list] = {}
    for cmd, (end, wall) in read(log).items():
        module, args = cmd.split("\t")
        s = stages.setdefault(stage_of(module, args), [0.0, 0, ""])
        s[0], s[1], s[2] = s[0] + wall, s[1] + 1, max(s[2], end)
    total = sum(s[0] for s in stages.values())
    print(f"make stages, from {log} (newest run of each command; wall time from package import to exit):", file=stream)
    for name, (wall, n, end) in sorted(stages.items(), key=lambda kv: -kv[1][0]):
        print(f"  {name:32s} {wall:8.1f} s  {100 * wall / total:5.1f} %  ({n} command(s), last at {end})", file=stream)
    print(f"  {'sum (overlaps under make -j2)':32s} {total:8.1f} s", file=stream)
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", type=Path, default=LOG)
    return report(ap.parse_args(argv).log)


if __name__ == "__main__":
    sys.exit(main())
