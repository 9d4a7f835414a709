"""Replication package for Zhao, Zheng, Xu, Si, Zhang (2025), Mathematics 13(4), 649.

Where is what (each module is named for the paper's object it implements):

- ``nonlinearities``  sig, sat, fal and the predefined-time gains of Lemma 1 (shared by all laws)
- ``plant``           full-order WMR + DC-motor physics, eqs (3)-(6), and the reduced model (7)
- ``disturbance``     the Gaussian disturbance of Section 4.1 and the levels at which it can enter
- ``trajectory``      circle, figure-eight and right-angle references of Sections 4.1-4.3
- ``kinematic``       Theorem 1 (eqs 14-17) and the classical kinematic law of Groups 1 and 2
- ``command_filter``  how V_c, dV_c/dt and d2V_c/dt2 are formed for the dynamic laws
- ``sliding_mode``    Theorem 2 PTNFTSMC (35-40), Group 1 FTNFTSMC, Group 2 AITSMC
- ``observer``        the NESO, eqs (24)-(30)
- ``params``          frozen parameter dataclasses (fields = YAML keys) and their range checks
- ``simulation``      the closed loop and its fixed-step integrator
- ``metrics``         RMS_xy and RMS_theta of Section 4
- ``result``          the one result type, saved with its resolved config
- ``simulate``        the Hydra entry point (``python -m replication.simulate``)
"""
