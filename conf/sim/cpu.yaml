# MuJoCo on the CPU (mujoco.batch thread pool). Policy at 60 Hz = 2 substeps of 1/120 s.
defaults:
  - sim_schema
  - _self_

backend: cpu
timestep: 0.008333333333333333
substeps: 2
