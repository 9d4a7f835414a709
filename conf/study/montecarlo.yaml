# @package _global_
# Monte Carlo over the disturbance seed for each cell of Tables 3-8: the default reading's seed band
# (analysis/errors.py; the caption counts the seeds and cells run).  The paper's three strategies, not
# glob(*): a controller added to conf/controller/ must not enter the paper's band.  Signals are recorded every 0.5 s only
# (the RMS is still computed at every step).
defaults:
  - /study_defaults
  - _self_

study_title: "Monte Carlo over the disturbance seed"
sim:
  record_dt: 0.5
hydra:
  sweeper:
    params:
      trajectory: circle,eight,square
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      speed_level: 0,1,2
      neso: false,true
      seed: range(0,30)
