# From simulation to a real robot: for each exported rollout, fit the real hand's drive commands (the Inspire RH56's
# 6 actuators, 0-1000), solve arm joint trajectories that carry the hand base along the wrist path (differential
# IK with mink, joint position/velocity limits, no arm-arm or arm-table collision), replay both open loop in MuJoCo
# with the object, and write per sequence: trajectory.npz, trajectory_<side>.csv, metrics.json, errors.png and
# replay.mp4 under <run dir>/deploy/<sequence folder>/.
#   python -m maniptrans stage=deploy stage.rollouts=outputs/<transfer run>/dexmanipnet stage.arm=fr3
# Overrides: stage.arm=ur5e|panda (conf/arm/), stage.rate=100, stage.right.base_pos=[0.3,-0.5,0]
# stage.right.base_yaw=90 (default: a small search), stage.right.mount_rotation=[{axis: x, deg: 90}].
defaults:
  - deploy_schema
  - _self_

name: deploy
run: maniptrans.deploy.stage.deploy_stage  # the stage: a function (cfg, run_dir) -> result dict
