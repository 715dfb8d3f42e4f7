# The main job: transfer a sequence (default: the bundled 60-frame grasp-and-lift) to the hand with a residual
# policy on the bundled pretrained imitators, then roll out the trained policy and Retarget-Only deterministically,
# score them (table.md/csv), export the rollout (dexmanipnet/), render it (rollout.mp4) and plot
# (tracking_errors.png, training_curves.png). About 2.5 minutes on 2 CPU cores (134 s measured, 400k frames).
defaults:
  - residual_schema
  - /task@env.task: residual  # the MDP: conf/task/residual.yaml
  - _self_

name: transfer
sequence: grasp_lift_box
imitator_ckpt:
  right: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_right.pt
  left: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_left.pt
total_frames: 400000
eval_every: 5  # deterministic evaluation rollout every 5 iterations (TensorBoard eval/*, first success in result)
outputs: [table, export, video, plots]
env:
  num_envs: 128
