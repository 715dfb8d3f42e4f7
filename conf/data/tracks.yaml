# Hand joint tracks plus object poses and meshes, without MANO: one .npz per clip (datasets/README.md).
#   python -m maniptrans stage=transfer data=tracks data.path=clips/ data.unit_scale=0.001 stage.sequence=null
defaults:
  - tracks_schema
  - _self_

preprocess:
  # capture keypoints are joint centres 4-10 mm off the skin, so a hand that tracks them never squeezes: fingertips
  # within 2 cm of an object are pressed 5 mm into it while the object is off the table (from 0.25 s before its lift
  # to 0.1 s after it is put down). A departure from the paper (README, "Measured departures"); press_depth: 0 turns
  # it off
  press_depth: 0.005
  press_while_held: true
