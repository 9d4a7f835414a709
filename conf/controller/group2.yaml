# Group 2: classical kinematic law + AITSMC (ref. [17] as printed in Section 4).
name: group2
kinematic:
  kx: 10.0
  ky: 10.0
  ktheta: 7.0
dynamic:
  lambda1: 4.0
  lambda2: 4.0
  m_ratio: 0.7142857142857143   # m1/m2 = 5/7
  alpha: 0.55
  beta: 4.0
  k: 0.05
  gamma0: 0.0
  surface: ${reading.aitsmc_surface}   # D-AITSMC
  adaptive_law: ${reading.adaptive_law}   # D-ADAPT
