"""The one result type: recorded signals, metrics, and the resolved config that produced them; and the
files of the table runner (one per cell of Tables 3-8), found by cell and checked on loading.

Saved as a single ``.npz`` (signals as arrays, metrics, config and provenance as JSON), written to a
temporary name and renamed, so an interrupted run never leaves a file that looks complete.  In the spirit
of python-control's ``TimeResponseData``: named signals with units (state.py), ``params`` (the validated
RunParams of the run) and ``to_pandas()``.

The config is the run's parameters plus what the writers record beside them (RECORDS: the table runner's
reading and overrides, a sweep job's overrides and swept values).  The provenance (the package's source
hash and the Python, numpy and numba versions) has no date: the same sources in the same environment
write the same bytes.
"""

from __future__ import annotations

import json
import os
import platform
import zipfile
from dataclasses import dataclass, field
from functools import cache, cached_property
from pathlib import Path

import numpy as np

from ..model.state import UNITS

UNREADABLE = (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile)  # a truncated or foreign file
PROVENANCE = "__provenance__"  # the file's entry of what wrote it (provenance())
TABLE_RECORD = "table"  # config key of a table cell's record: {"reading": {...}, "overrides": [...]}
OVERRIDES, SWEPT = "overrides", "swept"  # config keys of a sweep job's record (running/sweep.py write_result)
RECORDS = (TABLE_RECORD, OVERRIDES, SWEPT)  # what the writers add to a run's parameters in its config


