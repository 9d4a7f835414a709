# @package reading
# D-DIST: the Gaussian noise drawn at every integration step (a Random Number block at the solver's rate)
# instead of every 0.1 s.  Select with +noise=step.
disturbance_sample_time: ${sim.step}
