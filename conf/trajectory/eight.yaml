# Section 4.2: x = 2 sin(a t), y = sin(2 a t) from the robot pose (0.5, 0, 0) (the sign of 0.5 may be lost:
# D-EIGHT0); the path's parameters default to model/paths/eight.py EightParams.
defaults:
  - /path/eight@_here_
  - _self_

label: eight-shaped
initial_pose: ["${reading.eight_x0}", 0.0, 0.0]
eight_speed: ${reading.eight_speed}   # "speed" is the lap-mean speed (D-SPEED); peak: the maximum along the lap
speeds: [0.25, 0.5, 1.0]   # the speed levels of speed_level 0, 1, 2 [m/s] (the paper's)
