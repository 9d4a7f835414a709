# @package _global_
# Section 4.1, Example 1: circular trajectory (Figures 4-8; Tables 3 and 6).
# Circle of radius 2.5 about (0, 3.5) from the robot pose (0, 0, 0) at 0.25, 0.5 and 1.0 m/s,
# the three strategies, NESO off and on: 18 runs.
#   python -m replication.simulate -m +experiment=circle      (one process per run)
#   python -m replication.batch --experiment circle           (one process, what `make` uses)
defaults:
  - override /trajectory: circle

hydra:
  sweeper:
    params:
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      speed_level: 0,1,2
      neso: false,true
