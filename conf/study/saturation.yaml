# @package _global_
# Beyond the paper: an armature-voltage limit (the paper's future work). All strategies, NESO on,
# the three paths at their highest speed; u_max = inf gives the peak voltages each strategy needs; the limits
# double up to the square's corner peaks (the caption gives them), so that a limit falls where each effect lies.
defaults:
  - /study_defaults
  - _self_

study_title: "Input saturation (beyond the paper)"
speed_level: 2
sim:
  step: 1.0e-4   # a clipped u exposes the electrical pole R_m/L_m = 14890 1/s (see params.py)
  record_dt: 1.0e-3   # u_peak from the 1 kHz record: the 100 Hz one misses the top of the corner spikes
hydra:
  sweeper:
    params:
      sim.u_max: inf,192.0,96.0,48.0,24.0,12.0,6.0
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      trajectory: circle,eight,square
