# @package _global_
# Integration step (default 1e-3 s from the convergence study) for all strategies at the highest
# speed; 2e-3 s makes RK4 unstable for some runs, which must appear as failed jobs, not stop the sweep.
defaults:
  - /study_defaults
  - _self_

study_title: "Integration step"
speed_level: 2
hydra:
  sweeper:
    params:
      sim.step: 2e-3,1e-3,5e-4,2.5e-4
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      trajectory: circle,eight,square
