# Section 4.3: square of side 2, counter-clockwise from (2, 0) heading +y; the robot starts at (2, 0, 0)
# (D-CORNER); the path's parameters default to model/paths/square.py SquareParams.
defaults:
  - /path/square@_here_
  - _self_

label: right-angle
speeds: [0.15, 0.3, 0.6]   # the speed levels of speed_level 0, 1, 2 [m/s] (the paper's)
