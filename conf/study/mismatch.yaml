# @package _global_
# Beyond the paper: the true mass and inertia off by +-20 % from the controllers' model, all
# strategies, NESO off and on, circle and square at their middle speed.
defaults:
  - /study_defaults
  - _self_

study_title: "Model mismatch: mass and inertia +-20 % (beyond the paper)"
sim:
  step: 1.0e-4   # a mass error exposes part of the electrical pole (see params.py)
hydra:
  sweeper:
    params:
      mismatch.m_factor: 0.8,1.0,1.2
      mismatch.I_factor: 0.8,1.0,1.2
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      neso: false,true
      trajectory: circle,square
