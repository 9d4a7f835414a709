# @package reading
# D-DIST: the disturbance window as times, [10, 15) s in every run (as a Simulink model with a fixed window
# would have it), instead of [0.4, 0.6) of each run.  A run shorter than 15 s sees part of it, one shorter
# than 10 s none.  Select with +window=seconds.
disturbance_window: seconds
disturbance_t1: 10.0
disturbance_t2: 15.0
