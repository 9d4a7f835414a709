# @package _global_
# epsilon of Lemma 1 (shared by Theorem 1 and Theorem 2, Table 2: 0.5), proposed strategy, NESO on,
# the three paths at their middle speed.
defaults:
  - /study_defaults
  - _self_

study_title: "epsilon of Lemma 1"
hydra:
  sweeper:
    params:
      controller.kinematic.eps: 0.1,0.3,0.5,0.7,0.9
      trajectory: circle,eight,square
