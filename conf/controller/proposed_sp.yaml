# This Paper for a digital controller, variant (a) (beyond the paper; REPORT.md Appendix K.1): Theorem 1's
# kinematic law and Theorem 2's surface and reaching law designed on the singularly perturbed model
# (L_m -> 0, model/singular_perturbation.py), where the velocity loop has relative degree one in the voltage
# (model/ptnftsmc_sp.py): it needs no dV/dt and cancels no electrical pole.  Gains as Table 2 (the laws'
# defaults); the readings steer it as they steer the paper's law.
defaults:
  - /law/theorem1@kinematic
  - /law/ptnftsmc_sp@dynamic
  - _self_

name: proposed_sp
label: This Paper, singularly perturbed (PTNFTSMC-SP)
style: {colour: "#6a3d9a", dashes: [3, 1, 1, 1]}
kinematic:
  vc_form: ${reading.vc_form}   # D-VC
dynamic:
  eps: ${controller.kinematic.eps}   # D-EPS
  p1: ${reading.p1}   # D-PQ
  q1: ${reading.q1}   # D-PQ
  reaching: ${reading.reaching}   # D-REACH
