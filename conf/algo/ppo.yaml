# PPO with the paper's network and settings (REFERENCE.md section 7); TorchRL's ClipPPOLoss and GAE.
defaults:
  - algo_schema
  - _self_
