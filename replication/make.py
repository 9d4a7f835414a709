"""The Make variables of the pipeline, derived from the package and ``conf/`` so that the Makefile types no
list: the strategies, paths, run files, figures, studies, the compilation cache folder, and each module's
source files (found from its import statements).

    python -m replication make      # what the Makefile includes (.build/targets.mk)

A target that runs configs depends on the conf/ files their compositions read (Hydra's own defaults lists:
``conf_reads``), not on every file of conf/: an edit of conf/reading/digital_1khz.yaml reruns what reads that
reading, not the 11 studies.
"""

from __future__ import annotations

import itertools
import sys

from .engine.result import run_name
from .imports import module_file, modules, sources
from .layout import studies
from .paper import FIGURES, NESO, PATHS, STRATEGIES, TABLES, figure_stem, speeds


def conf_reads(override_sets) -> list[str]:
    """The conf/ files (paths relative to the project) that the compositions of ``override_sets`` read:
    the union of Hydra's defaults lists (every config it loads, nested ones included), kept where a file
    exists (the dataclass defaults that running/compose.py registers on import are not files)."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.types import RunMode

    from .layout import CONF_DIR, ROOT
    from .running import compose  # noqa: F401  (registers the dataclass defaults the compositions start from)

    found = {CONF_DIR / "config.yaml"}
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        loader = GlobalHydra.instance().config_loader()
        for overrides in override_sets:
            for d in loader.compute_defaults_list("config", list(overrides), RunMode.MULTIRUN).defaults:
                found.add(CONF_DIR / f"{d.config_path}.yaml")
    GlobalHydra.instance().clear()
    return sorted(str(f.relative_to(ROOT)) for f in found if f.is_file())


def sweep_combinations(group: str, name: str) -> list[list[str]]:
    """One override set per combination of the config-group values that conf/<group>/<name>.yaml sweeps
    (its other swept keys do not change which files are read), each starting with +<group>=<name>."""
    from .layout import CONF_DIR
    from .running.compose import _sweep

    grid = _sweep(name, (), group)[1]
    groups = {k: v for k, v in grid.items() if (CONF_DIR / k.lstrip("+~")).is_dir()}
    return [
        [f"+{group}={name}", *(f"{k}={v}" for k, v in zip(groups, values))]
        for values in itertools.product(*groups.values())
    ]


def conf_variables() -> list[str]:
    """CONF_TABLE: what the 54 table runs read (also the convergence study's and the figure runs', the same
    cells; a controller or path that conf/ adds is not among them); CONF_DIGITAL: the same under
    reading=digital_1khz; CONF_study_<s>: what a study's jobs read."""
    from .running.compose import table_overrides

    table = table_overrides()
    rms = "conf/experiment/rms.yaml"  # read by the batch runner for its list of experiments
    lines = [
        f"CONF_TABLE := {' '.join([rms, *conf_reads(table)])}",
        f"CONF_DIGITAL := {' '.join([rms, *conf_reads([[*o, 'reading=digital_1khz'] for o in table])])}",
    ]
    for s in studies():
        lines.append(f"CONF_study_{s} := {' '.join(conf_reads(sweep_combinations('study', s)))}")
    return lines


def make_variables() -> str:
    """Make variable definitions (the Makefile includes them, so it never types these lists)."""
    from .jit import cache_dir

    lines = [
        f"STRATEGIES := {' '.join(STRATEGIES)}",
        f"PATHS := {' '.join(PATHS)}",
        f"STUDIES := {' '.join(studies())}",
        f"CACHE_DIR := {cache_dir()}",
    ]
    for m in modules():
        if m:
            lines.append(f"SRC_{m} := {' '.join(sources(m))}")
    for s in studies():  # a study's aggregation runs analysis/studies/<s>.py if it has one (imported by name)
        own = f"analysis.studies.{s}"
        extra = sources(own) if module_file(own) else []
        lines.append(f"SRC_study_{s} := {' '.join(sorted(set(sources('analysis.studies.aggregate')) | set(extra)))}")
    for p in PATHS:
        lines.append(
            f"RUNS_{p} := "
            + " ".join(
                f"results/runs/{run_name(p, c, v, n)}/result.npz" for c in STRATEGIES for v in speeds(p) for n in NESO
            )
        )
    lines.append("FIGURE_NUMBERS := " + " ".join(f"{n:02d}" for n in sorted(FIGURES)))
    for n, (p, _) in sorted(FIGURES.items()):
        lines.append(f"FIGURE_{n:02d} := {figure_stem(n)}")
        lines.append(f"FIGURE_PATH_{n:02d} := {p}")
    lines.append("TABLE_NUMBERS := " + " ".join(str(n) for n in sorted(TABLES.values())))
    lines += conf_variables()
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv:
        print("usage: python -m replication make", file=sys.stderr)
        return 2
    sys.stdout.write(make_variables())
    return 0


if __name__ == "__main__":
    sys.exit(main())
