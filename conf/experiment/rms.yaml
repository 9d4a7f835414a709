# @package _global_
# Section 4.4: the RMS comparison of Tables 3-8 pools the runs of the circle, eight and square
# experiments (54 runs); it changes no setting of its own.
#   python -m replication.batch --experiment rms
experiment_runs: [circle, eight, square]
