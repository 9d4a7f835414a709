"""Run many configurations in one process: the 54 cells of Tables 3-8, or any list of override sets.

    python -m replication batch                       # the 54 table runs -> results/runs/<run_name>/result.npz
    python -m replication batch --experiment circle   # the 18 runs of conf/experiment/circle.yaml
    python -m replication batch --experiment rms reading=literal out_dir=results/literal

One process compiles the loop once and runs the jobs on threads (the compiled loop releases the GIL),
which is what makes the full replication take seconds.  Every config is composed and validated
before the first simulation starts.  Only the default configuration writes the table cells of
``results/runs`` (what Tables 3-8 and Figures 4-18 read): overrides need an ``out_dir`` of their own, and
each cell records the reading and the overrides it was made with (engine/result.py load_cell checks them).
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from omegaconf import OmegaConf

from ..engine.params import ConfigError, RunParams
from ..engine.result import TABLE_RECORD, SimResult, folder_name, table_root
from ..engine.simulation import COMPILE_STAGES, SimulationDiverged, compile_entry, compile_loop, run_params
from ..engine.watch import interrupt_at_once, interruptible_compilation
from ..layout import ROOT
from ..outputs import cannot_write, require_writable
from ..paper import PATHS as PAPER_PATHS
from ..paper import STRATEGIES
from ..paper import cells as paper_cells
from ..paper import speeds as paper_speeds
from .compose import cell_key, compose_all, experiment_overrides
from .errors import CONFIG_ERRORS, explained, one_line, refuse

HEARTBEAT_S = 10.0  # a long batch or sweep says how far it is at least this often


class Progress:
    """How far a batch is: one status line on a terminal; otherwise a line per tenth (``tenths``) and, while
    nothing finishes, a line every HEARTBEAT_S seconds (a heartbeat thread, while used as a context).
    ``label`` names the program (``[batch]``), ``failures`` whether the line counts failed items."""

    def __init__(
        self,
        total: int,
        enabled: bool = True,
        stream=None,
        unit: str = "jobs",
        tenths: bool = True,
        label: str = "batch",
        failures: bool = True,
    ):
        stream = sys.stderr if stream is None else stream  # at run time: the stderr of the moment
        self.total, self.enabled, self.stream = total, enabled and total > 0, stream
        self.unit, self.tenths, self.label, self.failures = unit, tenths, label, failures
        self.done = self.failed = 0
        self.t0 = self._last = time.perf_counter()
        self._tty = getattr(stream, "isatty", lambda: False)()
        self._tenth = 0
        self._lock = threading.Lock()
        self._stop = threading.Event()

    def __enter__(self) -> Progress:
        if self.enabled:
            threading.Thread(target=self._heartbeat, daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()

    def _heartbeat(self) -> None:
        while not self._stop.wait(min(1.0, HEARTBEAT_S)):
            with self._lock:
                if time.perf_counter() - self._last >= HEARTBEAT_S and self.done < self.total:
                    self._write()

    def update(self, ok: bool) -> None:
        with self._lock:
            self.done += 1
            self.failed += not ok
            if not self.enabled:
                return
            now = time.perf_counter()
            tenth = 10 * self.done // self.total
            if self.tenths and (
                (self._tty and now - self._last > 0.2)
                or self.done == self.total
                or (not self._tty and tenth > self._tenth)
            ):
                self._tenth = tenth
                self._write()

    def _write(self) -> None:
        self._last = now = time.perf_counter()
        el = now - self.t0
        eta = f"{el / self.done * (self.total - self.done):.0f} s to go" if self.done else "first ones running"
        end = "\n" if (self.done == self.total or not self._tty or not self.tenths) else ""
        failed = f", {self.failed} failed" if self.failures else ""
        self.stream.write(
            f"\r[{self.label}] {self.done}/{self.total} {self.unit}{failed}, {el:.1f} s elapsed, {eta}{end}"
        )
        self.stream.flush()


def _in_cache(folder: Path, entry: str) -> bool:
    """Whether the compilation cache ``folder`` holds the integrator ``entry`` (numba's index file of it)."""
    return any(folder.rglob(f"simulation.{entry}-*.nbi"))


def compile_first(params: RunParams) -> None:
    """compile_loop, in the main thread, announced when it compiles rather than loads (about half a minute, once
    per source tree) and when the cache folder could not be used."""
    from ..engine.simulation import integrate
    from ..jit import cache_dir, cache_folder, cache_problem

    if not integrate.signatures:
        folder = cache_folder()
        if cache_problem():
            print(
                f"[compile] the compilation cache {cache_dir()} cannot be written ({cache_problem()}): compiling "
                "without a persistent cache (about half a minute, every run); set REPLICATION_CACHE_DIR to a "
                "writable folder",
                file=sys.stderr,
                flush=True,
            )
        elif not _in_cache(folder, "integrate"):
            print(
                f"[compile] compiling the closed loop for this source tree (about half a minute, once; cached in "
                f"{folder})",
                file=sys.stderr,
                flush=True,
            )
    compile_loop(params)


def stream(
    tasks: Iterable[tuple[RunParams, str, object]],
    workers: int = 2,
    keep_going: bool = False,
    on_result: Callable[[object, SimResult | SimulationDiverged], None] | None = None,
) -> None:
    """Simulate (params, label, context) tasks on ``workers`` threads as ``tasks`` yields them (in this
    thread: a generator may compose and validate its jobs as it goes), ``on_result(context, result)`` in the
    worker thread as each finishes.  At most two tasks per thread wait, so memory stays flat at any number
    of tasks and Ctrl-C stops after the running ones (the files they write are complete).  Without
    ``keep_going`` the first divergence stops the batch and is raised; with it, it is the result."""
    workers = max(1, workers)
    slots = threading.Semaphore(2 * workers)
    failure: list[BaseException] = []

    def one(params, label, context):
        try:
            try:
                res = run_params(params, label)
            except SimulationDiverged as exc:
                if not keep_going:
                    raise
                res = exc
            if on_result is not None:
                on_result(context, res)
        except BaseException as exc:  # re-raised in the main thread
            failure.append(exc)
        finally:
            slots.release()

    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        for n, (params, label, context) in enumerate(tasks):
            if n == 0:
                compile_first(params)  # here, in the main thread, where Ctrl-C can stop the compilation
            slots.acquire()
            if failure:
                break
            pool.submit(one, params, label, context)
    except BaseException:  # Ctrl-C: the running runs finish their files, no new run starts
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    if failure:
        raise failure[0]


def simulate_many(
    params: list[RunParams], labels: list[str], workers: int = 2, keep_going: bool = False, on_result=None
) -> list[SimResult | SimulationDiverged]:
    """Simulate validated parameters on ``workers`` threads (stream); the results in order.

    With ``keep_going`` a diverged run is returned as its SimulationDiverged instead of raising.
    ``on_result(i, result)`` is called in the worker thread as each run finishes (batch.main saves it
    there, so an interrupted batch keeps what it finished).  A batch running over HEARTBEAT_S seconds
    says how far it is."""
    results: list = [None] * len(params)
    bar = Progress(len(params), unit="runs", tenths=False)

    def done(i, res):
        results[i] = res
        if on_result is not None:
            on_result(i, res)
        bar.update(not isinstance(res, SimulationDiverged))

    with bar:
        stream(((p, lab, i) for i, (p, lab) in enumerate(zip(params, labels))), workers, keep_going, done)
    return results


def run_many(
    cfgs: list, workers: int = 2, keep_going: bool = False, on_result=None
) -> list[SimResult | SimulationDiverged]:
    """Validate every config first (ConfigError before any run), then simulate them (simulate_many)."""
    params = [RunParams.from_cfg(c) for c in cfgs]
    return simulate_many(params, [str(c.run_name) for c in cfgs], workers, keep_going, on_result)


def warm() -> None:
    """Compile the closed loop and both integrators once, so that parallel Make recipes only read the numba
    cache (the proofs' reduced loops of analysis/theory.py are compiled by the one recipe that runs them).

    In two processes, stage by stage (engine/simulation.py COMPILE_STAGES): numba compiles in Python, under
    one process's GIL; the closed loop's two halves (rhs, digital_update) do not call each other, nor do the
    two integrators, which load the halves from the cache with the bitcode LLVM inlines from, so the machine
    code is the one a single process makes.  Measured here: 32-37 s on 2 cores, against 48 s in one process.
    Nothing to do if both integrators are in the cache (numba's index files); nothing useful without a
    persistent cache (each process would compile into a folder of its own): the runs compile then."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from ..jit import cache_folder, cache_problem

    folder = cache_folder()
    if cache_problem() or all(_in_cache(folder, f) for f in COMPILE_STAGES[-1]):
        return
    print(f"[compile] compiling the closed loop for this source tree in two processes (about half a minute, "
          f"once; cached in {folder})", file=sys.stderr, flush=True)  # fmt: skip
    spawn = multiprocessing.get_context("spawn")  # a fresh interpreter: no inherited threads or locks
    with interruptible_compilation(), ProcessPoolExecutor(2, mp_context=spawn, initializer=interrupt_at_once) as pool:
        for stage in COMPILE_STAGES:
            list(pool.map(_compile_entry, stage))


def _compile_entry(name: str) -> None:
    """A warm() process: compile_entry(name) for the default configuration (every kernel has its type)."""
    compile_entry(name, RunParams.from_cfg(compose_all([[]])[0]))


def configuration_changes(overrides: list[str]) -> list[str]:
    """The overrides that change what is simulated: all but out_dir (where the files go)."""
    return [o for o in overrides if o.split("=", 1)[0].lstrip("+~") != "out_dir"]


def _why_not_a_cell(cfg) -> str:
    """Why a composed run is no cell of Tables 3-8: its controller, path, speed or NESO setting."""
    path, strategy, speed, neso = cell_key(cfg)
    if strategy not in STRATEGIES:
        return f"controller {strategy} is none of the paper's ({', '.join(STRATEGIES)})"
    if path not in PAPER_PATHS:
        return f"trajectory {path} is none of the paper's ({', '.join(PAPER_PATHS)})"
    if speed not in paper_speeds(path):
        paper = ", ".join(f"{v:g}" for v in paper_speeds(path))
        return f"speed {speed:g} m/s is none of the paper's on the {path} ({paper})"
    return f"neso = {neso} is no table's"  # pragma: no cover  (the tables have both)


def table_cells(overrides: list[str], experiment: str) -> list:
    """The composed runs of ``experiment`` with ``overrides`` that are cells of Tables 3-8 (the experiment
    runs every controller conf/ declares; the tables compare the paper's design only).  What is dropped is
    said on stderr, one line per reason; refused (exit 2) if nothing is left, and, for the default reading's
    table cells, if a cell of the experiment's paths is not among them (an edit of a path's speeds: make
    would rerun forever, the figures reading stale cells)."""
    try:
        jobs = experiment_overrides(experiment, overrides)
        cfgs = compose_all(jobs)
    except CONFIG_ERRORS as exc:
        try:
            jobs = experiment_overrides(experiment, overrides)
        except CONFIG_ERRORS:
            refuse(one_line(exc))
        for job in jobs:  # which run does not compose, for the message
            try:
                compose_all([job])
            except CONFIG_ERRORS as err:
                refuse(f"{explained(err, job)} (in the table run {' '.join(job)})")
        refuse(one_line(exc))
    cells = set(paper_cells())
    kept = [c for c in cfgs if cell_key(c) in cells]
    dropped = Counter(_why_not_a_cell(c) for c in cfgs if cell_key(c) not in cells)
    what = f"conf/experiment/{experiment}.yaml" + (f" with {' '.join(overrides)}" if overrides else "")
    if not kept:
        refuse(
            f"none of the {len(cfgs)} runs of {what} is a cell of Tables 3-8 ({'; '.join(dropped)}): the table "
            "runner runs the paper's cells only; run others with `python -m replication simulate -m ...`"
        )
    for why, n in dropped.items():
        print(
            f"[batch] {n} of the {len(cfgs)} runs of {what} are no cell of Tables 3-8, not run: {why}", file=sys.stderr
        )
    changes = configuration_changes(overrides)
    default_root = {table_root().resolve(), (ROOT / table_root()).resolve()}
    if not changes and any(Path(str(c.out_dir)).resolve() in default_root for c in kept):
        paths = {cell_key(c)[0] for c in cfgs}
        missing = sorted(set(c for c in cells if c[0] in paths) - {cell_key(c) for c in kept})
        if missing:
            path, strategy, speed, neso = missing[0]
            refuse(
                f"{len(missing)} cells of Tables 3-8 are not run by {what} (e.g. {path}, {strategy}, {speed:g} m/s, "
                f"neso {neso}): conf/ no longer makes them (conf/trajectory/{path}.yaml speeds, or a controller "
                "removed); restore it (git checkout conf/), or run an edited design with out_dir=<another folder>"
            )
    return kept


def table_configs(overrides: list[str], experiment: str) -> list:
    """The composed table runs of ``experiment`` with ``overrides`` (table_cells), refused in one line
    (exit 2) if they do not compose, if overrides other than out_dir would write into the default reading's
    cells, or if the overrides make two runs of one cell."""
    cfgs = table_cells(overrides, experiment)
    changes = configuration_changes(overrides)
    try:
        for c in cfgs:
            folder_name(str(c.run_name))
    except ConfigError as exc:
        refuse(str(exc))
    cells = {table_root().resolve(), (ROOT / table_root()).resolve()}  # from here, and the repository's
    for out in sorted({str(c.out_dir) for c in cfgs}):
        if changes and Path(out).resolve() in cells:
            refuse(
                f"the overrides {' '.join(changes)} change the table runs, and {out} holds the default "
                "reading's table cells (Tables 3-8, Figures 4-18): add out_dir=<another folder>, e.g. "
                "out_dir=results/mine"
            )
        try:
            require_writable(out)
        except ConfigError as exc:
            refuse(str(exc))
    twice = [name for name, n in Counter(str(c.run_name) for c in cfgs).items() if n > 1]
    if twice:
        refuse(
            f"with {' '.join(changes)} {len(twice)} table cells get two runs each (e.g. {twice[0]}): the table "
            "runner runs each cell once; sweep them with `python -m replication simulate -m ...` instead"
        )
    return cfgs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--experiment", default="rms", help="conf/experiment/<name>.yaml (default: all 54 table runs)")
    ap.add_argument(
        "--warm",
        action="store_true",
        help="only compile (fill the numba cache) with one short run of every loop, then exit",
    )
    ap.add_argument("overrides", nargs="*", help="Hydra overrides applied to every run (then out_dir=... is needed)")
    a = ap.parse_args(argv)
    if a.warm:
        warm()
        return 0
    if a.workers < 1:
        refuse(f"--workers = {a.workers} is not allowed: must be an integer >= 1")
    cfgs = table_configs(a.overrides, a.experiment)
    changes = configuration_changes(a.overrides)
    said = threading.Lock()

    def save(i, res):
        cfg = cfgs[i]
        res.config[TABLE_RECORD] = {"reading": OmegaConf.to_container(cfg.reading, resolve=True), "overrides": changes}
        res.save(Path(cfg.out_dir) / cfg.run_name / "result.npz")
        line = f"{cfg.run_name:40s} RMS_xy = {res.metrics['RMS_xy']:.5f}  RMS_theta = {res.metrics['RMS_theta']:.5f}\n"
        with said:  # one write per line: print() from two threads glued their lines together in make's log
            sys.stdout.write(line)
            sys.stdout.flush()

    try:
        run_many(cfgs, a.workers, on_result=save)
    except (ConfigError, SimulationDiverged) as exc:  # every config is validated before the first run
        print(f"error: {exc}", file=sys.stderr)
        return 2 if isinstance(exc, ConfigError) else 1
    except OSError as exc:  # a full disk, a read-only out_dir: the cells written so far are complete
        if (message := cannot_write(exc, "free space or choose a writable out_dir, and rerun")) is None:
            raise
        print(message, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
