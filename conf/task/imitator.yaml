# Stage 1's MDP (REFERENCE.md sections 4-6): track the human hand's wrist and keypoints.
# Every term is one entry: {_target_: <function>, _partial_: true, <its parameters>}. Add a term by adding an
# entry, switch an inherited one off with null (e.g. `stage.env.task.rewards.power=null` on the command line).
defaults:
  - task_schema
  - _self_

name: imitator
needs_objects: false
check_after: 20  # frames of an episode before terminations apply
init_noise: true  # wrist and joint noise at reference state initialisation (training)

# observation groups, in this order (the policy's input); REFERENCE.md section 4
observations:
  proprio: {_target_: maniptrans.envs.observations.proprioception, _partial_: true}
  privileged: {_target_: maniptrans.envs.observations.privileged, _partial_: true}
  target: {_target_: maniptrans.envs.observations.hand_target, _partial_: true}

# weight * exp(-decay * error) each, summed; REFERENCE.md section 5
rewards:
  wrist_pos: {_target_: maniptrans.envs.rewards.wrist_pos, _partial_: true, weight: 0.1, decay: 40.0}
  wrist_rot: {_target_: maniptrans.envs.rewards.wrist_rot, _partial_: true, weight: 0.6, decay: 1.0}
  wrist_vel: {_target_: maniptrans.envs.rewards.wrist_vel, _partial_: true, weight: 0.1, decay: 1.0}
  wrist_ang_vel: {_target_: maniptrans.envs.rewards.wrist_ang_vel, _partial_: true, weight: 0.05, decay: 1.0}
  joints_vel: {_target_: maniptrans.envs.rewards.joints_vel, _partial_: true, weight: 0.1, decay: 1.0}
  power: {_target_: maniptrans.envs.rewards.power, _partial_: true, weight: 0.5, decay: 10.0}
  wrist_power: {_target_: maniptrans.envs.rewards.wrist_power, _partial_: true, weight: 0.5, decay: 2.0}
  # one column per finger group (tips, level 1, level 2), weights and decays from the embodiment's reward_groups
  fingers: {_target_: maniptrans.envs.rewards.fingers, _partial_: true}

# any of these ends an episode; thresholds are their values at the end of the curriculum (evaluation)
terminations:
  # a finger group's mean distance beyond the embodiment's reward_groups threshold
  hand: {_target_: maniptrans.envs.terminations.hand_failure, _partial_: true}
  sanity:
    _target_: maniptrans.envs.terminations.sanity_failure
    _partial_: true
    max_wrist_vel: 100.0  # m/s
    max_wrist_ang_vel: 200.0  # rad/s
    max_joint_vel: 100.0  # rad/s, mean over joints
    max_object_vel: 100.0
    max_object_ang_vel: 200.0

# schedules of the env batch's control steps (frames); evaluation uses their final values
curriculum:
  # termination thresholds x value / final: s = 0.7 + 0.3 (2e)^(-t/T), T = 128000
  threshold_scale: {_target_: maniptrans.envs.curriculum.exponential_decay, _partial_: true, start: 1.0, final: 0.7,
                    horizon: 128000}
