# This paper: Theorem 1 kinematic law + Theorem 2 PTNFTSMC, Table 2.
name: proposed
kinematic:
  eps: 0.5
  T1: 2.0
  T2: 2.0
  k1: 4.0
  k2: 8.0
  b7: 0.01
  vc_form: exact       # D-VC
  sign_layer: 0.0      # sat() layer for sgn(zeta); 0 = sgn (D-SAT)
dynamic:
  eps: ${controller.kinematic.eps}   # Table 2 has one epsilon (0.5) for both theorems
  T3: 0.5
  alpha: 30.0
  beta: 10.0
  p1: 1.6666666666666667   # 5/3, Table 2 (D-PQ)
  q1: 1.4                  # 7/5, Table 2 (D-PQ)
  c4: 0.01
  sat_layer: 0.05          # Remark 5 boundary layer (D-SAT)
  reaching: proof          # D-REACH
  edot_floor: 1.0e-3
