# @package _global_
# Predefined times T1, T2, T3 in the closed loop (proposed strategy, circle at 0.5 m/s, NESO on):
# measured settling of zeta, e_x/e_theta and S against each bound over four initial poses.
#   python -m replication.simulate -m +study=predefined_times hydra/launcher=local
defaults:
  - /study_defaults
  - _self_

study_title: "Predefined times T1, T2, T3 in the closed loop"
sim:
  laps: 0.5
hydra:
  sweeper:
    params:
      controller.kinematic.T1: 1.0,2.0,4.0
      controller.kinematic.T2: 0.5,1.0,2.0,4.0
      controller.dynamic.T3: 0.25,0.5,1.0
      trajectory.initial_pose: "[0.0,0.0,0.0],[1.0,-1.0,0.5],[-2.0,0.0,-1.0],[3.0,3.0,2.5]"
