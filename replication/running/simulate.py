"""Hydra entry point: one closed-loop run per job, written to a fixed folder.

    python -m replication simulate trajectory=eight speed=0.5 controller=proposed neso=true
    python -m replication simulate -m +experiment=circle                # Section 4.1's 18 runs
    python -m replication simulate -m +study=montecarlo hydra/launcher=joblib

A single run writes ``${out_dir}/${run_name}_<config hash>/result.npz`` (the cell name and a hash of the
resolved config: a one-off run never replaces the table cell's ``${out_dir}/${run_name}/`` that make
uses); a multirun job writes into ``<sweep dir>/<sweep subdir>`` (no timestamps, so Make can depend on them).  In a
multirun a job that fails (bad config, diverged simulation) writes ``failed.json`` with the reason
instead and the sweep goes on.  ``run(cfg)`` is pure: config in, SimResult out.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult
from ..engine.simulation import SimulationDiverged, run_params
from ..layout import CONF_DIR
from ..outputs import require_writable
from .compose import register_resolvers  # noqa: F401  (the YAML's resolvers, also in launcher workers)
from .sweep import swept_or_none, write_failure, write_result


def run(cfg) -> SimResult:
    """Validate ``cfg`` (ConfigError before any simulation) and simulate it."""
    params = RunParams.from_cfg(cfg)
    return run_params(params, label=str(cfg.get("run_name", "")))


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def main(cfg: DictConfig) -> None:
    """One job (a single run, or a job of the joblib/submitit launchers); hydra/launcher=batch runs the
    same jobs through replication.sweep, which writes the same files."""
    hc = HydraConfig.get()
    out = Path(hc.runtime.output_dir)
    overrides = list(hc.overrides.task)  # what this job of a sweep changed
    try:
        params = RunParams.from_cfg(cfg)
        if hc.mode != RunMode.MULTIRUN:
            out = out / f"{cfg.run_name}_{params.config_hash()}"
        res = run_params(params, label=str(cfg.run_name), progress=hc.mode != RunMode.MULTIRUN)
    except (ConfigError, SimulationDiverged) as exc:
        if hc.mode != RunMode.MULTIRUN:  # one clean message, no traceback; exit 2: bad input, 1: diverged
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


def precheck(argv: list[str]) -> None:
    """A single run's config checked before Hydra starts: a bad value (say ``speed_level=5``, which the run
    folder's name interpolates) gets one message naming key and range and exit status 2, no traceback.
    Multiruns are left to their launcher (each bad job becomes its failed.json)."""
    if any(a in ("-m", "--multirun") for a in argv):
        return
    overrides = [a for a in argv if not a.startswith("-")]
    if len(overrides) != len(argv):  # --help, --cfg, -c ...: Hydra's own options, Hydra's own handling
        return
    from .compose import compose_all

    try:
        cfg = compose_all([overrides])[0]
    except Exception:  # a composition error: Hydra reports it in its own words
        return
    try:
        RunParams.from_cfg(cfg)
        require_writable(str(cfg.out_dir))
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    precheck(sys.argv[1:])
    main()
