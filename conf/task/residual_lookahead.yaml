# The residual task plus a look-ahead observation (a departure from the paper, whose policies see frame t + 1
# only): each hand's root target, reference fingertip-object distances and retargeted joints lookahead_frames past
# the next frame. Needs stage.env.lookahead_frames > 0, e.g.
#   python -m maniptrans stage=transfer task@stage.env.task=residual_lookahead stage.env.lookahead_frames=6
defaults:
  - residual
  - _self_

name: residual_lookahead
observations:
  lookahead: {_target_: maniptrans.envs.observations.lookahead, _partial_: true}
