# @package _global_
# Disturbance amplitude (mean of f; paper: 5) and window position (length 0.2 of the run), both entry
# readings, all strategies, NESO off and on; circle at 1.0 m/s; 4 disturbance seeds (under the force reading
# one seed's RMS moves by more than most of the differences looked for).
defaults:
  - /study_defaults
  - _self_

study_title: "Disturbance amplitude and window"
speed_level: 2
disturbance:
  t2: ${plus:${disturbance.t1},0.2}
hydra:
  sweeper:
    params:
      disturbance.mean: 0.0,5.0,50.0,500.0
      disturbance.t1: 0.1,0.4,0.7
      disturbance.entry: lumped,force
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      neso: false,true
      seed: range(0,4)
