# @package _global_
# Beyond the paper: the true mass and inertia off by +-20 % from the controllers' model, all
# strategies, NESO off and on, circle and square at their middle speed.
study: mismatch
sim:
  step: 1.0e-4   # a mass error exposes part of the electrical pole (see params.py)
hydra:
  sweep:
    dir: results/ablations/${study}
    subdir: ${hydra:job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [study]
  sweeper:
    params:
      mismatch.m_factor: 0.8,1.0,1.2
      mismatch.I_factor: 0.8,1.0,1.2
      controller: group2,group1,proposed
      neso: false,true
      trajectory: circle,square
