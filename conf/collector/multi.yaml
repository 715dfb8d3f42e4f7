# TorchRL collectors in several processes (backend=process); use with fewer envs per process.
defaults:
  - collector_schema
  - _self_

collector:
  _target_: torchrl.collectors.Collector
  _partial_: true
  backend: process
  num_collectors: 2
  sync: true
  auto_register_policy_transforms: false
