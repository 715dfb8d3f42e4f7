# Retarget+Residual: the residual task plus the retargeted action as an observation (the residual's base).
defaults:
  - residual
  - _self_

name: residual_retarget
observations:
  retarget_action: {_target_: maniptrans.envs.observations.retarget_action, _partial_: true}
