"""Ablation plumbing: every study composes, sweeps what its header says, keeps the launcher out of the
experiment and study files, the SLURM launcher composes, and aggregation lists failed jobs with their
reason instead of dropping them."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from replication.analysis.studies.common import collect
from replication.engine.params import ConfigError, RunParams
from replication.layout import CONF_DIR, studies
from replication.running.compose import compose_all, experiment_overrides

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("study", studies())
def test_study_composes_and_validates(study):
    sets = experiment_overrides(study, group="study")
    assert len(sets) >= 4, study
    cfgs = compose_all(sets[:: max(1, len(sets) // 8)])
    for c in cfgs:
        if study == "step" and float(c.sim.step) > 1e-3:
            continue  # deliberately unstable steps: they must fail at run time, not here
        if study == "edot_floor" and _floor_too_fast(c):  # deliberately rejected: the floor-step tie
            with pytest.raises(ConfigError, match="edot_floor"):
                RunParams.from_cfg(c)
            continue
        RunParams.from_cfg(c)


def _floor_too_fast(c) -> bool:
    """(beta/q1) floor^(1-q1) h >= 1 with reaching = proof and q1 > 1 (computed here from the config)."""
    d = c.controller.dynamic
    if d.reaching != "proof" or d.q1 <= 1:
        return False
    return d.beta / d.q1 * d.edot_floor ** (1 - d.q1) * c.sim.step >= 1


def test_every_study_has_an_aggregation_and_a_title():
    """conf/study/*.yaml is the list of studies; each has a summary (its own module in analysis/studies/ or
    the generic one) and a study_title."""
    from replication.analysis.studies import summarizer
    from replication.analysis.studies.common import generic_summary
    from replication.layout import study_title

    own = [s for s in studies() if summarizer(s) is not generic_summary]
    assert own == studies(), f"studies without their own module: {sorted(set(studies()) - set(own))}"
    assert all(study_title(s) for s in studies())


def test_montecarlo_is_30_seeds_of_the_54_cells():
    sets = experiment_overrides("montecarlo", group="study")
    assert len(sets) == 54 * 30
    cells = {tuple(o for o in s if not o.startswith("seed=")) for s in sets}
    assert len(cells) == 54


def test_launcher_is_chosen_outside_experiment_and_study_files():
    """Hydra ignores a launcher set in an experiment file; ours must not try."""
    import yaml

    for f in list((ROOT / "conf" / "experiment").glob("*.yaml")) + list((ROOT / "conf" / "study").glob("*.yaml")):
        d = yaml.safe_load(f.read_text())
        assert "launcher" not in (d.get("hydra") or {}), f"{f.name} sets hydra.launcher"
        assert not any("launcher" in str(e) for e in d.get("defaults", [])), f"{f.name} selects a launcher"


@pytest.mark.parametrize("launcher,target", [("local", "JoblibLauncher"), ("slurm", "SlurmLauncher")])
def test_launcher_configs_compose(launcher, target):
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=["+study=montecarlo", f"hydra/launcher={launcher}"], return_hydra_config=True)
    GlobalHydra.instance().clear()
    assert cfg.hydra.launcher._target_.endswith(target), cfg.hydra.launcher._target_
    if launcher == "slurm":
        import hydra_plugins.hydra_submitit_launcher.submitit_launcher as sl  # the plugin is installed

        assert hasattr(sl, "SlurmLauncher") and cfg.hydra.launcher.array_parallelism > 0


def test_failed_job_is_listed_with_its_reason(tmp_path):
    """A sweep with one diverging job: the others finish, the table lists it as failed with the reason."""
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "+study=step",
        "sim.step=2e-3,1e-3",
        "controller=group1",
        "trajectory=circle",
        "sim.laps=0.02",
        f"hydra.sweep.dir={tmp_path}",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 3, done.stderr[-1000:]  # the sweep says that a job failed
    df = collect(tmp_path)
    assert len(df) == 2, df
    bad = df[df.status == "failed"]
    assert len(bad) == 1 and "SimulationDiverged" in bad.reason.iloc[0] and "diverged at t =" in bad.reason.iloc[0]
    good = df[df.status == "ok"]
    assert len(good) == 1 and good["sim.step"].iloc[0] == 1e-3 and good.RMS_xy.iloc[0] > 0


def test_study_sweep_lands_in_its_own_folder(tmp_path):
    """Without any folder override a study writes to results/ablations/<study>/<overrides>/ (no timestamps);
    with overrides of its own (here all three) to results/ablations/<study>+<overrides>/, never into the
    folder that make's aggregation reads."""
    cmd = [
        sys.executable,
        "-m",
        "replication.running.simulate",
        "-m",
        "+study=eps",
        "controller.kinematic.eps=0.5",
        "trajectory=circle",
        "sim.laps=0.01",
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this tree's package, run from another folder
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=tmp_path, env=env)
    own = tmp_path / "results" / "ablations" / "eps+controller.kinematic.eps=0.5+sim.laps=0.01+trajectory=circle"
    job = own / "controller.kinematic.eps=0.5,sim.laps=0.01,trajectory=circle"
    assert (job / "result.npz").exists(), sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))[:20]
    assert not (tmp_path / "results" / "ablations" / "eps").exists(), "the run wrote into make's study folder"


def test_a_study_run_with_overrides_is_refused_make_s_folder(tmp_path):
    """hydra.sweep.dir naming make's folder of the study (results/ablations/eps) with an override of the
    user's own (sim.step) is refused in one line before any job: a run once wrote 30 jobs there and
    changed the eps figure without a word."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for folder in ("results/ablations/eps", f"{tmp_path}/results/ablations/eps/"):
        cmd = [sys.executable, "-m", "replication", "simulate", "-m", "+study=eps", "sim.step=5e-4"]
        done = subprocess.run(
            [*cmd, f"hydra.sweep.dir={folder}"], capture_output=True, text=True, cwd=tmp_path, env=env
        )
        err = done.stderr.strip()
        assert done.returncode == 2 and len(err.splitlines()) == 1, (folder, done.returncode, err[-1500:])
        assert "make aggregates" in err and "sim.step=5e-4" in err, (folder, err)
        assert not (tmp_path / "results").exists(), (folder, sorted(map(str, tmp_path.rglob("*")))[:10])


def _job(folder: Path, name: str, swept: dict) -> None:
    """A job folder as a sweep writes it: only the recorded config matters to check_jobs."""
    import json

    import numpy as np

    (folder / name).mkdir(parents=True)
    with open(folder / name / "result.npz", "wb") as fh:
        np.savez(fh, __config__=json.dumps({"swept": {k: {"value": v} for k, v in swept.items()}}), t=np.zeros(1))


@pytest.mark.parametrize(
    "foreign,named",
    [
        ({"controller.kinematic.eps": 0.1, "trajectory": "circle", "study": "eps", "sim.step": 5e-4}, "sim.step"),
        ({"controller.kinematic.eps": 0.1, "trajectory": "circle"}, "not study"),
        ({"sim.step": 5e-4, "controller": "group1", "trajectory": "circle", "study": "step"}, "study step"),
    ],
    ids=["extra key", "no study", "other study"],
)
def test_make_s_aggregation_refuses_a_job_the_study_did_not_make(tmp_path, foreign, named):
    """The aggregation of make's study folder reads only the study's own jobs: one written by a sweep
    with other overrides, without the study or by another study stops it, naming the job, before it
    writes anything."""
    from replication.analysis.studies.aggregate import aggregate

    folder = tmp_path / "eps"
    for eps in (0.1, 0.3):
        _job(
            folder,
            f"controller.kinematic.eps={eps},trajectory=circle",
            {"controller.kinematic.eps": eps, "trajectory": "circle", "study": "eps"},
        )
    _job(folder, "zz_foreign", foreign)
    with pytest.raises(SystemExit) as stop:
        aggregate("eps", tmp_path, tmp_path / "figures")
    msg = str(stop.value)
    assert "zz_foreign" in msg and named in msg and "make studies" in msg, (foreign, msg)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["eps"], (foreign, sorted(tmp_path.iterdir()))


@pytest.fixture(scope="module")
def eps_study(tmp_path_factory):
    """make's eps study (15 jobs of one lap), swept in this process into a root of its own."""
    from replication.running.simulate import main

    root = tmp_path_factory.mktemp("ablations")
    assert main(["-m", "+study=eps", f"hydra.sweep.dir={root / 'eps'}"]) == 0
    return root


def test_the_sweep_records_what_it_was_asked_for_and_aggregate_checks_it(eps_study, tmp_path, capsys):
    """The record holds the study's 15 jobs and its parameters as conf/study/eps.yaml has them; the complete
    folder aggregates; a folder that lacks two jobs (it aggregated 13 of 15 into the committed figure), one
    swept from another definition, one without a record and one that does not exist are refused with one
    line and exit 2, before anything is written."""
    import json
    import shutil

    from replication.analysis.studies.aggregate import main, study_params

    record = json.loads((eps_study / "eps" / "jobs.json").read_text())
    assert len(record["jobs"]) == 15 and record["study"] == "eps" and record["params"] == study_params("eps")
    assert {frozenset(j) for j in record["jobs"]} == {frozenset(j) for j in experiment_overrides("eps", group="study")}
    args = ["--root", str(tmp_path), "--figures", str(tmp_path / "figures")]
    shutil.copytree(eps_study / "eps", tmp_path / "eps")
    assert main(["eps", *args]) == 0 and (tmp_path / "eps.csv").exists()
    capsys.readouterr()

    def refused(*said):
        written = sorted(p.name for p in tmp_path.iterdir())
        assert main(["eps", *args]) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and all(s in err for s in said), (said, err)
        assert sorted(p.name for p in tmp_path.iterdir()) == written

    for job in sorted((tmp_path / "eps").iterdir())[:2]:
        shutil.rmtree(job)
    refused("not the whole study eps", "2 of the 15 jobs asked have no outcome", "make studies")
    shutil.rmtree(tmp_path / "eps")
    shutil.copytree(eps_study / "eps", tmp_path / "eps")
    record["params"]["trajectory"] = "circle,eight"
    (tmp_path / "eps" / "jobs.json").write_text(json.dumps(record))
    refused("swept as the study eps", "conf/study/eps.yaml has it now")
    (tmp_path / "eps" / "jobs.json").unlink()
    refused("no sweep record")
    shutil.rmtree(tmp_path / "eps")
    refused("does not exist", "make studies")


@pytest.mark.parametrize("study", studies())
def test_a_study_s_recorded_parameters_are_its_file_s(study):
    """What the sweeper records (the composed hydra.sweeper.params) reads as aggregate reads the file."""
    from replication.analysis.studies.aggregate import study_params

    cfg = compose_all([[f"+study={study}"]], return_hydra_config=True)[0]
    recorded = {str(k): str(v) for k, v in dict(cfg.hydra.sweeper.params).items()}
    assert recorded == study_params(study), study
