# @package _global_
# Integration step (default 1e-3 s from the convergence study) for all strategies at the highest
# speed; 2e-3 s makes RK4 unstable for some runs, which must appear as failed jobs, not stop the sweep.
study: step
speed_level: 2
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
      sim.step: 2e-3,1e-3,5e-4,2.5e-4
      controller: group2,group1,proposed
      trajectory: circle,eight,square
