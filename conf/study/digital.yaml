# @package _global_
# Would it work on the robot?  The three strategies on the three paths at the middle speed, NESO on, with a
# digital controller: sample rate 10 kHz down to 100 Hz, three sources of dV/dt (measured acceleration, the
# NESO's x2^, a filtered difference of the encoder velocity), two sensor sets (exact; Qbot 2 encoders and
# pose noise) and the voltage unlimited or at the +-12 V supply.  Every run integrates the plant at its own
# sample period with the exponential integrator (engine/exponential.py: the electrical part, the body and the
# driver solved exactly under the zero-order hold; RK4 would need a step below 0.19 ms there).
defaults:
  - /study_defaults
  - _self_

study_title: "Digital implementation: sample rate, dV/dt source, sensing"
sim:
  step: ${digital.sample_time}
  integrator: exponential
hydra:
  sweeper:
    params:
      digital.sample_time: 1e-4,2e-4,5e-4,1e-3,2e-3,5e-3,1e-2
      digital.dvdt_source: measured,neso,difference
      +sensing: ideal,qbot2
      sim.u_max: inf,12.0
      controller: ${strategies:}   # the paper's three (paper.STRATEGIES; running/compose.py)
      trajectory: circle,eight,square
