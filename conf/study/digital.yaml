# @package _global_
# Would it work on the robot?  The three strategies on the three paths at the middle speed, NESO on, with a
# digital controller: sample rate 10 kHz down to 100 Hz, three sources of dV/dt (measured acceleration, the
# NESO's x2^, a filtered difference of the encoder velocity), two sensor sets (exact; Qbot 2 encoders and
# pose noise) and the voltage unlimited or at the +-12 V supply.  The plant is integrated at 1e-4 s, which
# every sample time is a multiple of (and which the step check requires with a voltage limit).
defaults:
  - /study_defaults
  - _self_

study_title: "Digital implementation: sample rate, dV/dt source, sensing"
sim:
  step: 1.0e-4
hydra:
  sweeper:
    params:
      digital.sample_time: 1e-4,2e-4,5e-4,1e-3,2e-3,5e-3,1e-2
      digital.dvdt_source: measured,neso,difference
      +sensing: ideal,qbot2
      sim.u_max: inf,12.0
      controller: glob(*)
      trajectory: circle,eight,square
