# Section 4.1: circle of radius 2.5 about (0, 3.5) from the robot pose (0, 0, 0) (D-CIRCLE); the path's
# parameters default to model/paths/circle.py CircleParams.
defaults:
  - /path/circle@_here_
  - _self_

label: circular
speeds: [0.25, 0.5, 1.0]   # the speed levels of speed_level 0, 1, 2 [m/s] (the paper's)
