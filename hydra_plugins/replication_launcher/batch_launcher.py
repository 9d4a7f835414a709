"""Hydra launchers of this project for ``python -m replication simulate -m ...`` sweeps.

``hydra/launcher=batch`` (the default, conf/config.yaml): all jobs of a sweep in this process on the
compiled batch runner's threads (replication/sweep.py), writing per job what the joblib launcher's jobs
write; a progress line and an end summary.  Milliseconds of overhead per job instead of about 70 ms.
Exit status: 0 if every job succeeded, 3 if some failed (each has its failed.json; the others ran).

``hydra/launcher=batch_slurm``: the same jobs in chunks of ``chunk_size``, one SLURM array task per chunk
(submitit), so that the per-task start-up (Python, imports, loading the compiled loop: a few seconds) stays
small against the task's work.  ``cluster: local`` runs the chunks as local processes (what the tests use).

They run the closed-loop jobs of replication.simulate, not an arbitrary task function.
"""

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from hydra.core.utils import JobReturn, JobStatus
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, open_dict

log = logging.getLogger(__name__)


@dataclass
class BatchLauncherConf:
    _target_: str = "hydra_plugins.replication_launcher.batch_launcher.BatchLauncher"
    workers: int = 2  # threads (the compiled loop releases the GIL)
    progress: bool = True


@dataclass
class BatchSlurmLauncherConf:
    _target_: str = "hydra_plugins.replication_launcher.batch_launcher.BatchSlurmLauncher"
    chunk_size: int = 500  # jobs per array task (about 10-30 s of simulation at the default step)
    cluster: str = "slurm"  # slurm | local (chunks as local processes) | debug (in this process)
    workers: int = 2  # threads per task (= cpus_per_task)
    submitit_folder: str = "${hydra.sweep.dir}/.submitit/%j"
    timeout_min: int = 60
    cpus_per_task: int = 2
    mem_gb: int = 4
    partition: str | None = None
    account: str | None = None
    array_parallelism: int = 64
    setup: list = field(default_factory=list)


ConfigStore.instance().store(group="hydra/launcher", name="batch", node=BatchLauncherConf, provider="replication")
ConfigStore.instance().store(
    group="hydra/launcher", name="batch_slurm", node=BatchSlurmLauncherConf, provider="replication"
)


class ReplicationLauncher(Launcher):
    """Base of the project's launchers: composes each job with the fast composer, names its folder as Hydra."""

    def __init__(self, **kwargs: Any) -> None:
        self.config: DictConfig | None = None
        self.hydra_context: HydraContext | None = None
        self.params = kwargs

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.config, self.hydra_context = config, hydra_context

    def _jobs(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int):
        """(folder, config or its composition error, overrides) per job, with Hydra's folder naming."""
        from hydra._internal.config_loader_impl import get_overrides_dirname
        from hydra.core.override_parser.overrides_parser import OverridesParser

        from replication.running.sweep import compose_jobs

        assert self.config is not None
        hc = self.config.hydra
        sweep_dir = Path(str(hc.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        raw_subdir = OmegaConf.to_container(hc.sweep, resolve=False)["subdir"]
        od = hc.job.config.override_dirname
        parser = OverridesParser.create()
        index = {tuple(o): initial_job_idx + i for i, o in enumerate(job_overrides)}

        def out_of(cfg, overrides) -> Path:
            name = get_overrides_dirname(
                parser.parse_overrides(list(overrides)), list(od.exclude_keys), od.item_sep, od.kv_sep
            )
            if isinstance(cfg, BaseException):
                return sweep_dir / (name or f"job{index[tuple(overrides)]}")
            with open_dict(cfg):  # resolve hydra.sweep.subdir for this job as Hydra would
                cfg["hydra"] = {
                    "job": {"override_dirname": name, "num": index[tuple(overrides)]},
                    "sweep": {"subdir": str(raw_subdir).replace("${hydra:", "${hydra.")},
                }
                sub = str(cfg.hydra.sweep.subdir)
                del cfg["hydra"]
            return sweep_dir / sub

        jobs = compose_jobs([list(o) for o in job_overrides], out_of)
        seen: dict[Path, list[str]] = {}
        for out, _, o in jobs:  # two jobs, one folder: one result would silently replace the other
            if out in seen:
                raise SystemExit(
                    f"jobs {' '.join(seen[out])!r} and {' '.join(o)!r} would both write to {out}; "
                    "make hydra.sweep.subdir unique, e.g. hydra.sweep.subdir='${hydra:job.override_dirname}'"
                )
            seen[out] = o
        return sweep_dir, jobs

    def _returns(self, jobs) -> list[JobReturn]:
        assert self.config is not None
        return [
            JobReturn(
                overrides=list(o),
                cfg=c if isinstance(c, DictConfig) else None,
                working_dir=str(out),
                task_name=str(self.config.hydra.job.name),
                status=JobStatus.COMPLETED,
                _return_value=None,
            )
            for out, c, o in jobs
        ]


FAILED_JOBS_EXIT = 3  # exit status of a sweep in which some jobs failed (each has its failed.json)


def _finish(outcomes, sweep_dir, returns):
    """Print the sweep's summary; exit with status 3 if any job failed (0 otherwise)."""
    from replication.running.sweep import summary

    print(summary(outcomes, sweep_dir), flush=True)
    if any(not o.ok for o in outcomes):
        raise SystemExit(FAILED_JOBS_EXIT)
    return returns


class BatchLauncher(ReplicationLauncher):
    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        from replication.running.sweep import run_jobs

        sweep_dir, jobs = self._jobs(job_overrides, initial_job_idx)
        log.info(f"batch launcher: {len(jobs)} jobs in this process on {self.params['workers']} threads -> {sweep_dir}")
        outcomes = run_jobs(jobs, int(self.params["workers"]), bool(self.params["progress"]))
        return _finish(outcomes, sweep_dir, self._returns(jobs))


class BatchSlurmLauncher(ReplicationLauncher):
    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        import submitit

        from replication.running.sweep import Outcome, run_chunk

        sweep_dir, jobs = self._jobs(job_overrides, initial_job_idx)
        p = self.params
        specs = [(str(out), list(o)) for out, _, o in jobs]
        n = int(p["chunk_size"])
        chunks = [specs[i : i + n] for i in range(0, len(specs), n)]
        ex = submitit.AutoExecutor(
            folder=str(p["submitit_folder"]), cluster=None if p["cluster"] == "slurm" else p["cluster"]
        )
        kw = {"timeout_min": p["timeout_min"], "cpus_per_task": p["cpus_per_task"], "mem_gb": p["mem_gb"]}
        if p["cluster"] == "slurm":
            kw.update(
                slurm_partition=p["partition"],
                slurm_account=p["account"],
                slurm_array_parallelism=p["array_parallelism"],
                slurm_setup=list(p["setup"]),
            )
        ex.update_parameters(**{k: v for k, v in kw.items() if v is not None})
        log.info(f"batch_slurm launcher: {len(jobs)} jobs in {len(chunks)} array tasks of <= {n} -> {sweep_dir}")
        tasks = ex.map_array(run_chunk, chunks, [int(p["workers"])] * len(chunks))
        outcomes = []
        for task, chunk in zip(tasks, chunks):
            outcomes += [Outcome(Path(f), ok, err) for (f, _), (ok, err) in zip(chunk, task.result())]
        return _finish(outcomes, sweep_dir, self._returns(jobs))
