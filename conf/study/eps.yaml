# @package _global_
# epsilon of Lemma 1 (shared by Theorem 1 and Theorem 2, Table 2: 0.5), proposed strategy, NESO on,
# the three paths at their middle speed.
study: eps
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
      controller.kinematic.eps: 0.1,0.3,0.5,0.7,0.9
      trajectory: circle,eight,square
