# Stage 2: a residual policy on top of the frozen imitator(s) makes the object follow its reference.
defaults:
  - residual_schema
  - /task@env.task: residual  # the MDP: conf/task/residual.yaml
  - _self_

run: maniptrans.app.residual_stage  # the stage: a function (cfg, run_dir) -> result dict

env:
  num_envs: 256
