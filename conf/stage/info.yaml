# Print the embodiment: DoF, joints and limits, keypoint map, fingertips, contact bodies, mass.
defaults:
  - info_schema
  - _self_
