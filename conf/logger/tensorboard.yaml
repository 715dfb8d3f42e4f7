# TensorBoard scalars in the run directory (tensorboard --logdir outputs) and a progress bar.
defaults:
  - logger_schema
  - _self_
