# Group 1: classical kinematic law + FTNFTSMC (ref. [36] as printed in Section 4).
name: group1
kinematic:
  kx: 10.0
  ky: 10.0
  ktheta: 7.0
dynamic:
  lambda1: 0.5
  lambda2: 0.5
  gamma1: 2.5
  gamma2: 1.6666666666666667
  Kp: 20.0
  Kd: 20.0
  c1: 0.5
  c2: 1.5
