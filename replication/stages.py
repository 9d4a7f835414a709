"""Where ``make`` spends its time: the stage report of ``make bench`` (``python -m replication.stages``).

What it measures.  The Makefile exports ``REPLICATION_STAGE_LOG=.build/stages.tsv``; every
``python -m replication.<module>`` process a recipe starts appends one line at exit (replication/__init__.py):
its end time, its wall time from the package's import to exit (interpreter start-up, about 0.05 s, is not
counted), its CPU seconds, the integration steps and core-seconds spent inside the compiled loops
(engine/watch.py), the module and its arguments.  This module groups the newest line of each distinct
command into the make stages (runs, digital, studies, search, bands, ...) and prints each stage's summed
wall time, CPU time, simulation core-seconds and steps, and the whole build's simulation floor: the
simulations alone, on the cores given, at the measured ns per step (and at any other ns per step asked).
Under ``make -j2`` two commands overlap, so the stages' sum exceeds the elapsed time; a stage's figure is
what it would cost alone on a loaded core pair.  Nothing is rerun: the report is only as fresh as the last
build that ran the stage (its time is printed), and a stage that make found up to date keeps its old line.
A line of the older four-column log (no CPU or steps) counts its wall time only.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

LOG = Path(".build/stages.tsv")
BUILD_CORES = 2  # make -j2 on the CI's two cores: what the simulation floor divides by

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


@dataclass(frozen=True)
class Line:
    """One command's record: end time, wall and CPU seconds, integration steps, core-seconds in the loops
    (cpu is NaN on a line of the older log, which had no such columns)."""

    end: str
    wall: float
    cpu: float = math.nan
    steps: int = 0
    sim: float = 0.0


def read(log: Path) -> dict[str, Line]:
    """The newest record of each distinct command in the log."""
    newest: dict[str, Line] = {}
    for line in log.read_text().splitlines():
        parts = line.split("\t")
        try:
            if len(parts) == 7:
                end, wall, cpu, steps, sim, module, args = parts
                rec = Line(end, float(wall), float(cpu), int(steps), float(sim))
            elif len(parts) == 4:
                end, wall, module, args = parts
                rec = Line(end, float(wall))
            else:
                continue  # a line cut by a full disk: skip it
        except ValueError:
            continue
        if module in ("replication.stages", "replication.bench"):
            continue  # the report's own commands
        newest[f"{module}\t{args}"] = rec
    return newest


def _fmt_steps(n: int) -> str:
    return f"{n / 1e6:7.1f} M" if n else "      - "


def _fmt_cpu(c: float) -> str:
    return f"{c:7.1f} s" if math.isfinite(c) else "      - "


@dataclass
class Stage:
    """A stage's sums over its commands: wall, CPU and loop seconds, steps, commands, the last end time."""

    wall: float = 0.0
    cpu: float = 0.0
    steps: int = 0
    sim: float = 0.0
    commands: int = 0
    last: str = ""


def stage_table(log: Path = LOG) -> dict[str, Stage]:
    """{stage: its sums} over the newest record of each command of the log, the largest wall time first."""
    stages: dict[str, Stage] = {}
    for cmd, rec in read(log).items():
        s = stages.setdefault(stage_of(*cmd.split("\t")), Stage())
        s.wall, s.cpu, s.steps, s.sim = s.wall + rec.wall, s.cpu + rec.cpu, s.steps + rec.steps, s.sim + rec.sim
        s.commands, s.last = s.commands + 1, max(s.last, rec.end)
    return dict(sorted(stages.items(), key=lambda kv: -kv[1].wall))


def span(log: Path = LOG) -> float:
    """Seconds from the first logged command's start to the last one's end (newest record of each command):
    the build's elapsed time when the log holds one build (a fresh clone's, or after make clean)."""
    recs = list(read(log).values())
    stamp = lambda r: datetime.fromisoformat(r.end).timestamp()  # noqa: E731
    return max(map(stamp, recs)) - min(stamp(r) - r.wall for r in recs) if recs else math.nan


def report(
    log: Path = LOG, stream=sys.stdout, cores: int = BUILD_CORES, ns_per_step: dict[str, float] | None = None
) -> int:
    """Print the stages (see the module docstring); ``ns_per_step`` {label: ns} adds a floor line each."""
    if not log.is_file():
        print(f"stages: no stage log {log} yet (make writes it as its recipes run; run make first)", file=stream)
        return 1
    stages = stage_table(log)
    tot = Stage(*(sum(getattr(s, f) for s in stages.values()) for f in ("wall", "cpu", "steps", "sim")))
    print(
        f"make stages, from {log} (newest run of each command; wall time from package import to exit; CPU of the "
        f"process; steps and core-seconds inside the compiled loops); {span(log):.0f} s from the first command's "
        "start to the last one's end:",
        file=stream,
    )
    print(f"  {'stage':32s} {'wall':>8s} {'CPU':>8s} {'in loops':>9s} {'steps':>9s}", file=stream)
    for name, s in stages.items():
        print(
            f"  {name:32s} {s.wall:6.1f} s {_fmt_cpu(s.cpu)} {s.sim:7.1f} s {_fmt_steps(s.steps)}  "
            f"{100 * s.wall / tot.wall:5.1f} % of the wall sum ({s.commands} command(s), last at {s.last})",
            file=stream,
        )
    print(
        f"  {'sum (overlaps under make -j2)':32s} {tot.wall:6.1f} s {_fmt_cpu(tot.cpu)} {tot.sim:7.1f} s "
        f"{_fmt_steps(tot.steps)}",
        file=stream,
    )
    if tot.steps:
        ns = 1e9 * tot.sim / tot.steps
        share = f" ({100 * tot.sim / tot.cpu:.0f} % of the CPU time)" if math.isfinite(tot.cpu) and tot.cpu > 0 else ""
        print(
            f"simulation floor: the compiled loops took {tot.sim:.1f} core-s{share} for {tot.steps:,} steps ({ns:.0f} "
            f"ns per step); on {cores} cores the simulations alone take at least {tot.sim / cores:.0f} s",
            file=stream,
        )
        for label, target in (ns_per_step or {}).items():
            print(
                f"  at {target:.0f} ns per step ({label}): at least {tot.steps * target * 1e-9 / cores:.0f} s",
                file=stream,
            )
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", type=Path, default=LOG)
    return report(ap.parse_args(argv).log)


if __name__ == "__main__":
    sys.exit(main())
