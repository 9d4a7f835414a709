# @package _global_
# NESO bandwidth omega0 (paper: 150 rad/s), all strategies with NESO feedforward, under the "force"
# disturbance reading (under the default "lumped" reading the disturbance is too small for NESO to matter),
# over 5 disturbance seeds: under the force reading one seed's RMS moves by more than the bandwidth does.
defaults:
  - /study_defaults
  - _self_

study_title: "NESO bandwidth omega0"
neso: true
disturbance:
  entry: force
hydra:
  sweeper:
    params:
      observer.omega0: 25,50,100,150,300
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      trajectory: circle,square
      seed: range(0,5)
