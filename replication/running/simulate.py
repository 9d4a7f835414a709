"""Hydra entry point: one closed-loop run per job, written to a fixed folder.

    python -m replication simulate trajectory=eight speed_level=1 controller=proposed neso=true
    python -m replication simulate -m +experiment=circle                # Section 4.1's 18 runs
    python -m replication simulate -m +study=montecarlo hydra/launcher=local

A single run writes ``${out_dir}/${run_name}_<config hash>/result.npz`` (the cell name and a hash of the
resolved config: a one-off run never replaces the table cell's ``${out_dir}/${run_name}/`` that make
uses); a multirun job writes into ``<sweep dir>/<sweep subdir>`` (no timestamps, so Make can depend on them).  In a
multirun a job that fails (bad config, diverged simulation) writes ``failed.json`` with the reason
instead and the sweep goes on.  ``run(cfg)`` is pure: config in, SimResult out.

A single run prints, beside its RMS, its peak |u|, |i| and |v| and warns (stderr) about what the RMS hides
(run_report): the robot left the path, the voltages exceed the motors' supply, the disturbance window
misses the run or is cut by its end.

Exit status: 0 done, 1 a run diverged, 2 bad input (one line, Hydra's own errors included), 3 a sweep in
which some jobs failed, 130 interrupted (Ctrl-C; every finished job keeps its files).
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, open_dict

from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult, folder_name
from ..engine.simulation import SimulationDiverged, run_params
from ..layout import CONF_DIR
from ..model.metrics import disturbance_window, excursion
from ..outputs import cannot_write, require_writable
from .batch import compile_first
from .compose import register_resolvers  # noqa: F401  (the YAML's resolvers, also in launcher workers)
from .errors import BAD_INPUT, CONFIG_ERRORS, deleted, explained, first_job, refuse
from .sweep import is_table_cell, swept_or_none, table_cell_message, write_failure, write_result

INTERRUPTED = 130  # the shell's status of a process ended by Ctrl-C
WRITE_HELP = "free space or choose a writable folder, and rerun (each job's files are replaced as it finishes)"


def run(cfg) -> SimResult:
    """Validate ``cfg`` (ConfigError before any simulation) and simulate it."""
    params = RunParams.from_cfg(cfg)
    return run_params(params, label=str(cfg.get("run_name", "")))


def window_of(params: RunParams) -> tuple[float, float, float, float]:
    """(t1, t2) of the disturbance window in seconds as configured, and the part of it inside the run."""
    d, T = params.disturbance, params.duration
    a, b = disturbance_window(d, math.inf if d.window == "seconds" else T, when_off=True)
    inside = disturbance_window(d, T, when_off=True)
    return a, b, *inside


def entry_note(params: RunParams) -> str:
    """What disturbance.mean and variance are under the run's entry reading, when a user may not expect it
    (none when no disturbance reaches the run)."""
    d = params.disturbance
    *_, a, b = window_of(params)
    if not d.enabled or d.entry != "lumped" or b <= a:
        return ""
    return (
        f"note: f ~ N({d.mean:g}, {d.variance:g}) in [{a:g}, {b:g}) s is added at the jerk level of (7) "
        "[m/s^3, rad/s^3] (disturbance.entry=lumped); a force on the robot [N]: disturbance.entry=force"
    )


def motor_supply() -> float:
    """The robot's motor supply [V]: the Qbot 2's +-12 V, as the embedded setting declares it
    (conf/reading/digital_1khz.yaml, sim.u_max)."""
    from ..layout import option

    return float(option("reading", "digital_1khz")["sim"]["u_max"])


def run_report(res: SimResult, params: RunParams) -> tuple[str, list[str]]:
    """What a single run says beyond its RMS: its peaks (|u| [V], |i| [A], |v| [m/s]) on one line, and a
    warning for each thing a user would not see in the RMS: the robot left the path (its position error
    exceeded the path's half extent), the voltages exceed the motors' supply, the disturbance window misses
    the run (none applied) or is cut by its end."""
    s = res.signals
    u = float(max(np.abs(s["u_r"]).max(), np.abs(s["u_l"]).max()))
    i = float(max(np.abs(s["i_r"]).max(), np.abs(s["i_l"]).max()))
    ex = excursion(s)
    peaks = f"peaks: |u| = {u:.4g} V, |i| = {i:.4g} A, |v| = {ex['v_peak']:.4g} m/s"
    warn = []
    if ex["e_max"] > ex["path_R"]:
        warn.append(
            f"the robot left the path: its position error reached {ex['e_max']:.3g} m, more than the path's half "
            f"extent {ex['path_R']:.3g} m (RMS_xy measures the excursion, not tracking)"
        )
    supply = motor_supply()
    if u > supply:
        warn.append(
            f"peak |u| = {u:.4g} V exceeds the motors' +-{supply:g} V supply: a robot could not apply it (slower "
            f"gains, or sim.u_max={supply:g} to clip the voltages)"
        )
    d, T = params.disturbance, params.duration
    a, b, a_in, b_in = window_of(params)
    if d.enabled and b_in <= a_in:
        warn.append(
            f"the disturbance window [{a:g}, {b:g}) s lies outside the run (0 to {T:.4g} s): no disturbance was "
            "applied (a longer run, sim.laps, or a window inside it)"
        )
    elif d.enabled and (a_in, b_in) != (a, b):
        warn.append(
            f"the run ends at {T:.4g} s, inside the disturbance window [{a:g}, {b:g}) s: only [{a_in:g}, "
            f"{b_in:g}) was applied"
        )
    return peaks, warn


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def job(cfg: DictConfig) -> dict:
    """One job (a single run, or a job of the joblib/submitit launchers); hydra/launcher=batch runs the
    same jobs through replication.sweep, which writes the same files.  Returns the job's outcome
    ({"status": "ok" | "failed" | "refused", "out", "error", "reason"}), from which the sweeper of Hydra's
    own launchers sets the sweep's exit status (hydra_plugins/replication_launcher)."""
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    overrides = list(hc.overrides.task)  # what this job of a sweep changed
    single = hc.mode != RunMode.MULTIRUN
    if not single and is_table_cell(out):  # a job of Hydra's own launchers: the cell's file is left alone
        message = table_cell_message(out, overrides)
        print(f"error: {message}", file=sys.stderr, flush=True)
        return {"status": "refused", "out": str(out), "error": "TableCell", "reason": message}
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
        return {"status": "failed", "out": str(out), "error": type(exc).__name__, "reason": str(exc)}
    try:
        path = write_result(out, res, overrides, swept_or_none(overrides, cfg))
    except OSError as exc:  # inside Hydra's job runner, which would print the job's overrides and a traceback
        if (message := cannot_write(exc, WRITE_HELP)) is None:
            raise
        print(message, file=sys.stderr, flush=True)
        if single:
            sys.exit(BAD_INPUT)
        return {"status": "failed", "out": str(out), "error": type(exc).__name__, "reason": message}
    print(
        f"{cfg.run_name}: RMS_xy = {res.metrics['RMS_xy']:.5f} m, "
        f"RMS_theta = {res.metrics['RMS_theta']:.5f} rad -> {path}"
    )
    if single:
        peaks, warnings = run_report(res, params)
        print(peaks)
        if note := entry_note(params):
            print(note)
        for w in warnings:
            print(f"warning: {w}", file=sys.stderr)
    return {"status": "ok", "out": str(path.parent)}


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
        folder_name(str(cfg.run_name))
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
    except OSError as exc:  # a full disk, a read-only folder: the jobs that finished keep their files
        if (message := cannot_write(exc, WRITE_HELP)) is None:
            raise
        print(message, file=sys.stderr, flush=True)
        return BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