@cache
def provenance() -> dict[str, str]:
    """What wrote a result file: the package's source hash (replication.jit.source_hash) and the versions of
    Python, numpy and numba (numba's from its metadata: a reader of results does not import it)."""
    from importlib.metadata import version

    from ..jit import source_hash

    return {
        "source": source_hash(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": version("numba"),
    }


@dataclass
class SimResult:
    """One run: its recorded signals, its metrics, the parameters it ran with and what wrote it.

    Attributes
    ----------
    signals : dict of str to ndarray
        ``"t"`` [s] and every state and output signal (units: ``to_pandas().attrs["units"]``), one sample
        per ``sim.record_dt``.
    metrics : dict of str to float
        ``RMS_xy`` [m] and ``RMS_theta`` [rad] over the RMS window, ``T_sim`` [s], ``steps``.
    config : dict
        The resolved parameters (``RunParams.as_dict()``) and the records of the tools that wrote the run.
    provenance : dict
        Of a loaded file: the package's source hash and the Python, numpy and numba versions that wrote it.

    ``res["e_x"]`` is ``res.signals["e_x"]``; ``SimResult.load(path)`` reads a result file.
    """

    signals: dict[str, np.ndarray]  # "t" [s] plus every state and output signal, sampled at record_dt
    metrics: dict[str, float]  # RMS_xy [m], RMS_theta [rad], T_sim [s], steps
    config: dict  # the resolved parameters (RunParams.as_dict()) and the writers' RECORDS
    provenance: dict = field(default_factory=dict)  # of a loaded file: what wrote it (empty in older files)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    @cached_property
    def params(self):
        """The run's validated RunParams, rebuilt from the stored config (the writers' RECORDS left out)."""
        import importlib  # by name: readers of result files never load the parameter classes (and numba)

        run = {k: v for k, v in self.config.items() if k not in RECORDS}
        return importlib.import_module(".params", __package__).RunParams.from_cfg(run)

    def to_pandas(self):
        """The signals as a DataFrame indexed by t [s]; ``df.attrs["units"]`` maps each column to its unit."""
        import pandas as pd

        df = pd.DataFrame(
            {k: v for k, v in self.signals.items() if k != "t"}, index=pd.Index(self.signals["t"], name="t")
        )
        df.attrs["units"] = {k: UNITS.get(k, "") for k in self.signals}
        df.attrs["metrics"] = dict(self.metrics)
        return df

    def save(self, path: str | os.PathLike) -> Path:
        """Write the .npz atomically (outputs.atomic_write), with this process's provenance()."""
        from ..outputs import atomic_write

        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez(
                    fh,
                    __metrics__=json.dumps(self.metrics, sort_keys=True),
                    __config__=json.dumps(self.config, sort_keys=True),
                    **{PROVENANCE: json.dumps(provenance(), sort_keys=True)},
                    **self.signals,
                )

        return atomic_write(path, write)

    @classmethod
    def load(cls, path: str | os.PathLike, rebuild: str = "rerun the run or sweep that wrote it") -> "SimResult":
        """Read a result file; one that is not a complete result (truncated, not a zip, keys missing) stops
        with one line naming it (UnreadableResult)."""
        try:
            with np.load(path, allow_pickle=False) as z:
                signals = {k: z[k] for k in z.files if not k.startswith("__")}
                made = json.loads(str(z[PROVENANCE])) if PROVENANCE in z.files else {}
                return cls(signals, json.loads(str(z["__metrics__"])), json.loads(str(z["__config__"])), made)
        except FileNotFoundError:
            raise
        except UNREADABLE as exc:
            raise UnreadableResult(path, exc, rebuild) from None


class UnreadableResult(SystemExit):
    """A result file that cannot be read: one line naming it and what to do (the readers' command stops)."""

    def __init__(self, path, exc: BaseException, rebuild: str):
        super().__init__(
            f"error: {path} is not a complete result file ({type(exc).__name__}: {exc}): delete it and {rebuild}"
        )


# ------------------------------------------------------------------ the table runner's result files
def run_name(path: str, strategy: str, speed: float, neso: bool) -> str:
    """Folder name of a table-cell run; conf/config.yaml's ``run_name`` spells the same (a test checks)."""
    return f"{path}_{strategy}_v{speed}_neso{neso}"


def folder_name(name: str, key: str = "run_name") -> str:
    """``name`` if it names one folder (the run's, inside out_dir), else ConfigError naming ``key``:
    ``run_name=../x`` wrote outside out_dir."""
    from ..schema import ConfigError

    if not name.strip() or "/" in name or os.sep in name or name in (".", ".."):
        raise ConfigError(
            f"config key '{key}' = '{name}' is not allowed: must be one folder name (no '/', not '.' or '..'), the "
            "run's folder inside out_dir"
        )
    return name


def run_file(root: str | Path, path: str, strategy: str, speed: float, neso: bool) -> Path:
    return Path(root) / run_name(path, strategy, speed, neso) / "result.npz"


REBUILD = "run `make results` (or the `python -m replication batch` command that wrote its folder)"


def rebuild_hint(f: str | Path) -> str:
    """How to remake result file ``f``: make remakes a table cell of results/runs by itself, but a run folder
    that make marks done with a stamp (``<root>/.done``: the half-step, 1 kHz and digital runs) only when the
    stamp is gone."""
    stamp = next((p / ".done" for p in Path(f).parents[1:3] if (p / ".done").exists()), None)
    return f"delete {stamp} and run `make all`" if stamp else REBUILD


def table_root() -> Path:
    """The folder of the default reading's table cells: conf/config.yaml's ``out_dir`` (from the working
    folder, as the table runner resolves it)."""
    import yaml

    from ..layout import CONF_DIR

    return Path(yaml.safe_load((CONF_DIR / "config.yaml").read_text())["out_dir"])


def default_record() -> dict:
    """What a cell of the default table root records: the default reading, no overrides."""
    from ..layout import option

    return {"reading": {k: v for k, v in option("reading", "default").items() if k != "defaults"}, "overrides": []}


def difference(got: dict, want: dict) -> str:
    """How two table records differ: ``reading.<key> = <value> (not <value>)``, the overrides."""
    out = []
    for k in sorted(set(got.get("reading", {})) | set(want.get("reading", {}))):
        a, b = got.get("reading", {}).get(k), want.get("reading", {}).get(k)
        if a != b:
            out.append(f"reading.{k} = {a!r} (not {b!r})")
    spell = lambda rec: " ".join(rec.get("overrides") or []) or "none"
    if spell(got) != spell(want):
        out.append(f"overrides {spell(got)} (not {spell(want)})")
    return ", ".join(out)


@cache
def _one_configuration(root: str) -> None:
    """Stop, naming two of them and the difference, if the table cells in ``root`` were made with different
    readings or overrides (once per folder: only the configs are read)."""
    first = None
    for f in sorted(Path(root).glob("*/result.npz")):
        try:
            with np.load(f, allow_pickle=False) as z:
                rec = json.loads(str(z["__config__"])).get(TABLE_RECORD)
        except UNREADABLE as exc:
            raise UnreadableResult(f, exc, rebuild_hint(f)) from None
        if rec is None:
            continue
        if first is None:
            first = (f, rec)
        elif rec != first[1]:
            raise SystemExit(
                f"error: {f} and {first[0]} are table cells of one folder made with different configurations "
                f"({difference(rec, first[1])}); a table reads one configuration: rerun the table runner into "
                "an empty out_dir"
            )


def load_cell(root: str | Path, path: str, strategy: str, speed: float, neso: bool):
    """The table runner's result of one cell, checked: written by replication.batch for this very cell (not
    by a sweep), in ``results/runs`` with the default reading and no override, elsewhere with the same
    configuration as every other cell of its folder; anything else stops with a message naming the file."""
    f = run_file(root, path, strategy, speed, neso)
    if not f.exists():
        raise SystemExit(f"error: {f} is missing: {rebuild_hint(f)}")
    res = SimResult.load(f, rebuild=rebuild_hint(f))
    c = res.config
    got = (c["trajectory"]["name"], c["controller"]["name"], float(c["speed"]), bool(c["neso"]))
    if got != (path, strategy, float(speed), bool(neso)) or OVERRIDES in c or TABLE_RECORD not in c:
        why = (
            "written by a sweep"
            if OVERRIDES in c
            else f"it holds {got}"
            if TABLE_RECORD in c
            else "it has no record of the table runner's reading and overrides"
        )
        raise SystemExit(
            f"error: {f} is not the table runner's result for cell {(path, strategy, speed, neso)} ({why}): "
            f"delete it and {rebuild_hint(f)}"
        )
    if Path(root).resolve() == table_root().resolve():
        want = default_record()
        if c[TABLE_RECORD] != want:
            raise SystemExit(
                f"error: {f} was made with {difference(c[TABLE_RECORD], want)}; the cells of {root} are the "
                f"default reading's (the rows 'ours (default)'): delete it and {REBUILD}"
            )
    else:
        _one_configuration(str(Path(root).resolve()))
    return res


# ------------------------------------------------------------------ what a sweep asked for
SWEEP_RECORD = "jobs.json"  # in a sweep's folder, beside Hydra's multirun.yaml: written before the first job


def job_identity(overrides) -> frozenset[str]:
    """A sweep job as its files record it: the set of its task overrides (Hydra's own ``hydra.*`` left out)."""
    return frozenset(o for o in overrides if not str(o).startswith(("hydra.", "hydra/")))


def write_sweep_record(folder: str | Path, jobs, arguments, study: str | None, params: dict | None) -> Path:
    """``<folder>/jobs.json``: the overrides of every job of the sweep about to run (as each job records
    them), the command line's overrides, and for a study its name and the sweep parameters it was run
    with (as conf/study/<study>.yaml writes them), so that the readers can check a folder against what
    was asked without parsing Hydra's grammar (aggregate, summarize)."""
    from ..outputs import write_text

    record = {
        "arguments": list(arguments),
        "study": study,
        "params": None if params is None else {str(k): str(v) for k, v in params.items()},
        "jobs": [sorted(job_identity(o)) for o in jobs],
    }
    return write_text(Path(folder) / SWEEP_RECORD, json.dumps(record, indent=0) + "\n")


def recorded_overrides(job: Path) -> frozenset[str] | None:
    """The overrides a job folder's outcome records (result.npz or failed.json); None if it has none (a job
    that did not finish) or if they were not recorded (a table runner's cell)."""
    if (job / "result.npz").exists():
        try:
            with np.load(job / "result.npz", allow_pickle=False) as z:
                got = json.loads(str(z["__config__"])).get(OVERRIDES)
        except UNREADABLE as exc:
            raise UnreadableResult(job / "result.npz", exc, "rerun the sweep that wrote it") from None
    elif (job / "failed.json").exists():
        got = json.loads((job / "failed.json").read_text()).get(OVERRIDES)
    else:
        return None
    return None if got is None else job_identity(got)


@dataclass
class Asked:
    """A sweep folder against its record: how many jobs were asked, those without a folder (their
    overrides), the folders no job of the record made (another sweep's, a single run's), and the folders of
    asked jobs that have no outcome (did not finish)."""

    record: dict
    missing: list[list[str]]
    foreign: list[str]
    unfinished: list[str]

    @property
    def complete(self) -> bool:
        return not (self.missing or self.foreign or self.unfinished)

    def problems(self) -> list[str]:
        """One sentence per way the folder differs from what was asked."""
        n, out = len(self.record["jobs"]), []
        if self.missing:
            out.append(
                f"{len(self.missing)} of the {n} jobs asked have no outcome here (e.g. {' '.join(self.missing[0])}): "
                "the sweep stopped, or their folders were deleted"
            )
        if self.unfinished:
            out.append(
                f"{len(self.unfinished)} job folders have no result.npz or failed.json (e.g. {self.unfinished[0]})"
            )
        if self.foreign:
            out.append(
                f"{len(self.foreign)} folders are no job of the last sweep into this folder (e.g. "
                f"{self.foreign[0]}): an earlier sweep or a single run wrote them"
            )
        return out


def asked(folder: str | Path) -> Asked | None:
    """The sweep folder ``folder`` checked against its SWEEP_RECORD; None if it has none (a sweep made
    before the record existed, or by another sweeper)."""
    folder = Path(folder)
    try:
        record = json.loads((folder / SWEEP_RECORD).read_text())
    except FileNotFoundError:
        return None
    except ValueError as exc:
        raise SystemExit(
            f"error: {folder / SWEEP_RECORD} is not a sweep record ({exc}): delete it and rerun the sweep"
        ) from None
    want = {frozenset(j) for j in record["jobs"]}
    found, foreign, unfinished = set(), [], []
    for job in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")):
        got = recorded_overrides(job)
        if got is None and not ((job / "result.npz").exists() or (job / "failed.json").exists()):
            unfinished.append(job.name)
        elif got in want:
            found.add(got)
        else:
            foreign.append(job.name)
    missing = [sorted(j) for j in want - found]
    return Asked(record, sorted(missing), foreign, unfinished)
