"""The abstract's "overcomes the singularity problem", on the full closed loop (circle, 0.5 m/s, proposed law).

With the reaching terms inside (beta/q1) |de|^(1-q1) (reaching = proof, D-REACH) and Table 2's q1 = 7/5 > 1 the
law is singular at de = 0; the package floors |de| at controller.dynamic.edot_floor.  A singular law shows as
a control peak that grows as the floor shrinks and that depends on the step; a nonsingular one as neither.
The config check ties the floor to the step: the gain (beta/q1) floor^(1-q1) times the step must stay below 1.
"""

from __future__ import annotations

import pytest

from replication.engine.params import ConfigError, RunParams
from replication.engine.simulation import run_params
from replication.running.compose import compose_all


def u_peak(*overrides):
    cfg = compose_all([["controller=proposed", "trajectory=circle", "sim.laps=0.25", *overrides]])[0]
    s = run_params(RunParams.from_cfg(cfg)).signals
    return float(max(abs(s["u_r"]).max(), abs(s["u_l"]).max()))


def test_proof_placement_with_q1_above_one_is_singular():
    """Peak |u| [V] grows by > 20 % from floor 0.1 to 1e-5 and differs by > 10 % between h = 1e-3 and 2.5e-4."""
    big, small = u_peak("controller.dynamic.edot_floor=0.1"), u_peak("controller.dynamic.edot_floor=1e-5")
    fine = u_peak("controller.dynamic.edot_floor=1e-5", "sim.step=2.5e-4")
    assert small > 1.2 * big, (big, small)
    assert abs(small / fine - 1) > 0.1, (small, fine)


@pytest.mark.parametrize(
    "law", [["controller.dynamic.reaching=nonsingular"], ["controller.dynamic.p1=1.5", "controller.dynamic.q1=0.5"]]
)
def test_nonsingular_readings_do_not_depend_on_the_floor(law):
    """The nonsingular placement never uses the floor; with q1 < 1, |de|^(1-q1) -> 0 at de = 0: peak |u|
    within 1 % for floors 0.1 and 1e-5."""
    big, small = u_peak(*law, "controller.dynamic.edot_floor=0.1"), u_peak(*law, "controller.dynamic.edot_floor=1e-5")
    assert abs(small / big - 1) < 0.01, (law, big, small)


def test_step_check_ties_the_floor_to_the_step():
    """floor 1e-6: gain 10/1.4 * (1e-6)^(-0.4) = 1794 1/s, so h = 1e-3 s is rejected and h = 2.5e-4 s accepted."""
    bad = compose_all([["controller.dynamic.edot_floor=1e-6", "sim.step=1e-3"]])[0]
    with pytest.raises(ConfigError, match=r"controller\.dynamic\.edot_floor.*1794"):
        RunParams.from_cfg(bad)
    RunParams.from_cfg(compose_all([["controller.dynamic.edot_floor=1e-6", "sim.step=2.5e-4"]])[0])
