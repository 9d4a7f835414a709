"""Hydra entry point: one closed-loop run per job, written to a fixed folder.

    python -m replication simulate trajectory=eight speed_level=1 controller=proposed neso=true
    python -m replication simulate -m +experiment=circle                # Section 4.1's 18 runs
    python -m replication simulate -m +study=montecarlo hydra/launcher=local

A single run writes ``${out_dir}/${run_name}_<config hash>/result.npz`` (the cell name and a hash of the
resolved config: a one-off run never replaces the table cell's ``${out_dir}/${run_name}/`` that make
uses); a multirun job writes into ``<sweep dir>/<sweep subdir>`` (no timestamps, so Make can depend on them).  In a
multirun a job that fails (bad config, diverged simulation) writes ``failed.json`` with the reason
instead and the sweep goes on.  ``run(cfg)`` is pure: config in, SimResult out.

Exit status: 0 done, 1 a run diverged, 2 bad input (one line, Hydra's own errors included), 3 a sweep in
which some jobs failed, 130 interrupted (Ctrl-C; every finished job keeps its files).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, open_dict

from ..engine.keys import ENTRY_MEANING
from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult
from ..engine.simulation import SimulationDiverged, run_params
from ..layout import CONF_DIR
from ..outputs import require_writable
from .batch import compile_first
from .compose import register_resolvers  # noqa: F401  (the YAML's resolvers, also in launcher workers)
from .errors import CONFIG_ERRORS, deleted, explained, first_job, refuse
from .sweep import is_table_cell, swept_or_none, table_cell_message, write_failure, write_result

INTERRUPTED = 130  # the shell's status of a process ended by Ctrl-C


def run(cfg) -> SimResult:
    """Validate ``cfg`` (ConfigError before any simulation) and simulate it."""
    params = RunParams.from_cfg(cfg)
    return run_params(params, label=str(cfg.get("run_name", "")))


def entry_note(params: RunParams) -> str:
    """What disturbance.mean and variance are under the run's entry reading, when a user may not expect it."""
    d = params.disturbance
    if not d.enabled or d.entry != "lumped":
        return ""
    return (
        f"note: disturbance.entry = lumped: f ~ N({d.mean:g}, {d.variance:g}) is {ENTRY_MEANING['lumped']} "
        "(it enters through the voltages, u + B_m^-1 f); for a force on the robot set disturbance.entry=force "
        f"({ENTRY_MEANING['force']})"
    )


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def job(cfg: DictConfig) -> None:
    """One job (a single run, or a job of the joblib/submitit launchers); hydra/launcher=batch runs the
    same jobs through replication.sweep, which writes the same files."""
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    overrides = list(hc.overrides.task)  # what this job of a sweep changed
    single = hc.mode != RunMode.MULTIRUN
    if not single and is_table_cell(out):  # a job of Hydra's own launchers: the cell's file is left alone
        print(f"error: {table_cell_message(out, overrides)}", file=sys.stderr, flush=True)
        return
    try:
        params = RunParams.from_cfg(cfg)
        if single:
            out = out / f"{cfg.run_name}_{params.config_hash()}"
            compile_first(params)
        res = run_params(params, label=str(cfg.run_name), progress=single)
    except (ConfigError, SimulationDiverged) as exc:
        if single:  # one clean message, no traceback; exit 2: bad input, 1: diverged
            print(f"error: {exc}", file=sys.stderr)
            sys.exit(2 if isinstance(exc, ConfigError) else 1)
        write_failure(out, exc, overrides, swept_or_none(overrides, cfg))
        print(f"{cfg.get('run_name', '')}: FAILED ({type(exc).__name__}) {exc}")
        return
    path = write_result(out, res, overrides, swept_or_none(overrides, cfg))
    print(
        f"{cfg.run_name}: RMS_xy = {res.metrics['RMS_xy']:.5f} m, "
        f"RMS_theta = {res.metrics['RMS_theta']:.5f} rad -> {path}"
    )
    if single and (note := entry_note(params)):
        print(note)


def precheck(argv: list[str]) -> None:
    """A single run's config checked before Hydra starts: a composition error, a bad value (say
    ``speed_level=5``, which the run folder's name interpolates), an empty or unwritable out_dir, or a
    hydra.run.dir that is not out_dir gets one message naming the key and exit status 2, no traceback.
    Multiruns are left to the sweeper (replication.sweep.plan_sweep) and their launcher (each bad job
    becomes its failed.json)."""
    if any(a in ("-m", "--multirun") for a in argv):
        return
    overrides = [a for a in argv if not a.startswith("-")]
    if len(overrides) != len(argv):  # --help, --cfg, -c ...: Hydra's own options, Hydra's own handling
        return
    from .compose import compose_all

    try:
        cfg = compose_all([overrides], return_hydra_config=True)[0]
    except CONFIG_ERRORS as exc:
        refuse(explained(exc, overrides))
    try:
        run_dir = str(cfg.hydra.run.dir)
        HydraConfig.instance().set_config(cfg)  # ${hydra:job.name} and the like resolve as in the run
        with open_dict(cfg):
            del cfg["hydra"]
        RunParams.from_cfg(cfg)
        out_dir = str(cfg.get("out_dir") or "")
        require_writable(out_dir)
        if Path(run_dir or ".") != Path(out_dir):
            require_writable(run_dir, "hydra.run.dir")
            raise ConfigError(
                f"config key 'hydra.run.dir' = '{run_dir}' and out_dir = '{out_dir}' disagree: "
                "set out_dir only (hydra.run.dir follows it)"
            )
    except ConfigError as exc:
        refuse(deleted(str(exc), overrides))


def main(argv: list[str] | None = None) -> int:
    """The command line: the checks before Hydra starts, then Hydra, whose configuration errors (unknown
    option, grammar, a value it cannot parse) exit 2 with one line like every other bad input."""
    argv = sys.argv[1:] if argv is None else list(argv)
    sys.argv = [sys.argv[0], *argv]
    precheck(argv)
    os.environ["HYDRA_FULL_ERROR"] = "1"  # Hydra re-raises its errors (to here) instead of printing them
    try:
        job()
    except CONFIG_ERRORS as exc:  # a sweep's command line: its first job says which key is not allowed
        refuse(explained(exc, first_job([a for a in argv if not a.startswith("-")])))
    except KeyboardInterrupt:
        print("interrupted: every job that finished has its files; rerun to complete", file=sys.stderr)
        return INTERRUPTED
    return 0


if __name__ == "__main__":
    sys.exit(main())
