# Group 2: classical kinematic law + AITSMC (ref. [17]); gains as printed in Section 4 (the laws'
# defaults: model/kinematic.py ClassicalKinematicParams, model/sliding_mode.py AITSMCParams).
defaults:
  - /law/classical@kinematic
  - /law/aitsmc@dynamic
  - _self_

name: group2
label: Group 2 (AITSMC)
style: {colour: "#1b9e77", dashes: [5, 2]}   # teal: a hue of its own (greys are for marks that are not data)
dynamic:
  surface: ${reading.aitsmc_surface}   # D-AITSMC
  adaptive_law: ${reading.adaptive_law}   # D-ADAPT
