"""A sweep's jobs composed and named as Hydra's launchers do it, for the project's launchers
(hydra_plugins/replication_launcher: batch in this process, batch_slurm per array task): ``Sweep`` holds
what names a job's folder and composes it, ``compose_jobs`` yields them one at a time for
``sweep.run_jobs``."""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from ..layout import CONF_DIR
from ..schema import ConfigError
from .sweep import is_table_cell, parse_override, run_jobs, shared_folder, table_cell_message

# hydra.sweep.subdir may read these two of Hydra's job values without Hydra's job context (Sweep.compose)
_JOB_VALUES = {"job.num", "job.override_dirname"}
_HYDRA_REF = re.compile(r"\$\{hydra[.:]([\w.]+)")


@cache
def _conf_reads_hydra() -> bool:
    """Whether a run's values in conf/ read Hydra's job context (``${hydra:...}`` outside a hydra node)."""
    import yaml

    for f in sorted(CONF_DIR.rglob("*.yaml")):
        rel = f.relative_to(CONF_DIR)
        if rel.parts[0] == "hydra":
            continue
        text = f.read_text()
        data = yaml.safe_load(text) or {}
        if isinstance(data, dict) and (len(rel.parts) == 1 or "# @package _global_" in text):  # at the root
            data.pop("hydra", None)
        if "${hydra:" in str(data):
            return True
    return False


@dataclass(frozen=True)
class Sweep:
    """How a sweep's jobs are composed and named, as Hydra's launchers do it: each job's folder is
    ``dir / subdir`` resolved for that job (its number, ``hydra.job.override_dirname`` of its overrides),
    and a job whose values read Hydra's job context (``seed=${hydra:job.num}``; a subdir reading other job
    values than those two) is composed with Hydra's config of that job, set as Hydra's job context
    (``HydraConfig``) as Hydra's own launchers do, and resolved in it at once.  The others skip that
    (a composition of Hydra's config and two copies of it per job, more than the job's own composition).
    Picklable: batch_slurm's array tasks compose their jobs again."""

    dir: Path
    subdir: str  # hydra.sweep.subdir, unresolved
    hydra_overrides: tuple[str, ...] = ()  # the sweep's own hydra.* and hydra/ overrides
    exclude_keys: tuple[str, ...] = ()
    item_sep: str = ","
    kv_sep: str = "="
    job_name: str = "app"  # hydra.job.name (Hydra's, from the command that started the sweep)

    @classmethod
    def of(cls, config, sweep_dir: Path | None = None) -> Sweep:
        """The sweep of a launcher's composed config (``sweep_dir``: its folder, if already resolved)."""
        from omegaconf import OmegaConf

        hc = config.hydra
        od = hc.job.config.override_dirname
        raw = lambda node: OmegaConf.to_container(node, resolve=False)  # noqa: E731  (${hydra.job.num} stays text)
        return cls(
            Path(sweep_dir if sweep_dir is not None else str(hc.sweep.dir)),
            str(raw(hc.sweep)["subdir"]),
            tuple(raw(hc.overrides.hydra)),
            tuple(od.exclude_keys),
            str(od.item_sep),
            str(od.kv_sep),
            str(hc.job.name),
        )

    def dirname(self, overrides: list[str]) -> str:
        """``hydra.job.override_dirname`` of a job with these overrides."""
        from .compose import override_dirname

        task = [o for o in map(parse_override, overrides) if not o.is_hydra_override()]
        return override_dirname(task, list(self.exclude_keys), self.item_sep, self.kv_sep)

    def needs_context(self, overrides: list[str]) -> bool:
        """Whether composing this job needs Hydra's config of the job (see the class)."""
        return (
            bool(set(_HYDRA_REF.findall(self.subdir)) - _JOB_VALUES)
            or any("${hydra:" in str(o.value()) for o in map(parse_override, overrides) if not o.is_hydra_override())
            or _conf_reads_hydra()
        )

    def compose(self, num: int, overrides: list[str]):
        """(the job's config, as Hydra's launchers hand it to a job: without its hydra node; its folder)."""
        from hydra.core.hydra_config import HydraConfig
        from hydra.types import RunMode
        from omegaconf import OmegaConf, open_dict
        from omegaconf.errors import OmegaConfBaseException

        from .compose import compose_all

        if self.needs_context(overrides):
            cfg = compose_all([[*self.hydra_overrides, *overrides]], return_hydra_config=True)[0]
            with open_dict(cfg):
                cfg.hydra.job.name, cfg.hydra.job.num, cfg.hydra.job.id = self.job_name, num, f"{self.job_name}_{num}"
                cfg.hydra.mode = RunMode.MULTIRUN
            HydraConfig.instance().set_config(cfg)  # what ${hydra:...} reads
            sub = str(cfg.hydra.sweep.subdir)
            with open_dict(cfg):
                del cfg["hydra"]
            try:  # now, in this job's context (the next job's replaces it)
                OmegaConf.resolve(cfg)
            except OmegaConfBaseException:  # a bad value: the validation of the job names it
                pass
            return cfg, self.dir / sub
        cfg = compose_all([list(overrides)])[0]
        with open_dict(cfg):  # hydra.sweep.subdir resolved beside the job's values, with its two job values
            cfg["hydra"] = {
                "job": {"override_dirname": self.dirname(overrides), "num": num},
                "sweep": {"subdir": self.subdir.replace("${hydra:", "${hydra.")},
            }
            sub = str(cfg.hydra.sweep.subdir)
            del cfg["hydra"]
        return cfg, self.dir / sub

    def fallback(self, num: int, overrides: list[str]) -> Path:
        """The folder of a job that does not compose: named by its overrides alone."""
        from .compose import short_name

        return self.dir / short_name(self.dirname(overrides) or f"job{num}")


def compose_jobs(jobs: Iterable[tuple[int, list[str]]], sweep: Sweep) -> Iterator[tuple[Path, object, list[str]]]:
    """(folder, config or composition error, task overrides) per job (its number, its overrides), one job
    at a time (Sweep.compose).  A job that does not compose, or whose folder name does not resolve, keeps
    its exception: it becomes failed.json.  Two jobs that would share a folder stop the sweep before the
    second one runs."""
    seen: dict[Path, list[str]] = {}
    for num, overrides in jobs:
        try:
            cfg, out = sweep.compose(num, list(overrides))
            if not out.resolve().is_relative_to(sweep.dir.resolve()):  # this job fails, named
                raise ConfigError(
                    f"the job's folder {out} is outside hydra.sweep.dir = {sweep.dir} (hydra.sweep.subdir = "
                    f"'{sweep.subdir}'; run_name or the subdir climbs out with '..'): name a folder inside it"
                )
        except Exception as exc:  # Hydra's and OmegaConf's errors have no common base class
            cfg, out = exc, sweep.fallback(num, list(overrides))
        if out in seen:  # one result would silently replace the other
            raise ConfigError(shared_folder(seen[out], overrides, out))
        if is_table_cell(out):  # it would replace the cell's result: only the table runner writes there
            raise ConfigError(table_cell_message(out, overrides))
        seen[out] = list(overrides)
        yield out, cfg, [o for o in overrides if not o.startswith(("hydra.", "hydra/"))]


def run_chunk(sweep: Sweep, jobs: list[tuple[int, list[str]]], workers: int = 1) -> list[tuple[bool, str]]:
    """One array task of ``hydra/launcher=batch_slurm``: jobs given as (number, overrides); (ok, error) each."""
    return [(o.ok, o.error) for o in run_jobs(compose_jobs(jobs, sweep), len(jobs), workers, progress=False)]
