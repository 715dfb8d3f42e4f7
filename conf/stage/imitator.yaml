# Stage 1: train a hand-trajectory imitator on hand-only data (e.g. data=hand_only).
defaults:
  - imitator_schema
  - /task@env.task: imitator  # the MDP: conf/task/imitator.yaml
  - _self_

run: maniptrans.app.imitator_stage  # the stage: a function (cfg, run_dir) -> result dict

env:
  num_envs: 256
# the per-frame reward flattens while episodes grow longer (harder frames): train for the whole frame budget
early_stop: false
