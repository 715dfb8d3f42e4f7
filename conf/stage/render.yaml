# Render a rollout of the Retarget-Only baseline on a sequence of `data` (default: the first bundled sample with
# objects) to rollout.mp4 + tracking_errors.png; add stage.run_dir=<a training run dir> for training_curves.png.
#   python -m maniptrans stage=render [stage.sequence=grasp_lift_box] [stage.run_dir=outputs/...]
defaults:
  - render_schema
  - _self_

run: maniptrans.app.render_stage  # the stage: a function (cfg, run_dir) -> result dict
