# This paper: Theorem 1 kinematic law + Theorem 2 PTNFTSMC, Table 2.
name: proposed
kinematic:
  eps: 0.5
  T1: 2.0
  T2: 2.0
  k1: 4.0
  k2: 8.0
  b7: 0.01
  vc_form: ${reading.vc_form}   # D-VC
  sign_layer: 0.0      # sat() layer for sgn(zeta); 0 = sgn (D-SAT)
dynamic:
  eps: ${controller.kinematic.eps}   # Table 2 has one epsilon (0.5) for both theorems
  T3: 0.5
  alpha: 30.0
  beta: 10.0
  p1: ${reading.p1}   # D-PQ
  q1: ${reading.q1}   # D-PQ
  c4: 0.01
  sat_layer: 0.05          # Remark 5 boundary layer (D-SAT)
  reaching: ${reading.reaching}   # D-REACH
  edot_floor: ${reading.edot_floor}   # D-REACH
