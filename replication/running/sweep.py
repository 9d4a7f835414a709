"""A sweep's jobs in one process: what ``hydra/launcher=batch`` (and ``batch_slurm`` per array task) runs.

Each job is (output folder, overrides).  Every job is composed (the fast composer of compose.py) and
validated first, in the main thread; a job whose composition or validation fails gets its
``failed.json`` at once.  The valid ones run on ``workers`` threads (the compiled loop releases the GIL);
each writes, as soon as it finishes, exactly what a job of the joblib launcher writes
(``simulate.main``): ``result.npz`` with the job's overrides in its config, or ``failed.json`` with the
reason.  A progress line is shown while it runs and a summary at the end.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from ..engine.params import ConfigError, RunParams
from ..engine.result import SimResult
from ..outputs import write_text


@dataclass
class Outcome:
    out: Path
    ok: bool
    error: str = ""
    reason: str = ""


def swept(overrides: list[str], cfg=None) -> dict:
    """What a job's overrides set, as the aggregation of its study reads it (no override strings to parse
    there): {key: {"value": the value as Hydra reads it, "default": the key's value without the overrides,
    "unit", "label": from the parameter's declaration}} (default, unit and label where they exist; the
    unit and label of a law's or path's key are those of the job's law or path, from its config ``cfg``)."""
    from omegaconf import DictConfig

    laws, path = ("theorem1", "ptnftsmc"), "circle"
    if isinstance(cfg, DictConfig):
        laws = (str(cfg.controller.kinematic.law), str(cfg.controller.dynamic.law))
        path = str(cfg.trajectory.name)
    return dict(e for o in overrides if (e := _swept_one(o, laws, path)) is not None)


@cache
def _swept_one(line: str, laws: tuple[str, str], path: str):
    """(key, entry) of one override line (cached: a sweep repeats its lines); None for hydra.* and ~key."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from omegaconf import DictConfig, ListConfig, OmegaConf

    from ..engine.keys import field_of

    (o,) = OverridesParser.create().parse_overrides([line])
    if o.is_hydra_override() or o.is_delete():
        return None
    key, v = o.key_or_group, o.value()
    entry = {"value": OmegaConf.to_container(v) if isinstance(v, (DictConfig, ListConfig)) else v}
    d = OmegaConf.select(_base(), key, default=None, throw_on_missing=False)
    if d is not None and not isinstance(d, (DictConfig, ListConfig)):
        entry["default"] = d
    f = field_of(key, laws, path)
    if f is not None:
        entry.update(unit=f.metadata.get("unit", ""), label=f.metadata.get("label") or f.name)
    return key, entry


@cache
def _base():
    """The configuration without overrides (what a swept key's default is read from)."""
    from .compose import compose_all

    return compose_all([[]])[0]


def write_result(out: Path, res: SimResult, overrides: list[str], values: dict) -> Path:
    """result.npz of one job: the job's overrides and what they set (``swept``) recorded in its config."""
    res.config["overrides"] = list(overrides)
    res.config["swept"] = values
    return res.save(Path(out) / "result.npz")


def swept_or_none(overrides: list[str], cfg=None) -> dict:
    """swept(), or {} for overrides that do not even parse (the job's failure says why)."""
    try:
        return swept(overrides, cfg)
    except Exception:
        return {}


def write_failure(out: Path, exc: BaseException, overrides: list[str], values: dict) -> Path:
    """failed.json of one job: the error type, its message, the job's overrides and what they set."""
    reason = {
        "status": "failed",
        "error": type(exc).__name__,
        "reason": str(exc),
        "overrides": list(overrides),
        "swept": values,
    }
    return write_text(Path(out) / "failed.json", json.dumps(reason, indent=1) + "\n")


def _clear(out: Path) -> None:
    """A job folder holds one outcome: remove the other's file from an earlier run."""
    for name in ("result.npz", "failed.json"):
        (out / name).unlink(missing_ok=True)


class Progress:
    """One status line on a terminal, a line per tenth otherwise."""

    def __init__(self, total: int, enabled: bool = True, stream=sys.stderr):
        self.total, self.enabled, self.stream = total, enabled and total > 0, stream
        self.done = self.failed = 0
        self.t0 = self._last = time.perf_counter()
        self._tty = getattr(stream, "isatty", lambda: False)()
        self._tenth = 0

    def update(self, ok: bool) -> None:
        self.done += 1
        self.failed += not ok
        if not self.enabled:
            return
        now = time.perf_counter()
        tenth = 10 * self.done // self.total
        if (self._tty and now - self._last > 0.2) or self.done == self.total or (not self._tty and tenth > self._tenth):
            self._last, self._tenth = now, tenth
            el = now - self.t0
            eta = el / self.done * (self.total - self.done)
            end = "\n" if (self.done == self.total or not self._tty) else ""
            self.stream.write(
                f"\r[batch] {self.done}/{self.total} jobs, {self.failed} failed, {el:.1f} s"
                f" elapsed, {eta:.0f} s to go{end}"
            )
            self.stream.flush()


def run_jobs(jobs: list[tuple[Path, object, list[str]]], workers: int = 2, progress: bool = True) -> list[Outcome]:
    """Run jobs (output folder, composed config or the exception its composition raised, overrides)."""
    from ..engine.simulation import SimulationDiverged
    from .batch import simulate_many

    outcomes: list[Outcome | None] = [None] * len(jobs)
    bar = Progress(len(jobs), progress)
    valid = []
    for i, (out, cfg, overrides) in enumerate(jobs):
        out = Path(out)
        _clear(out)
        try:
            if isinstance(cfg, BaseException):
                raise cfg
            values = swept_or_none(overrides, cfg)  # here, in the main thread (composition is not thread-safe)
            valid.append((i, out, RunParams.from_cfg(cfg), str(cfg.get("run_name", "")), overrides, values))
        except (ConfigError, Exception) as exc:  # composition or validation: this job fails, the sweep goes on
            write_failure(
                out, exc, overrides, swept_or_none(overrides, None if isinstance(cfg, BaseException) else cfg)
            )
            outcomes[i] = Outcome(out, False, type(exc).__name__, str(exc))
            bar.update(False)

    lock = threading.Lock()

    def done(k: int, res) -> None:  # in the worker thread, as each run finishes
        i, out, _, _, overrides, values = valid[k]
        if isinstance(res, SimulationDiverged):
            write_failure(out, res, overrides, values)
            o = Outcome(out, False, type(res).__name__, str(res))
        else:
            write_result(out, res, overrides, values)
            o = Outcome(out, True)
        with lock:
            outcomes[i] = o
            bar.update(o.ok)

    simulate_many([v[2] for v in valid], [v[3] for v in valid], workers, keep_going=True, on_result=done)
    return outcomes  # type: ignore[return-value]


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


def compose_jobs(job_overrides: list[list[str]], out_of) -> list[tuple[Path, object, list[str]]]:
    """(folder, config or composition error, task overrides) per job; ``out_of(cfg, overrides)`` names
    the folder (given the exception instead of a config, a name from the overrides alone).  A job that
    does not compose, or whose folder name does not resolve, keeps its exception: it becomes failed.json."""
    from .compose import compose_all

    jobs = []
    for overrides in job_overrides:
        try:
            cfg = compose_all([list(overrides)])[0]
            out = out_of(cfg, overrides)
        except Exception as exc:  # Hydra's and OmegaConf's errors have no common base class
            cfg, out = exc, out_of(exc, overrides)
        jobs.append((out, cfg, [o for o in overrides if not o.startswith(("hydra.", "hydra/"))]))
    return jobs


def run_chunk(specs: list[tuple[str, list[str]]], workers: int = 1) -> list[tuple[bool, str]]:
    """One array task of ``hydra/launcher=batch_slurm``: jobs given as (folder, overrides); (ok, error) each."""
    folders = {tuple(o): Path(f) for f, o in specs}
    jobs = compose_jobs([o for _, o in specs], lambda cfg, o: folders[tuple(o)])
    return [(o.ok, o.error) for o in run_jobs(jobs, workers, progress=False)]
