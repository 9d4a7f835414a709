# @package _global_
# NESO bandwidth omega0 (paper: 150 rad/s), all strategies with NESO feedforward, under the "force"
# disturbance reading (under the default "lumped" reading the disturbance is too small for NESO to matter).
study: omega0
neso: true
disturbance:
  entry: force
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
      observer.omega0: 25,50,100,150,300
      controller: group2,group1,proposed
      trajectory: circle,square
