# Print the embodiment: DoF, joints and limits, keypoint map, fingertips, contact bodies, mass.
defaults:
  - info_schema
  - _self_

run: maniptrans.app.info_stage  # the stage: a function (cfg, run_dir) -> result dict
