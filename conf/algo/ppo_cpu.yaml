# PPO tuned for 2 CPU cores: a small network [256, 128] (ELU), 2 epochs, log-std -1, KL target 0.016.
defaults:
  - algo_schema
  - _self_

network:
  encoder: []
  trunk: [256, 128]
  log_std_init: -1.0
epochs: 2
kl_target: 0.016
