# The main job: transfer a sequence (default: the bundled 60-frame grasp-and-lift) to the hand with a residual
# policy on the bundled pretrained imitators, then evaluate it (E_r, E_t, E_j, E_ft, success).
defaults:
  - residual_schema
  - _self_

name: transfer
sequence: grasp_lift_box
imitator_ckpt:
  right: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_right.pt
  left: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_left.pt
total_frames: 400000
env:
  task: residual
  num_envs: 128
  curriculum:
    threshold_frames: 3200
