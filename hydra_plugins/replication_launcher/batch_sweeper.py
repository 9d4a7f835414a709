"""``hydra/sweeper=batch`` (the default, conf/config.yaml): Hydra's basic sweeper, except for its up-front
check of every job.  The basic sweeper composes each job once before launching it (about 0.1 s each,
two minutes for the Monte Carlo study's 1,620 jobs) and aborts the whole sweep at the first job that does
not compose.  Here the check uses the fast composer of replication/compose.py, and with the project's
launchers (hydra/launcher=batch, batch_slurm) it is left to them: each job is composed there, and a job
that does not compose becomes that job's failed.json while the others run.  Before the first job,
replication.running.sweep.plan_sweep checks the sweep (one study per sweep, a usable folder, at most
``max_jobs`` jobs unless asked for) and gives a study run with overrides of its own its own folder.

What was asked is recorded before the first job: ``<sweep dir>/jobs.json`` (engine/result.py
write_sweep_record), which summarize and aggregate check the folder against.  Whatever the launcher, the
sweep's exit status says what happened (README): 3 if a job failed (diverged, or did not compose), 2 if
every job was refused; Hydra's own launchers (joblib, submitit) learn it from each job's return value."""

from dataclasses import dataclass
from typing import Optional

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore


@dataclass
class BatchSweeperConf:
    _target_: str = "hydra_plugins.replication_launcher.batch_sweeper.BatchSweeper"
    max_batch_size: Optional[int] = None  # noqa: UP045  (Hydra's plugin scan needs runtime annotations)
    params: Optional[dict] = None  # noqa: UP045
    max_jobs: int = 10_000  # more jobs (hours, GBs) run only when asked for: the refusal gives count and disk need


ConfigStore.instance().store(group="hydra/sweeper", name="batch", node=BatchSweeperConf, provider="replication")


class BatchSweeper(BasicSweeper):
    def __init__(self, max_batch_size, params=None, max_jobs: int = BatchSweeperConf.max_jobs):
        super().__init__(max_batch_size, params)
        self.max_jobs = max_jobs

    def sweep(self, arguments: list[str]):
        from hydra.core.override_parser.overrides_parser import OverridesParser

        from replication.engine.result import write_sweep_record
        from replication.running.sweep import plan_sweep

        assert self.config is not None and self.hydra_context is not None
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        every = parser.parse_overrides([*self._parse_config(), *arguments])
        launch = plan_sweep(self.config, list(arguments), every, int(self.max_jobs), parser)
        (jobs,) = self.split_arguments(parser.parse_overrides([*self._parse_config(), *launch]), None)
        study = self.config.hydra.runtime.choices.get("study")
        write_sweep_record(self.config.hydra.sweep.dir, jobs, arguments, study, dict(self.params) if study else None)
        returns = super().sweep(launch)
        from hydra_plugins.replication_launcher.batch_launcher import ReplicationLauncher, finish_returns

        if not isinstance(self.launcher, ReplicationLauncher):  # the project's launchers end the sweep themselves
            finish_returns([r for batch in returns for r in batch], self.config.hydra.sweep.dir)
        return returns

    def validate_batch_is_legal(self, batch) -> None:
        from hydra_plugins.replication_launcher.batch_launcher import ReplicationLauncher
        from replication.running.compose import compose_all

        if isinstance(self.launcher, ReplicationLauncher):
            return
        for overrides in batch:  # raises the composition error, as the basic sweeper would
            compose_all([list(overrides)])
