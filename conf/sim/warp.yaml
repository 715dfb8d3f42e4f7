# MuJoCo-Warp on the GPU (Warp's CPU device when no GPU): pip install -e '.[gpu]'.
defaults:
  - sim_schema
  - _self_

backend: warp
timestep: 0.008333333333333333
substeps: 2
