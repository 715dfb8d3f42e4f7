# ManipTrans with a wrist PD in the base (stage.base=imitator_wrist_pd, a departure from the paper): the residual
# task plus the retargeted wrist feedback as an observation, which the base adds to the imitators' wrist commands.
defaults:
  - residual
  - _self_

name: residual_wrist_pd
observations:
  # per hand [force, torque] = clamp(kp (p_ref - p) + kd (v_ref - v), kr rotvec + kw (w_ref - w)) in wrist-command
  # units, gains (kp 1/m, kd s/m, kr 1/rad, kw s/rad): position only. Derivative terms on top of the imitators' own
  # damping make the wrist chatter at 60 Hz; a rotation pull fights the imitators, which turn the wrist 10-25 deg off
  # the retargeted root to place the fingers (base-only rollouts: hand terminations at frames 18-26)
  wrist_feedback: {_target_: maniptrans.envs.observations.wrist_feedback, _partial_: true, gains: [30.0, 0.0, 0.0, 0.0]}
