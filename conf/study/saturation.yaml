# @package _global_
# Beyond the paper: an armature-voltage limit (the paper's future work). All strategies, NESO on,
# the three paths at their highest speed; u_max = inf gives the peak voltages each strategy needs.
study: saturation
speed_level: 2
sim:
  step: 1.0e-4   # a clipped u exposes the electrical pole R_m/L_m = 14890 1/s (see params.py)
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
      sim.u_max: inf,24.0,12.0,6.0
      controller: group2,group1,proposed
      trajectory: circle,eight,square
