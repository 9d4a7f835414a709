# @package _global_
# sat() boundary layer of Remark 5 (not given; default 0.05), proposed strategy, NESO on.
# c4 is raised from Table 2's 0.01 to 1.0 so that the switching term is large enough to chatter.
defaults:
  - /study_defaults
  - _self_

study_title: "sat() boundary layer"
controller:
  dynamic:
    c4: 1.0
sim:
  record_dt: 1.0e-3   # record at the step: the chattering of u is invisible at 10 ms
hydra:
  sweeper:
    params:
      controller.dynamic.sat_layer: 0.0,0.01,0.05,0.2,1.0
      trajectory: circle,eight,square
