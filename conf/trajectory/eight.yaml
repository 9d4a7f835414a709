# Section 4.2: x = 2 sin(a t), y = sin(2 a t), robot starts at (0.5, 0, 0) (the sign of 0.5 may be lost: D-EIGHT0).
name: eight
initial_pose: ["${reading.eight_x0}", 0.0, 0.0]
amp_x: 2.0
amp_y: 1.0
eight_speed: ${reading.eight_speed}   # "speed" is the lap-mean speed (D-SPEED); peak: the maximum speed along the lap
speeds: [0.25, 0.5, 1.0]   # the paper's three speeds for this path [m/s]
