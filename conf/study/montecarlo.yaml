# @package _global_
# Monte Carlo over the disturbance seed: 30 seeds for each of the 54 cells of Tables 3-8 (1,620 runs).
# Signals are recorded every 0.5 s only (the RMS is still computed at every step).
study: montecarlo
sim:
  record_dt: 0.5
hydra:
  sweep:
    dir: results/ablations/${study}
    subdir: ${hydra:job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [study]
  sweeper:
    params:
      trajectory: circle,eight,square
      controller: group2,group1,proposed
      speed_level: 0,1,2
      neso: false,true
      seed: range(0,30)
