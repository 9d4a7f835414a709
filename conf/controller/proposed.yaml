# This paper: Theorem 1 kinematic law + Theorem 2 PTNFTSMC.  The laws' parameters default to Table 2
# (model/kinematic.py Theorem1Params, model/sliding_mode.py PTNFTSMCParams); set here only what differs.
defaults:
  - /law/theorem1@kinematic
  - /law/ptnftsmc@dynamic
  - _self_

name: proposed
label: This Paper (PTNFTSMC)
style: {colour: "#1f3c88", dashes: []}   # solid
kinematic:
  vc_form: ${reading.vc_form}   # D-VC
dynamic:
  eps: ${controller.kinematic.eps}   # Table 2 has one epsilon (0.5) for both theorems (D-EPS)
  p1: ${reading.p1}   # D-PQ
  q1: ${reading.q1}   # D-PQ
  reaching: ${reading.reaching}   # D-REACH
  edot_floor: ${reading.edot_floor}   # D-REACH
