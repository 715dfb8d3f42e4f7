# An imitator that corrects the Retarget-Only action (stage=imitator stage.base=retarget, a departure from the
# paper, whose imitator acts alone): the imitator task plus the retargeted action as an observation, which the
# imitator's output is added to.
defaults:
  - imitator
  - _self_

name: imitator_retarget
observations:
  retarget_action: {_target_: maniptrans.envs.observations.retarget_action, _partial_: true}
