# @package _global_
# Monte Carlo over the disturbance seed: 30 seeds for each of the 54 cells of Tables 3-8 (1,620 runs).
# Signals are recorded every 0.5 s only (the RMS is still computed at every step).
defaults:
  - /study_defaults
  - _self_

study_title: "Monte Carlo over the disturbance seed (30 seeds x 54 cells)"
sim:
  record_dt: 0.5
hydra:
  sweeper:
    params:
      trajectory: circle,eight,square
      controller: glob(*)
      speed_level: 0,1,2
      neso: false,true
      seed: range(0,30)
