# Stage 2: a residual policy on top of the frozen imitator(s) makes the object follow its reference.
defaults:
  - residual_schema
  - _self_

env:
  task: residual
  num_envs: 256
  curriculum:
    threshold_frames: 3200
  # any body of a hand touching the object counts for the contact termination (the paper's 'fingers' needs each
  # firm finger's own contact body): flat-hand holds rest on the palms; measured in the README's contact section
  terminations:
    contact_scope: hand
