"""Hydra launchers of this project for ``python -m replication simulate -m ...`` sweeps.

``hydra/launcher=batch`` (the default, conf/config.yaml): all jobs of a sweep in this process on the
compiled batch runner's threads (replication/running/sweep.py), writing per job what the joblib launcher's jobs
write; a progress line and an end summary.  Milliseconds of overhead per job instead of about 70 ms.
Exit status: 0 if every job succeeded, 3 if some failed (each has its failed.json; the others ran).

``hydra/launcher=batch_slurm``: the same jobs in chunks of ``chunk_size``, one SLURM array task per chunk
(submitit), so that the per-task start-up (Python, imports, loading the compiled loop: a few seconds) stays
small against the task's work.  ``cluster: local`` runs the chunks as local processes (what the tests use).

They run the closed-loop jobs of replication.simulate, not an arbitrary task function.
"""

import logging
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from hydra.core.utils import JobReturn, JobStatus
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig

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
        """(the sweep (replication.running.sweep.Sweep), (folder, config or its composition error,
        overrides) per job as they are composed), with Hydra's folder naming and job numbers; refused in one
        line if the launcher's settings or the sweep folder are not usable."""
        from replication.outputs import require_writable
        from replication.running.compose import short_name
        from replication.running.errors import refuse
        from replication.running.jobs import Sweep, compose_jobs
        from replication.running.sweep import shared_folder
        from replication.schema import ConfigError

        assert self.config is not None
        for key in ("workers", "chunk_size"):
            if key in self.params and not (isinstance(self.params[key], int) and self.params[key] >= 1):
                refuse(
                    f"config key 'hydra.launcher.{key}' = {self.params[key]!r} is not allowed: must be an integer >= 1"
                )
        try:
            sweep = Sweep.of(self.config, require_writable(str(self.config.hydra.sweep.dir), "hydra.sweep.dir"))
        except ConfigError as exc:
            refuse(str(exc))
        jobs = [(initial_job_idx + i, list(o)) for i, o in enumerate(job_overrides)]
        if len(jobs) > 10_000:
            print(f"[batch] naming the folders of {len(jobs):,} jobs (about {len(jobs) / 2500:.0f} s)", file=sys.stderr)
        # Two jobs, one folder: stopped before the first job runs.  Folders named by override_dirname differ
        # when it differs (checked here at once); other namings are resolved job by job first.
        if "override_dirname" in sweep.subdir:
            seen: dict[str, list[str]] = {}
            for _, o in jobs:
                if (name := sweep.dirname(o)) in seen:
                    refuse(shared_folder(seen[name], o, sweep.dir / short_name(name)))
                seen[name] = o
        else:
            for _ in compose_jobs(jobs, sweep):
                pass
        return sweep, compose_jobs(jobs, sweep)

    def _returns(self, outcomes) -> list[JobReturn]:
        """What Hydra's sweeper expects back: one completed JobReturn per job (the configs are not kept)."""
        assert self.config is not None
        return [
            JobReturn(
                overrides=list(o.overrides),
                working_dir=str(o.out),
                task_name=str(self.config.hydra.job.name),
                status=JobStatus.COMPLETED,
                _return_value=None,
            )
            for o in outcomes
        ]


FAILED_JOBS_EXIT = 3  # exit status of a sweep in which some jobs failed (each has its failed.json)
REFUSED_EXIT = 2  # exit status of a sweep whose every job was refused (bad input: nothing ran)


def finish_returns(returns: Sequence[JobReturn], sweep_dir) -> None:
    """The end of a sweep of Hydra's own launchers (joblib, submitit): the summary of its jobs, each job's
    outcome its return value (replication/running/simulate.py job), and the exit status: 3 if a job
    failed, 2 if every job was refused (a job folder that is a table cell's), 0 otherwise."""
    from replication.running.sweep import Outcome, summary

    outcomes, refused = [], 0
    for r in returns:
        got = r.return_value if isinstance(r.return_value, dict) else {}
        status = got.get("status", "failed")
        refused += status == "refused"
        error = got.get("error", "" if status == "ok" else "NoOutcome")
        outcomes.append(
            Outcome(
                Path(got.get("out", r.working_dir or "")),
                status == "ok",
                error,
                got.get("reason", ""),
                list(r.overrides or []),
            )
        )
    print(summary(outcomes, sweep_dir), flush=True)
    if outcomes and refused == len(outcomes):
        raise SystemExit(REFUSED_EXIT)
    if any(not o.ok for o in outcomes):
        raise SystemExit(FAILED_JOBS_EXIT)


def _finish(launcher: ReplicationLauncher, outcomes, sweep_dir) -> list[JobReturn]:
    """Print the sweep's summary; exit with status 3 if any job failed (0 otherwise)."""
    from replication.running.sweep import summary

    print(summary(outcomes, sweep_dir), flush=True)
    if any(not o.ok for o in outcomes):
        raise SystemExit(FAILED_JOBS_EXIT)
    return launcher._returns(outcomes)


class BatchLauncher(ReplicationLauncher):
    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        from replication.running.sweep import run_jobs

        sweep, jobs = self._jobs(job_overrides, initial_job_idx)
        n = len(job_overrides)
        log.info(f"batch launcher: {n} jobs in this process on {self.params['workers']} threads -> {sweep.dir}")
        outcomes = run_jobs(jobs, n, int(self.params["workers"]), bool(self.params["progress"]))
        return _finish(self, outcomes, sweep.dir)


class BatchSlurmLauncher(ReplicationLauncher):
    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        import submitit

        from replication.running.jobs import run_chunk
        from replication.running.sweep import Outcome

        sweep, jobs = self._jobs(job_overrides, initial_job_idx)
        p = self.params
        specs = [(str(out), list(o)) for out, _, o in jobs]  # every folder named (and checked) here, once
        numbered = [(initial_job_idx + i, list(o)) for i, o in enumerate(job_overrides)]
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
        log.info(f"batch_slurm launcher: {len(specs)} jobs in {len(chunks)} array tasks of <= {n} -> {sweep.dir}")
        job_chunks = [numbered[i : i + n] for i in range(0, len(numbered), n)]
        tasks = ex.map_array(run_chunk, [sweep] * len(chunks), job_chunks, [int(p["workers"])] * len(chunks))
        outcomes = []
        for task, chunk in zip(tasks, chunks):
            outcomes += [Outcome(Path(f), ok, err, overrides=o) for (f, o), (ok, err) in zip(chunk, task.result())]
        return _finish(self, outcomes, sweep.dir)
