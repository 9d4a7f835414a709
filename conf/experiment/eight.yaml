# @package _global_
# Section 4.2, Example 2: figure-eight trajectory (Figures 9-13; Tables 4 and 7).
# x = 2 sin(a t), y = sin(2 a t) from the robot pose (0.5, 0, 0) at lap-mean speeds 0.25, 0.5 and
# 1.0 m/s, the three strategies, NESO off and on: 18 runs.
defaults:
  - override /trajectory: eight

hydra:
  sweeper:
    params:
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      speed_level: 0,1,2
      neso: false,true
