# @package _global_
# The paper's 54-run protocol under a plausible embedded setting (beyond the paper): the default reading of
# every open choice, a 1 kHz controller, the Qbot 2 sensor set (encoders, pose noise), the +-12 V supply and a
# 1 ms motor-driver lag.  dV/dt stays measured (an accelerometer, as D-VDOT assumes): with the NESO's x2^ in
# its place and the rest of this profile every strategy diverges within 20 ms (circle, 0.25 m/s; without the
# sensor set and the lag the NESO's x2^ with +-12 V tracks: the digital study, REPORT sections 11 and 12).
# The plant is integrated at the sample period by the exponential integrator (sim.integrator=exponential,
# engine/exponential.py: under the zero-order hold the currents, velocities, heading, wheel angles and the
# driver are linear with a constant input and are solved exactly over each step), not by RK4 at a tenth of it.
# Select with reading=digital_1khz.
defaults:
  - /reading/default@reading
  - /sensing/qbot2
  - _self_

digital:
  sample_time: 1.0e-3
  actuator_lag: 1.0e-3
sim:
  step: ${digital.sample_time}
  integrator: exponential
  u_max: 12.0
