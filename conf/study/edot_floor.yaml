# @package _global_
# D-REACH: the floor of |de| inside (beta/q1) |de|^(1-q1) (not in the paper; default 1e-3) against the step,
# for both placements of the reaching terms and both exponent sets (Table 2: p1 = 5/3, q1 = 7/5; Remark 4:
# p1 = 1.5, q1 = 0.5), proposed strategy, the three paths at the middle speed, NESO on.  With reaching =
# proof and q1 > 1 the gain near de = 0 is (beta/q1) floor^(1-q1); the config check rejects a floor whose
# gain times the step exceeds 1 (those jobs are failed rows, the tie between the floor and the step).
defaults:
  - /study_defaults
  - _self_

study_title: "Singularity: the floor of |de| in the reaching terms"
sim:
  record_dt: 1.0e-3   # u_peak from the 1 kHz record: the 100 Hz one misses the top of the corner spikes
hydra:
  sweeper:
    params:
      reading.edot_floor: 1e-6,1e-5,1e-4,1e-3,1e-2,1e-1
      sim.step: 1e-3,2.5e-4
      reading.reaching: proof,nonsingular
      +exponents: table2,remark4
      trajectory: circle,eight,square
