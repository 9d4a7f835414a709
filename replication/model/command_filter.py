"""How the dynamic laws obtain V_c, dV_c/dt and d2V_c/dt2 (the paper does not say: deviation D-VCDOT).

Every dynamic law (39)-(40) and both baselines need dV_c/dt and d2V_c/dt2 of the kinematic command.
Differentiating the kinematic laws analytically along the closed loop would need d3/dt3 of the pose
and would differentiate sgn(zeta) and the square's heading steps (Dirac terms); a Simulink Derivative
block would differentiate numerically.  We pass the raw command V_c^raw through a critically damped
second-order filter, one per channel (command-filtered backstepping):

    d2Vf/dt2 = wf^2 (V_c^raw - Vf) - 2 wf dVf/dt,     Vf(0) = V_c^raw(0), dVf/dt(0) = 0,

and hand (Vf, dVf/dt, d2Vf/dt2) to the dynamic law as (V_c, dV_c/dt, d2V_c/dt2): they are exact
derivatives of the signal actually tracked, bounded even at the square's corners.  The price is a lag
of about 2/wf seconds between V_c^raw and V_c; ``command_filter.omega`` sets wf.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..jit import njit
from ..schema import param


@dataclass(frozen=True)
class CommandFilterParams:
    """Second-order command filter that supplies V_c and its two derivatives (D-VCDOT)."""

    omega: float = param(200.0, gt=0, unit="rad/s")  # natural frequency, critically damped
    # D-INIT: the filter starts on the kinematic law's V_c^raw(0) (so e_V(0) = -V_c(0) for the robot at rest),
    # or at rest like the robot (V_c(0) = 0, e_V(0) = 0); its derivatives start at 0 either way
    start: Literal["command", "rest"] = "command"


@njit(inline="always")
def filter_accel(raw, vf, dvf, wf):
    """d2Vf/dt2 for one channel."""
    return wf * wf * (raw - vf) - 2.0 * wf * dvf
