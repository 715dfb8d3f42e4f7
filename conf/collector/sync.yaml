# One TorchRL Collector in this process around the batched env (the env itself runs all cores).
defaults:
  - collector_schema
  - _self_
