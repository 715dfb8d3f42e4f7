# @package _global_
# recipe=capture: the departures from the paper that transfer the transfer suite's capture-like clips best
# (README, "Measured departures"; benchmarks/RESULTS.md, "Transfer suite"), for the residual stages (stage=transfer or residual):
#   python -m maniptrans stage=transfer recipe=capture data=tracks ...
# - stage.base imitator_wrist: the imitators' wrist commands with the retargeted joint targets;
# - the look-ahead task: each hand's root target, fingertip-object distances and retargeted joints 6 frames
#   past the next one;
# - embodiment.retarget.coupling_weight 10: the retargeting keeps the joints the real hand couples (its URDF's
#   <mimic>, the YAML's actuation.mimic) near their ratios; inert on a hand without couplings.
# Any of them can still be overridden after it (e.g. recipe=capture embodiment.retarget.coupling_weight=0).
defaults:
  - override /task@stage.env.task: residual_lookahead

stage:
  base: imitator_wrist
  env:
    lookahead_frames: 6
embodiment:
  retarget:
    coupling_weight: 10.0
