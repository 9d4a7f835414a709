# Everything as printed wherever the paper prints it; the choices it does not print keep the defaults
# (D-REACH, D-INIT, D-DIST, D-SPEED, edot_floor).  D-ADAPT: the printed law lost its minus sign in the
# extraction (READING.md); as printed with the sign restored it is the default leaky law.  D-PQ: Table 2
# (the table of simulation parameters) rather than Remark 4.
defaults:
  - default
  - _self_

aitsmc_surface: printed
vc_form: printed
