"""A sweep's jobs as Hydra forms, names and composes them, in the project's sweeper and launchers
(hydra_plugins/replication_launcher, replication/running/jobs.py and sweep.py), without a process per sweep:

- the jobs are the basic sweeper's: the product of the swept keys' values in the order the keys come, a
  key set twice in its first place with its last values;
- a job's folder is Hydra's ``hydra.sweep.subdir`` for that job, Hydra's own default ``${hydra.job.num}``
  and the resolver form ``${hydra:job.num}`` included, and a job's values may read Hydra's job context
  (``seed=${hydra:job.num}``: the job's number);
- what a job's overrides set is recorded from its composed config, typed (not parsed back from text)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra.core.override_parser.overrides_parser import OverridesParser

from hydra_plugins.replication_launcher.batch_sweeper import job_lists
from replication.engine.params import RunParams
from replication.running import jobs as jobs_module
from replication.running.compose import compose_all
from replication.running.jobs import Sweep, compose_jobs
from replication.running.sweep import swept


def _jobs(*lines: str) -> list[list[str]]:
    return job_lists(OverridesParser.create().parse_overrides(list(lines)))


def test_the_jobs_are_the_product_of_the_swept_values_in_key_order():
    assert _jobs("a=1,2", "b=x", "c=range(0,2)") == [
        ["a=1", "b=x", "c=0"],
        ["a=1", "b=x", "c=1"],
        ["a=2", "b=x", "c=0"],
        ["a=2", "b=x", "c=1"],
    ]
    # a key given twice (a study's own sweep, then the command line) keeps its place and its last values
    assert _jobs("a=1,2", "b=3", "a=5") == [["a=5", "b=3"]]
    assert _jobs("+study=eps") == [["+study=eps"]]
    assert _jobs() == [[]]


def _master(*overrides: str):
    """A sweep's composed config (what a launcher is given), with a sweep folder of its own."""
    return compose_all([["hydra.sweep.dir=/tmp/sweep-names", *overrides]], return_hydra_config=True)[0]


def _named(sweep: Sweep, jobs: list[list[str]], first: int = 0):
    return list(compose_jobs([(first + i, o) for i, o in enumerate(jobs)], sweep))


@pytest.mark.parametrize("subdir", ["${hydra.job.num}", "${hydra:job.num}", "n${hydra:job.num}_${hydra:job.id}"])
def test_a_job_folder_may_be_named_by_its_number_in_either_form(subdir):
    master = _master(f"hydra.sweep.subdir={subdir}")
    jobs = [["controller=proposed"], ["controller=group1"], ["controller=group2"]]
    names = [out.name for out, _, _ in _named(Sweep.of(master), jobs, first=4)]
    want = {"${hydra.job.num}": ["4", "5", "6"], "${hydra:job.num}": ["4", "5", "6"]}
    assert names == want.get(subdir, ["n4_app_4", "n5_app_5", "n6_app_6"]), names
    assert all(Path(out).parent == Path("/tmp/sweep-names") for out, _, _ in _named(Sweep.of(master), jobs))


def test_a_job_value_may_read_hydra_s_job_context():
    """seed=${hydra:job.num}: each job's seed is its number (Hydra's job context set while it is composed
    and validated), and the record of what it set holds that number."""
    sweep = Sweep.of(_master())
    jobs = [["controller=proposed", "seed=${hydra:job.num}"], ["controller=group1", "seed=${hydra:job.num}"]]
    for num, (_, cfg, overrides) in enumerate(_named(sweep, jobs, first=7), start=7):
        assert not isinstance(cfg, BaseException), cfg
        assert RunParams.from_cfg(cfg).seed == num
        assert swept(overrides, cfg)["seed"]["value"] == num


@pytest.mark.parametrize("study", [None, "eps"])
def test_folders_named_with_and_without_hydra_s_job_context_agree(study, monkeypatch):
    """The default namings (conf/config.yaml, conf/study_defaults.yaml) give the same folder whether the job
    is composed with Hydra's config of the job or without it (the fast way, when no value needs it)."""
    extra = [f"+study={study}"] if study else []
    sweep = Sweep.of(_master(*extra))
    jobs = [[*extra, "controller=group1", "speed_level=0"], [*extra, "trajectory=square", "neso=false"]]
    fast = [out for out, _, _ in _named(sweep, jobs)]
    monkeypatch.setattr(jobs_module, "_conf_reads_hydra", lambda: True)  # every job with Hydra's context
    assert [out for out, _, _ in _named(sweep, jobs)] == fast
    assert all(sweep.needs_context(o) for o in jobs)
    monkeypatch.undo()
    assert not any(sweep.needs_context(o) for o in jobs)


def test_what_a_job_set_is_read_typed_from_its_config():
    overrides = [
        "controller=group1",
        "+sensing=qbot2",
        "controller.dynamic.Kp=25",
        "sim.u_max=inf",
        "trajectory.initial_pose=[0.5,1,0]",
        "neso=false",
        "speed=${plus:0.25,0.5}",  # an interpolation: the value the run has, not the text
        "hydra.sweep.dir=/tmp/x",
        "~mismatch",
    ]
    got = swept(overrides, compose_all([overrides])[0])
    assert list(got) == ["controller", "sensing", "controller.dynamic.Kp", "sim.u_max", "trajectory.initial_pose",
                         "neso", "speed"]  # fmt: skip
    assert got["controller"]["value"] == "group1" and got["sensing"]["value"] == "qbot2"
    assert got["controller.dynamic.Kp"]["value"] == 25  # no default: the base config has the proposed law
    assert got["sim.u_max"]["value"] == float("inf")
    assert got["trajectory.initial_pose"]["value"] == [0.5, 1, 0] and got["neso"]["value"] is False
    assert got["speed"]["value"] == 0.75 and got["speed"]["default"] == 0.5
    assert got["controller.dynamic.Kp"]["label"]  # from group1's law's declaration
