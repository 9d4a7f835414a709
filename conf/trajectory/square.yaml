# Section 4.3: square of side 2, counter-clockwise from (2, 0) heading +y; robot starts at (2, 0, 0) (D-CORNER).
name: square
initial_pose: [2.0, 0.0, 0.0]
side: 2.0
start: [2.0, 0.0]
speeds: [0.15, 0.3, 0.6]   # the paper's three speeds for this path [m/s]
