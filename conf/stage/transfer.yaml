# The main job: transfer a sequence (default: the bundled 60-frame grasp-and-lift) to the hand with a residual
# policy on the bundled pretrained imitators, then roll out the trained policy and Retarget-Only deterministically,
# score them (table.md/csv), export the rollout (dexmanipnet/), render it (rollout.mp4) and plot
# (tracking_errors.png, training_curves.png). About 2.5 minutes on 2 CPU cores (134 s measured, 400k frames).
# A whole dataset: set stage.output_dir (or stage.num_shards > 1) and every sequence with objects of `data` is
# transferred, one folder each with a status record, in shard stage.shard; sweep the shards on any launcher:
#   python -m maniptrans -m data=... stage.num_shards=8 'stage.shard=range(8)' hydra/launcher=local
# then merge them: python -m maniptrans stage=collect stage.output_dir=outputs/transfers/<data>_<hand>
defaults:
  - transfer_schema
  - /task@env.task: residual  # the MDP: conf/task/residual.yaml
  - _self_

name: transfer
run: maniptrans.app.transfer_stage  # the stage: a function (cfg, run_dir) -> result dict
sequence: grasp_lift_box
imitator_ckpt:
  right: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_right.pt
  left: ${maniptrans_root:}/embodiments/${embodiment.name}/imitator_left.pt
total_frames: 400000
eval_every: 5  # deterministic evaluation rollout every 5 iterations (TensorBoard eval/*, first success in result)
outputs: [table, export, video, plots]
env:
  num_envs: 128
  # training episodes start at most 40 frames past the frame where the latest evaluation failed (the whole clip
  # once it completes): starts after an unlearned lift fail at once (README, "Measured departures"); null: the
  # paper's uniform starts over the clip
  start_frontier: 40
  # the curriculum's schedules (threshold scale, gravity, object friction) run 4x faster than the paper's, so that
  # most of a 500k-frame budget trains at the evaluation's thresholds and full gravity (README, "Measured
  # departures"); 1: the paper's horizons
  curriculum_pace: 4
