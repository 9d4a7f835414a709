# Section 4.1: circle of radius 2.5 about (0, 3.5), robot starts at (0, 0, 0) (D-CIRCLE).
name: circle
initial_pose: [0.0, 0.0, 0.0]
radius: 2.5
center_y: 3.5
speeds: [0.25, 0.5, 1.0]   # the paper's three speeds for this path [m/s]
