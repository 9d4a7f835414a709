"""A sweep's jobs in one process: what ``hydra/launcher=batch`` (and ``batch_slurm`` per array task) runs.

Each job is (output folder, overrides).  The jobs are composed and named as Hydra's launchers do (jobs.py) and
validated one after the other in the main thread while the threads simulate the earlier ones, so memory
stays flat and Ctrl-C stops within a run at any number of jobs; a job whose composition or validation
fails gets its ``failed.json`` at once.  The valid ones run on ``workers`` threads (the compiled loop
releases the GIL); each writes, as soon as it finishes, exactly what a job of the joblib launcher writes
(``simulate.main``): ``result.npz`` with the job's overrides in its config, or ``failed.json`` with the
reason, replacing that job's earlier outcome (nothing is deleted up front, so an interrupted rerun keeps
every earlier result).  A progress line is shown while it runs and a summary at the end.
"""

from __future__ import annotations

import json
import math
import os
import threading
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cache, lru_cache
from pathlib import Path

from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult
from ..layout import CONF_DIR
from ..outputs import write_text


@dataclass
class Outcome:
    out: Path
    ok: bool
    error: str = ""
    reason: str = ""
    overrides: list[str] = field(default_factory=list)


def swept(overrides: list[str], cfg=None) -> dict:
    """What a job's overrides set, read from the job's composed config ``cfg`` (what the aggregation of its
    study reads; no value is parsed back from an override string): {key: {"value": the key's value in the
    config (a config group's option by name), "default": its value without the overrides, "unit", "label":
    from the parameter's declaration}} (default, unit and label where they exist; those of a law's or
    path's key are the job's law's or path's).  Without a config (a job that does not compose) each value
    is the override's text, as given."""
    from omegaconf import DictConfig, ListConfig, OmegaConf

    from ..engine.keys import field_of
    from .compose import Composer

    composed = isinstance(cfg, DictConfig)
    laws, path = ("theorem1", "ptnftsmc"), "circle"
    if composed:
        laws = (str(cfg.controller.kinematic.law), str(cfg.controller.dynamic.law))
        path = str(cfg.trajectory.name)
    out = {}
    for o in map(parse_override, overrides):
        if o.is_hydra_override() or o.is_delete():
            continue
        key = o.key_or_group
        if not composed or Composer.is_group(o):  # a group's option is a name; no config: the text given
            value = o.get_value_element_as_str()
        else:
            v = OmegaConf.select(cfg, key, throw_on_missing=False)
            value = OmegaConf.to_container(v, resolve=True) if isinstance(v, (DictConfig, ListConfig)) else v
        entry = {"value": value}
        d = OmegaConf.select(_base(), key, default=None, throw_on_missing=False)
        if d is not None and not isinstance(d, (DictConfig, ListConfig)):
            entry["default"] = d
        f = field_of(key, laws, path)
        if f is not None:
            entry.update(unit=f.metadata.get("unit", ""), label=f.metadata.get("label") or f.name)
        out[key] = entry
    return out


