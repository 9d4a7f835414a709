# @package digital
# A plausible Qbot 2 sensor set: the Kobuki base's wheel encoders (52 counts per motor revolution x 49.58
# gear ratio = 2578.33 counts per wheel revolution) and a pose measurement with 1 mm and 0.01 rad of white
# noise per sample (indoor motion capture or odometry fusion; the paper names no sensor).  Select with
# +sensing=qbot2.
encoder_counts: 2578.33
pose_noise_xy: 1.0e-3
pose_noise_theta: 1.0e-2
