"""Study summaries compute what their captions say (on synthetic study tables where the answer is known)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from replication import layout, style  # noqa: E402
from replication.analysis.studies.mismatch import IF, MF, _worst, ratios  # noqa: E402
from replication.analysis.studies.seeds import seed_means, seed_steps  # noqa: E402
from replication.paper import STRATEGIES  # noqa: E402


def _runs(rows):
    return pd.DataFrame(
        [
            {"controller": c, "trajectory": p, "neso": n, MF: m, IF: i, "status": st, "RMS_xy": v}
            for c, p, n, m, i, st, v in rows
        ]
    )


def test_mismatch_ratios_are_matched_by_path_and_neso_not_max_over_max():
    # nominal: circle 1 m, square 10 m; mismatched: circle 5 m (5x), square 20 m (2x).  The largest over
    # the largest (20/10 = 2x) would hide the circle's 5x.
    df = _runs(
        [
            ("proposed", "circle", False, 1.0, 1.0, "ok", 1.0),
            ("proposed", "square", False, 1.0, 1.0, "ok", 10.0),
            ("proposed", "circle", False, 1.2, 1.0, "ok", 5.0),
            ("proposed", "square", False, 1.2, 1.0, "ok", 20.0),
            ("proposed", "circle", True, 1.0, 1.0, "ok", 1.0),
            ("proposed", "circle", True, 1.2, 1.0, "failed", np.nan),
        ]
    )
    R = ratios(df)
    mism = R[R[MF] != 1.0].set_index("trajectory").ratio
    assert mism.to_dict() == {"circle": 5.0, "square": 2.0}, mism
    mismatched = df[(df[MF] != 1.0) | (df[IF] != 1.0)]
    assert _worst(R, mismatched, "proposed", False).endswith("5x (circle, m 1.2, I 1)"), _worst(
        R, mismatched, "proposed", False
    )
    assert "n/a (all 1 mismatched runs diverged)" in _worst(R, mismatched, "proposed", True)


def test_a_run_that_left_the_path_is_marked_not_drawn_as_data():
    """excursion/left_path on signals where the answer is known: a circle of radius 2.5 m, one run whose
    error peaks at 3 m and comes back (left the path), one whose error stays at 2 m (did not), one that
    failed (not 'left': it has no excursion).  The disturbance study then draws the first in the strip."""
    from replication.analysis.studies.common import excursion, left_path
    from replication.analysis.studies.disturbance import summarize

    t = np.linspace(0.0, 10.0, 1001)
    ref = {"x_ref": 2.5 * np.sin(t), "y_ref": 3.5 - 2.5 * np.cos(t), "v": np.ones_like(t)}
    bump = np.exp(-((t - 5.0) ** 2))
    out = excursion({**ref, "e_x": 3.0 * bump, "e_y": 0 * t})
    assert abs(out["path_R"] - 2.5) < 1e-3 and abs(out["e_max"] - 3.0) < 1e-9 and out["e_end"] < 1e-9, out
    stay = excursion({**ref, "e_x": 2.0 * bump, "e_y": 0 * t})
    rows = []
    a, b, c = STRATEGIES
    for who, ex in ((a, out), (b, stay)):
        rows.append({"strategy": who, "status": "ok", "RMS_xy": 1.0, "u_peak": 9.0, **ex})
    rows.append({"strategy": c, "status": "failed", "RMS_xy": np.nan})
    df = pd.DataFrame(rows)
    assert left_path(df).tolist() == [True, False, False], df
    study = df.assign(
        **{"disturbance.mean": 5.0, "disturbance.t1": 0.4, "disturbance.entry": "force", "neso": False},
        neso_on=False,
        trajectory_name="circle",
        speed=1.0,
        h=1e-3,
        record_dt=1e-2,
        entry="force",
        window_length=0.2,
    )
    caption = summarize(study.assign(seed=0)).caption
    A, B, C = (style.name(x) for x in STRATEGIES)
    assert "Left the path (largest position error above R = 2.5 m" in caption, caption
    assert f"{A} force mean 5 NESO off: 1 runs, largest error 3 m" in caption, caption
    assert "back within 0.1 m at the end in 1 (RMS_xy 1 m)" in caption, caption
    assert f"force 5 NESO off: {A} lost, {B} 1, {C} n/a" in caption, caption
    assert "h = 0.001 s; recorded at 100 Hz" in caption, caption  # the record its peaks are read from


def test_seed_means_and_the_steps_the_seeds_do_not_explain():
    d = pd.DataFrame({"w": [1, 1, 1, 2, 2, 2, 3, 3, 3], "y": [1.0, 1.2, 0.8, 1.05, 1.25, 0.85, 3.0, 3.1, 2.9]})
    m = seed_means(d, ["w"], "y")
    assert m["mean"].tolist() == pytest.approx([1.0, 1.05, 3.0]) and m.n.tolist() == [3, 3, 3]
    assert m.sd.iloc[0] == pytest.approx(0.2) and m.se.iloc[0] == pytest.approx(0.2 / np.sqrt(3))
    steps = seed_steps(m.w, m["mean"], m.se)
    assert [s[3] for s in steps] == [False, True]  # 1 -> 2 inside the seed band, 2 -> 3 beyond it
    single = seed_means(d.groupby("w").head(1), ["w"], "y")
    assert not any(s[3] for s in seed_steps(single.w, single["mean"], single.se))  # one seed: no effect


NEW = "zz_new_law"  # a controller the paper does not have, with a spare style


@pytest.fixture
def new_controller(monkeypatch):
    colour, dashes = next(style.spare_styles())
    monkeypatch.setitem(style.LINES, NEW, ("New law (NL)", colour, style._linestyle(dashes)))
    return colour


def _study(key: str, values, controllers, **fixed) -> pd.DataFrame:
    rows = []
    for c in controllers:
        for p in ("circle", "square"):
            for i, v in enumerate(values):
                for seed in range(3):
                    rms = 0.1 * (1 + i) * (1 + controllers.index(c)) + 0.001 * seed
                    rows.append(
                        {"status": "ok", "strategy": c, "controller": c, "trajectory_name": p, key: v, "seed": seed}
                        | {
                            "RMS_xy": rms,
                            "u_peak": 10.0,
                            "neso_on": True,
                            "speed": 0.5,
                            "h": 1e-3,
                            "record_dt": 1e-2,
                            "entry": "force",
                        }
                        | fixed
                    )
    df = pd.DataFrame(rows)
    df.attrs["swept"] = {key: {"default": values[0], "label": key, "unit": ""}}
    return df


@pytest.mark.parametrize(
    "study,key,values",
    [("omega0", "observer.omega0", [50.0, 150.0, 300.0]), ("saturation", "sim.u_max", [float("inf"), 24.0, 12.0])],
)
def test_a_study_draws_and_states_every_controller_it_ran(new_controller, study, key, values):
    """A fourth controller in a study's table is drawn in its own style and named in the caption."""
    import importlib

    df = _study(key, values, [*STRATEGIES, NEW])
    with plt.rc_context(style.STYLE):
        out = importlib.import_module(f"replication.analysis.studies.{study}").summarize(df)
    colours = {line.get_color() for a in out.figure.axes for line in a.get_lines()}
    assert new_controller in colours and {style.colour(c) for c in STRATEGIES} <= colours
    assert "New law" in out.caption, out.caption
    plt.close(out.figure)


SWEEPS_CONTROLLERS = [
    s for s in layout.studies() if "controller" in layout.option("study", s)["hydra"]["sweeper"]["params"]
]


@pytest.mark.parametrize("study", SWEEPS_CONTROLLERS)
def test_a_study_that_sweeps_controllers_sweeps_the_papers_three(study):
    """Every study that sweeps the controller sweeps the paper's three strategies, discovered (compose's
    ${strategies:} resolver, paper.STRATEGIES): a controller added to conf/controller/ (the deployed variants)
    must enter neither the Monte Carlo seed band nor the comparisons of the studies."""
    from replication.analysis.studies.aggregate import study_params
    from replication.running.compose import study_grid

    assert len(SWEEPS_CONTROLLERS) >= 7  # digital, disturbance, mismatch, montecarlo, omega0, saturation, step
    params = study_params(study)
    assert study_grid(study, "controller") == list(STRATEGIES)
    assert params["controller"] == ",".join(STRATEGIES)  # what the sweep record holds and aggregate checks
