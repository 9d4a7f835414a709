"""Every result file the package writes is a complete SimResult: ``SimResult.load(f).params`` rebuilds the
run's validated parameters from the files of a single run, the table runner, a sweep and a study (it
raised "unknown config key 'table'" on every file, the README's own snippet; the only test used a result
in memory), and each file carries its provenance (the package's source hash, the Python, numpy and numba
versions) without a date, so that the same sources write the same bytes."""

from __future__ import annotations

import hashlib

import pytest

from replication.engine.result import RECORDS, SimResult, provenance

LAPS = "sim.laps=0.002"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """{writer: its result files}: one single run, the table runner's circle cells, a sweep, a study."""
    from replication.running import batch, simulate

    root = tmp_path_factory.mktemp("written")
    assert simulate.main([LAPS, "speed_level=0", f"out_dir={root / 'single'}"]) == 0
    assert batch.main(["--experiment", "circle", LAPS, f"out_dir={root / 'batch'}"]) == 0
    assert simulate.main(["-m", "seed=1,2", LAPS, f"hydra.sweep.dir={root / 'sweep'}"]) == 0
    study = ["-m", "+study=eps", "controller.kinematic.eps=0.3", LAPS, f"hydra.sweep.dir={root / 'study'}"]
    assert simulate.main(study) == 0
    return {w: sorted((root / w).rglob("result.npz")) for w in ("single", "batch", "sweep", "study")}


@pytest.mark.parametrize("writer", ["single", "batch", "sweep", "study"])
def test_every_written_file_rebuilds_its_parameters(written, writer):
    files = written[writer]
    assert files, writer
    for f in files:
        res = SimResult.load(f)
        p = res.params
        assert p.trajectory.name == res.config["trajectory"]["name"] and p.seed == res.config["seed"], f
        assert set(RECORDS) & set(res.config), (f, "the writer's record is in the config")
        assert res.provenance == provenance(), f


def test_the_provenance_names_the_sources_and_the_libraries_and_has_no_date(tmp_path):
    import platform

    import numba
    import numpy as np

    from replication.jit import source_hash

    assert provenance() == {
        "source": source_hash(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
    }
    res = SimResult({"t": np.arange(3.0)}, {"RMS_xy": 1.0}, {"seed": 0})
    digest = [hashlib.sha256(res.save(tmp_path / f"{i}.npz").read_bytes()).hexdigest() for i in range(2)]
    assert digest[0] == digest[1]
