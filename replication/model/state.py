"""The named layout of the closed-loop state vector and of the recorded output signals.

One table each; the index constants ``X.<name>`` and ``Y.<name>`` are global named tuples of ints, which
numba freezes as compile-time constants (``x[X.theta]`` costs what ``x[2]`` costs).  Units go into the
result file (``SimResult.to_pandas()``).
"""

from __future__ import annotations

from collections import namedtuple

# (name, unit, meaning): all state of the closed loop (laws are functions of (t, x, u, params))
STATE_LAYOUT = (
    ("x", "m", "robot position"),
    ("y", "m", "robot position"),
    ("theta", "rad", "robot heading"),
    ("v", "m/s", "linear velocity"),
    ("omega", "rad/s", "angular velocity"),
    ("i_r", "A", "right armature current"),
    ("i_l", "A", "left armature current"),
    ("z", "m", "integral of phi_x in zeta = e_x + z (17)"),
    ("v_c", "m/s", "command filter output V_c"),
    ("omega_c", "rad/s", "command filter output V_c"),
    ("dv_c", "m/s^2", "dV_c/dt"),
    ("domega_c", "rad/s^2", "dV_c/dt"),
    ("xh1_v", "m/s", "NESO x1^"),
    ("xh1_w", "rad/s", "NESO x1^"),
    ("xh2_v", "m/s^2", "NESO x2^"),
    ("xh2_w", "rad/s^2", "NESO x2^"),
    ("F_hat_v", "m/s^3", "NESO x3^ (estimate of F_m)"),
    ("F_hat_w", "rad/s^3", "NESO x3^ (estimate of F_m)"),
    ("ai_v", "m/s^2", "AITSMC surface integral"),
    ("ai_w", "rad/s^2", "AITSMC surface integral"),
    ("gamma_v", "-", "AITSMC adaptive gain"),
    ("gamma_w", "-", "AITSMC adaptive gain"),
    # the first-order variants of the proposed law (model/ptnftsmc_sp.py, model/ptnftsmc_dt.py)
    ("Ei_v", "m", "first-order variants: Int e_v dt, the error variable of their surface"),
    ("Ei_w", "rad", "first-order variants: Int e_omega dt"),
    ("vh_v", "m/s", "first-order ESO: estimate of v"),
    ("vh_w", "rad/s", "first-order ESO: estimate of omega"),
    ("F0_hat_v", "m/s^2", "first-order ESO: estimate of F_0 of the singularly perturbed model"),
    ("F0_hat_w", "rad/s^2", "first-order ESO: estimate of F_0 of the singularly perturbed model"),
    ("ua_r", "V", "discrete-time variant: its model of the motor driver's right output"),
    ("ua_l", "V", "discrete-time variant: its model of the motor driver's left output"),
    # digital implementation (sim_params.DigitalParams); constant in a continuous-controller run
    ("phi_r", "rad", "right wheel angle (what the encoder counts)"),
    ("phi_l", "rad", "left wheel angle (what the encoder counts)"),
    ("u_hold_r", "V", "sampled controller: right voltage held since the last sample"),
    ("u_hold_l", "V", "sampled controller: left voltage held since the last sample"),
    ("u_act_r", "V", "motor-driver output (first-order lag of the command)"),
    ("u_act_l", "V", "motor-driver output (first-order lag of the command)"),
    ("enc_r", "rad", "quantised right wheel angle at the last sample"),
    ("enc_l", "rad", "quantised left wheel angle at the last sample"),
    ("v_meas", "m/s", "velocity measured at the last sample"),
    ("w_meas", "rad/s", "angular velocity measured at the last sample"),
    ("dv_f", "m/s^2", "filtered difference of the measured v (dvdt_source = difference)"),
    ("dw_f", "rad/s^2", "filtered difference of the measured omega"),
)
# recorded signals computed by the closed loop besides the state
OUTPUT_LAYOUT = (
    ("x_ref", "m", "reference"),
    ("y_ref", "m", "reference"),
    ("theta_ref", "rad", "reference"),
    ("v_ref", "m/s", "reference"),
    ("omega_ref", "rad/s", "reference"),
    ("e_x", "m", "pose error (14)"),
    ("e_y", "m", "pose error (14)"),
    ("e_theta", "rad", "pose error (14)"),
    ("v_c_raw", "m/s", "kinematic law output"),
    ("omega_c_raw", "rad/s", "kinematic law output"),
    ("e_v", "m/s", "velocity error"),
    ("e_omega", "rad/s", "velocity error"),
    ("de_v", "m/s^2", "velocity error derivative"),
    ("de_omega", "rad/s^2", "velocity error derivative"),
    ("u_r", "V", "armature voltage"),
    ("u_l", "V", "armature voltage"),
    ("zeta", "m", "Theorem 1 intermediate variable"),
    ("S_v", "-", "sliding variable (units depend on the law)"),
    ("S_w", "-", "sliding variable (units depend on the law)"),
    ("F_m_v", "m/s^3", "lumped disturbance of (7)"),
    ("F_m_w", "rad/s^3", "lumped disturbance of (7)"),
    ("F0_v", "m/s^2", "lumped disturbance of the singularly perturbed model: dV/dt - A_0 V - B_0 u"),
    ("F0_w", "rad/s^2", "lumped disturbance of the singularly perturbed model: dV/dt - A_0 V - B_0 u"),
    ("dv", "m/s^2", "body acceleration"),
    ("domega", "rad/s^2", "body acceleration"),
    # written by the integrator at each record: the RMS integrals of (44) accumulated at every step, so that
    # the RMS over any interval is exact between records (metrics.interval_rms)
    ("int_e_xy2", "m^2 s", "running Int (e_x^2 + e_y^2) dt"),
    ("int_e_th2", "rad^2 s", "running Int e_theta^2 dt"),
)
STATE_NAMES = tuple(n for n, _, _ in STATE_LAYOUT)
OUT_NAMES = tuple(n for n, _, _ in OUTPUT_LAYOUT)
N_STATE, N_OUT = len(STATE_NAMES), len(OUT_NAMES)
X = namedtuple("StateIndex", STATE_NAMES)(*range(N_STATE))
Y = namedtuple("OutputIndex", OUT_NAMES)(*range(N_OUT))
N_PLANT = X.i_l + 1  # the full-order plant's states come first
UNITS = {"t": "s", **{n: u for n, u, _ in STATE_LAYOUT}, **{n: u for n, u, _ in OUTPUT_LAYOUT}}
# the controller's own states z .. ua_l: integrated in every RK4 stage with a continuous controller,
# advanced by forward Euler at the samples of a sampled one (closed_loop.digital_update)
CTRL_FIRST, CTRL_END = X.z, X.ua_l + 1
