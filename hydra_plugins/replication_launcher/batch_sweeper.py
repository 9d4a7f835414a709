"""``hydra/sweeper=batch`` (the default, conf/config.yaml): the jobs of a sweep as Hydra's basic sweeper
forms them (the cartesian product of every swept key's values, in the order the keys are given, the last
setting of a key winning; ``hydra.sweeper.params`` first, then the command line), written on Hydra's
public Sweeper interface.  Unlike the basic sweeper it does not compose every job up front (about 0.1 s
each, two minutes for the Monte Carlo study's 1,620 jobs, and the whole sweep aborted at the first job
that does not compose): with the project's launchers (hydra/launcher=batch, batch_slurm) each job is
composed there, and a job that does not compose becomes that job's failed.json while the others run; with
another launcher each batch is checked with the fast composer of replication/running/compose.py.  Before
the first job, replication.running.sweep.plan_sweep checks the sweep (one study per sweep, a usable folder,
at most ``max_jobs`` jobs unless asked for) and gives a study run with overrides of its own its own folder.

What was asked is recorded before the first job: ``<sweep dir>/jobs.json`` (engine/result.py
write_sweep_record), which summarize and aggregate check the folder against.  Whatever the launcher, the
sweep's exit status says what happened (README): 3 if a job failed (diverged, or did not compose), 2 if
every job was refused; Hydra's own launchers (joblib, submitit) learn it from each job's return value."""

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from hydra.core.config_store import ConfigStore
from hydra.core.plugins import Plugins
from hydra.errors import HydraException
from hydra.plugins.sweeper import Sweeper
from omegaconf import OmegaConf


@dataclass
class BatchSweeperConf:
    _target_: str = "hydra_plugins.replication_launcher.batch_sweeper.BatchSweeper"
    max_batch_size: Optional[int] = None  # noqa: UP045  (Hydra's plugin scan needs runtime annotations)
    params: Optional[dict] = None  # noqa: UP045
    max_jobs: int = 10_000  # more jobs (hours, GBs) run only when asked for: the refusal gives count and disk need


ConfigStore.instance().store(group="hydra/sweeper", name="batch", node=BatchSweeperConf, provider="replication")


def job_lists(overrides) -> list[list[str]]:
    """The jobs of parsed sweep overrides, as Hydra's basic sweeper lists them: one ``key=value`` list per
    combination of the swept keys' values (a key set twice keeps its first place and its last values)."""
    values: dict[str, list[str]] = {}
    for o in overrides:
        key = o.get_key_element()
        if not o.is_sweep_override():
            values[key] = [f"{key}={o.get_value_element_as_str()}"]
        elif o.is_discrete_sweep():
            values[key] = [f"{key}={v}" for v in o.sweep_string_iterator()]
        else:
            raise HydraException(f"{o.input_line}: an interval sweep has no list of values to run")
    return [list(job) for job in itertools.product(*values.values())]


class BatchSweeper(Sweeper):
    def __init__(self, max_batch_size=None, params=None, max_jobs: int = BatchSweeperConf.max_jobs):
        super().__init__()
        self.max_batch_size, self.params, self.max_jobs = max_batch_size, dict(params or {}), max_jobs
        self.config = self.launcher = self.hydra_context = None

    def setup(self, *, hydra_context, task_function, config) -> None:
        self.hydra_context, self.config = hydra_context, config
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=hydra_context, task_function=task_function, config=config
        )

    def sweep(self, arguments: list[str]):
        from hydra.core.override_parser.overrides_parser import OverridesParser

        from replication.engine.result import write_sweep_record
        from replication.running.sweep import plan_sweep

        assert self.config is not None and self.hydra_context is not None and self.launcher is not None
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        own = [f"{k}={v}" for k, v in self.params.items()]
        every = parser.parse_overrides([*own, *arguments])
        launch = plan_sweep(self.config, list(arguments), every, int(self.max_jobs), parser)
        jobs = job_lists(parser.parse_overrides([*own, *launch]))
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")  # what Hydra's sweepers record of the sweep
        study = self.config.hydra.runtime.choices.get("study")
        write_sweep_record(sweep_dir, jobs, arguments, study, dict(self.params) if study else None)
        size = self.max_batch_size if self.max_batch_size not in (None, -1) else max(1, len(jobs))
        returns, first = [], 0
        for batch in (jobs[i : i + size] for i in range(0, len(jobs), size)):
            self.validate_batch_is_legal(batch)
            results = self.launcher.launch(batch, initial_job_idx=first)
            for r in results:
                _ = r.return_value  # a job that raised raises here, as under the basic sweeper
            first += len(batch)
            returns.append(results)
        from hydra_plugins.replication_launcher.batch_launcher import ReplicationLauncher, finish_returns

        if not isinstance(self.launcher, ReplicationLauncher):  # the project's launchers end the sweep themselves
            finish_returns([r for batch in returns for r in batch], sweep_dir)
        return returns

    def validate_batch_is_legal(self, batch) -> None:
        from hydra_plugins.replication_launcher.batch_launcher import ReplicationLauncher
        from replication.running.compose import compose_all

        if isinstance(self.launcher, ReplicationLauncher):
            return
        for overrides in batch:  # raises the composition error, as the basic sweeper would
            compose_all([list(overrides)])