@lru_cache(maxsize=10_000)  # bounded: a sweep of many distinct values (seed=range(...)) repeats none
def parse_override(line: str):
    """One override line parsed for its key and kind (cached: a sweep repeats its lines)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    (o,) = OverridesParser.create().parse_overrides([line])
    return o


@cache
def _base():
    """The configuration without overrides (what a swept key's default is read from)."""
    from .compose import compose_all

    return compose_all([[]])[0]


def write_result(out: Path, res: SimResult, overrides: list[str], values: dict) -> Path:
    """result.npz of one job: the job's overrides and what they set (``swept``) recorded in its config.
    It replaces an earlier result atomically; an earlier failed.json goes only once it is in place."""
    res.config["overrides"] = list(overrides)
    res.config["swept"] = values
    path = res.save(Path(out) / "result.npz")
    (Path(out) / "failed.json").unlink(missing_ok=True)
    return path


def swept_or_none(overrides: list[str], cfg=None) -> dict:
    """swept(), or {} for overrides that do not even parse (the job's failure says why)."""
    try:
        return swept(overrides, cfg)
    except Exception:
        return {}


def write_failure(out: Path, exc: BaseException, overrides: list[str], values: dict) -> Path:
    """failed.json of one job: the error type, its message, the job's overrides and what they set.  An
    earlier result of the job goes first (a kill in between leaves a job without outcome, never a stale one)."""
    reason = {
        "status": "failed",
        "error": type(exc).__name__,
        "reason": str(exc),
        "overrides": list(overrides),
        "swept": values,
    }
    (Path(out) / "result.npz").unlink(missing_ok=True)
    return write_text(Path(out) / "failed.json", json.dumps(reason, indent=1) + "\n")


def result_bytes(params: RunParams) -> int:
    """About how large the result file of a run is: every recorded signal in float64, plus its config."""
    from ..model.state import N_OUT, N_STATE

    records = int(params.duration / params.sim.record_dt) + 1
    return records * (1 + N_STATE + N_OUT) * 8 + 20_000


def run_jobs(
    jobs: Iterable[tuple[Path, object, list[str]]], total: int, workers: int = 2, progress: bool = True
) -> list[Outcome]:
    """Run jobs (output folder, composed config or the exception its composition raised, overrides) as
    ``jobs`` yields them: each is validated in this thread (a job that does not compose or validate gets
    its failed.json at once), simulated on ``workers`` threads and written as soon as it finishes.  A
    rerun deletes nothing up front: each job's files are replaced when that job is done."""
    from ..engine.simulation import SimulationDiverged
    from .batch import Progress, stream
    from .errors import job_error, one_line

    outcomes: dict[int, Outcome] = {}  # by job index: the outcomes in the jobs' order
    bar = Progress(total, progress)

    def tasks():
        for i, (out, cfg, overrides) in enumerate(jobs):
            out = Path(out)
            try:
                if isinstance(cfg, BaseException):  # a key the job's path or controller lacks: as with +key
                    raise job_error(cfg, overrides)
                values = swept_or_none(overrides, cfg)  # here, in the main thread (composition is not thread-safe)
                params = RunParams.from_cfg(cfg)
            except Exception as exc:  # composition or validation: this job fails, the sweep goes on
                write_failure(
                    out, exc, overrides, swept_or_none(overrides, None if isinstance(cfg, BaseException) else cfg)
                )
                outcomes[i] = Outcome(out, False, type(exc).__name__, one_line(exc), overrides)
                bar.update(False)
                continue
            yield params, str(cfg.get("run_name", "")), (i, out, overrides, values)

    lock = threading.Lock()

    def done(context, res) -> None:  # in the worker thread, as each run finishes
        i, out, overrides, values = context
        if isinstance(res, SimulationDiverged):
            write_failure(out, res, overrides, values)
            o = Outcome(out, False, type(res).__name__, str(res), overrides)
        else:
            write_result(out, res, overrides, values)
            o = Outcome(out, True, overrides=overrides)
        with lock:
            outcomes[i] = o
        bar.update(o.ok)

    with bar:
        stream(tasks(), workers, keep_going=True, on_result=done)
    return [outcomes[i] for i in sorted(outcomes)]


def summary(outcomes: list[Outcome], where: str | Path) -> str:
    """Counts of ok and failed jobs, the failures grouped by error type with one example each."""
    failed = [o for o in outcomes if not o.ok]
    lines = [
        f"[batch] {len(outcomes)} jobs: {len(outcomes) - len(failed)} ok, {len(failed)} failed; outputs in {where}"
    ]
    for err, n in Counter(o.error for o in failed).most_common():
        ex = next(o for o in failed if o.error == err)
        lines.append(f"[batch]   {n} x {err}, e.g. {ex.out.name}: {ex.reason[:160]}")
    return "\n".join(lines)


def shared_folder(a: list[str], b: list[str], out: Path) -> str:
    """The message of two jobs that would write to one folder (one result would replace the other)."""
    return (
        f"jobs {' '.join(a)!r} and {' '.join(b)!r} would both write to {out}; make hydra.sweep.subdir unique, "
        "e.g. hydra.sweep.subdir='${hydra:job.override_dirname}'"
    )


@cache
def _cell_names() -> frozenset[str]:
    """The folder names of the table runner's cells: every path, controller, speed level and NESO setting."""
    from ..engine.result import run_name
    from ..layout import controllers, paths, speeds

    return frozenset(
        run_name(p, c, v, n) for p in paths() for c in controllers() for v in speeds(p) for n in (False, True)
    )


@lru_cache(maxsize=8)
def _table_roots(cwd: str) -> frozenset[Path]:
    """The table cells' folder from the working folder ``cwd`` and the repository's, resolved: conf/config.yaml
    parsed once per working folder rather than twice for every job of a sweep."""
    from ..engine.result import table_root
    from ..layout import ROOT

    return frozenset({(Path(cwd) / table_root()).resolve(), (ROOT / table_root()).resolve()})


def is_table_cell(folder: str | Path) -> bool:
    """Whether ``folder`` is a table cell's folder (``results/runs/<cell>``, the working folder's or the
    repository's), which only the table runner writes (Tables 3-8 and Figures 4-18 read it)."""
    folder = Path(folder).resolve()
    return folder.parent in _table_roots(os.getcwd()) and folder.name in _cell_names()


def table_cell_message(folder: Path, overrides: list[str]) -> str:
    """Why a sweep job may not write to a table cell's folder, and what to do instead."""
    return (
        f"the sweep job {' '.join(overrides) or '(no overrides)'} would write to {folder}, a table cell of the "
        "default reading that only `python -m replication batch` writes (its result would be replaced): "
        "give the sweep a folder of its own, e.g. hydra.sweep.dir=results/mine"
    )


OWN_SWEEP_GROUPS = ("study", "experiment")  # config groups whose options carry their own sweep


def plan_sweep(config, arguments: list[str], overrides: list, max_jobs: int, parser=None) -> list[str]:
    """The checks of a sweep before its first job, and the arguments to launch it with.

    ``config`` is the sweep's composed config, ``arguments`` the command line's overrides, ``overrides``
    every sweep parameter parsed (the study's and the command line's), ``parser`` the sweeper's override
    parser (with its config loader: ``+study=glob(e*)`` lists the studies it matches).  Refused in one line
    (exit 2): a sweep over studies or experiments (each carries its own sweep), an empty or unwritable sweep folder,
    out_dir disagreeing with hydra.sweep.dir, more than ``max_jobs`` jobs (the count and the disk they
    need are printed).  A study run with overrides of its own goes to its own folder, named by them
    (``results/ablations/<study>+<overrides>``), never into the folder that make reads (refused if
    hydra.sweep.dir names it)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from omegaconf import OmegaConf, open_dict

    from ..layout import study_folder
    from ..outputs import require_writable
    from .compose import short_name
    from .errors import refuse

    given = (parser or OverridesParser.create()).parse_overrides(list(arguments))
    for o in given:
        if o.key_or_group in OWN_SWEEP_GROUPS and o.is_sweep_override():
            refuse(
                f"{o.input_line}: one {o.key_or_group} per sweep (each carries its own sweep); run "
                + " and ".join(f"`-m +{o.key_or_group}={v}`" for v in o.sweep_string_iterator())
                + (" one after the other (make studies runs them all)" if o.key_or_group == "study" else "")
            )
    hc = config.hydra
    hydra_lines = OmegaConf.to_container(hc.overrides.hydra, resolve=False)  # the text: ${hydra.job.num} unresolved
    explicit_dir = any(line.split("=", 1)[0] == "hydra.sweep.dir" for line in hydra_lines)
    study = hc.runtime.choices.get("study")
    own = [o for o in given if o.key_or_group != "study"]
    launch = list(arguments)
    if study is not None and any(o.key_or_group == "out_dir" for o in own):
        refuse(
            f"a study's jobs go to hydra.sweep.dir ({hc.sweep.dir}), not out_dir: set hydra.sweep.dir=<folder> instead"
        )
    if study is not None and own and explicit_dir and _same_folder(hc.sweep.dir, study_folder(study)):
        refuse(
            f"hydra.sweep.dir = {hc.sweep.dir!r} is the folder of the study {study} that make aggregates, and "
            f"the overrides {' '.join(o.input_line for o in own)} change the study: drop hydra.sweep.dir (the jobs go "
            f"to {study_folder(study)}+<the overrides>) or name another folder"
        )
    if study is not None and own and not explicit_dir:
        name = "+".join(sorted(o.input_line for o in own)).replace("/", "_").replace("'", "")
        folder = f"{hc.sweep.dir}+{short_name(name)}"
        with open_dict(config):
            hc.sweep.dir = folder
        launch.append(f"hydra.sweep.dir='{folder}'")  # every job's config too (Hydra's launchers compose per job)
    out_dir = [o for o in own if o.key_or_group == "out_dir"]
    if explicit_dir and out_dir and str(out_dir[0].value()) != str(hc.sweep.dir):
        refuse(f"out_dir = {out_dir[0].value()!r} and hydra.sweep.dir = {hc.sweep.dir!r} disagree: give only one")
    try:
        if not str(config.get("out_dir") or "").strip():
            require_writable("", "out_dir")  # its message: the key is empty
        require_writable(str(hc.sweep.dir), "hydra.sweep.dir")
    except ConfigError as exc:
        refuse(str(exc))
    values = {}  # key -> (its number of values, its first), the last override of a key winning (as Hydra's)
    for o in overrides:
        values[o.get_key_element()] = _size(o)
    n = math.prod(size for size, _ in values.values())
    if n > max_jobs:
        refuse(
            f"this sweep has {n:,} jobs, more than hydra.sweeper.max_jobs = {max_jobs:,}; "
            + _disk([first for _, first in values.values()], n)
        )
    groups = {p.name for p in CONF_DIR.iterdir() if p.is_dir()}
    if not any(o.is_sweep_override() and o.key_or_group.lstrip("+~") in groups for o in overrides):
        if (unknown := _unknown_key([first for _, first in values.values()])) is not None:
            refuse(f"{unknown} (in every job of this sweep: it sweeps no controller, path or other group)")
    return launch


def _unknown_key(job: list[str]) -> str | None:
    """The message of a key that the job's controller or path does not have, or None.  In a sweep over no
    config group every job has the same keys: such a key would fail every job, so the sweep is refused."""
    from .compose import compose_all
    from .errors import CONFIG_ERRORS, explained

    try:
        RunParams.from_cfg(compose_all([job])[0])
    except ConfigError as exc:
        message = str(exc)
    except CONFIG_ERRORS as exc:
        message = explained(exc, job)
    except Exception:  # any other failure is the job's own (its failed.json)
        return None
    else:
        return None
    return message if message.startswith("unknown config key") else None


def _size(o) -> tuple[int, str]:
    """(how many values, the override line of the first) of one sweep parameter; a range is counted, not
    listed (``seed=range(0,100000000)`` is refused at once, in no memory)."""
    from hydra.core.override_parser.types import RangeSweep

    key = o.get_key_element()
    if not o.is_sweep_override():
        return 1, o.input_line
    v = o.value()
    if isinstance(v, RangeSweep) and v.step:
        return max(0, math.ceil((v.stop - v.start) / v.step)), f"{key}={v.start}"
    listed = [f"{key}={x}" for x in o.sweep_string_iterator()]
    return len(listed), listed[0] if listed else key


def _same_folder(a, b) -> bool:
    """Whether two folder names, each from the working folder, name one folder (it need not exist)."""
    return Path(str(a)).expanduser().resolve() == Path(str(b)).expanduser().resolve()


def _disk(first: list[str], n: int) -> str:
    """What the result files of ``n`` jobs like the sweep's ``first`` need on disk, and how to go on."""
    from .compose import compose_all

    try:
        params = RunParams.from_cfg(compose_all([first])[0])
        size = result_bytes(params)
        need = f"their result files need about {n * size / 1e9:,.1f} GB ({size / 1e6:.2f} MB per job at "
        need += f"sim.record_dt = {params.sim.record_dt:g} s)"
    except Exception:  # the first job does not compose: its size is unknown, the count is not
        need = "their result files' size is unknown (the first job does not compose)"
    return f"{need}; to run it, add hydra.sweeper.max_jobs={n}"
