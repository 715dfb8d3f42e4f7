# Stage 2: a residual policy on top of the frozen imitator(s) makes the object follow its reference.
defaults:
  - residual_schema
  - _self_

env:
  task: residual
  num_envs: 256
  curriculum:
    threshold_frames: 3200
