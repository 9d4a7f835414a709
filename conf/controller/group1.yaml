# Group 1: classical kinematic law + FTNFTSMC (ref. [36]); gains as printed in Section 4 (the laws'
# defaults: model/kinematic.py ClassicalKinematicParams, model/sliding_mode.py FTNFTSMCParams).
defaults:
  - /law/classical@kinematic
  - /law/ftnftsmc@dynamic
  - _self_

name: group1
label: Group 1 (FTNFTSMC)
style: {colour: "#d95f02", dashes: [6, 2, 1, 2]}
