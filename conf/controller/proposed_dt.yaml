# This Paper for a digital controller, variant (c) (beyond the paper; REPORT.md Appendix K.2): Theorem 1's
# kinematic law and Theorem 2's surface designed in discrete time on the singularly perturbed model sampled
# exactly under the hold, with the motor driver's lag in the model, a discrete predefined-time reaching law
# and the NESO discretised at the sample period (model/ptnftsmc_dt.py).  Needs digital.sample_time > 0.
# Gains as Table 2 (the laws' defaults); the readings steer it as they steer the paper's law.
defaults:
  - /law/theorem1@kinematic
  - /law/ptnftsmc_dt@dynamic
  - _self_

name: proposed_dt
label: This Paper, discrete-time (PTNFTSMC-DT)
style: {colour: "#e31a1c", dashes: [8, 2]}
kinematic:
  vc_form: ${reading.vc_form}   # D-VC
dynamic:
  eps: ${controller.kinematic.eps}   # D-EPS
  p1: ${reading.p1}   # D-PQ
  q1: ${reading.q1}   # D-PQ
  driver_lag: ${digital.actuator_lag}   # its design model's driver: the one the run simulates
