# Render the scene (both hands and one object on the table) offscreen to a PNG in the run directory.
defaults:
  - view_schema
  - _self_

run: maniptrans.app.view_stage  # the stage: a function (cfg, run_dir) -> result dict

sides: [right, left]
objects:
  - {mesh: box, size: [0.06, 0.06, 0.10], pos: [0.0, 0.0, 0.05]}
