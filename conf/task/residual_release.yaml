# The look-ahead residual task plus a release term (a departure from the paper): w exp(-decay sum_i |f_i| r_i),
# where r_i = clamp((d_ref_i - far) / width, 0, 1) marks the fingertips whose reference has left the object. Put
# down at the end of a clip, a robot finger that keeps pressing (Inspire's pinky, 1-2 N) carries the object up with
# the withdrawing hand, and the object termination ends the rollout; the paper's contact reward is silent there.
#   python -m maniptrans stage=transfer task@stage.env.task=residual_release stage.env.lookahead_frames=6
defaults:
  - residual_lookahead
  - _self_

name: residual_release
rewards:
  release: {_target_: maniptrans.envs.rewards.release, _partial_: true, weight: 1.0, decay: 1.0, far: 0.03,
            width: 0.01}
