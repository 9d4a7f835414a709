# @package _global_
# Section 4.3, Example 3: right-angle (square) trajectory (Figures 14-18; Tables 5 and 8).
# Square of side 2, counter-clockwise from (2, 0) heading +y, robot at (2, 0, 0), at 0.15, 0.3 and
# 0.6 m/s, the three strategies, NESO off and on: 18 runs.
defaults:
  - override /trajectory: square

hydra:
  sweeper:
    params:
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      speed_level: 0,1,2
      neso: false,true
