# Stage 2's MDP: the imitator's terms plus the object's (REFERENCE.md sections 4-6). The frozen imitator sees
# only the imitator's observation groups.
defaults:
  - imitator
  - _self_

name: residual
needs_objects: true
check_after: 8
init_noise: false

observations:
  object_privileged: {_target_: maniptrans.envs.observations.object_privileged, _partial_: true}
  object_target: {_target_: maniptrans.envs.observations.object_target, _partial_: true}

rewards:
  object_pos: {_target_: maniptrans.envs.rewards.object_pos, _partial_: true, weight: 5.0, decay: 80.0}
  object_rot: {_target_: maniptrans.envs.rewards.object_rot, _partial_: true, weight: 1.0, decay: 3.0}
  object_vel: {_target_: maniptrans.envs.rewards.object_vel, _partial_: true, weight: 0.1, decay: 1.0}
  object_ang_vel: {_target_: maniptrans.envs.rewards.object_ang_vel, _partial_: true, weight: 0.1, decay: 1.0}
  # w_i = clamp((near - d_ref_i) / width, 0, 1) per fingertip from the reference fingertip-object distances
  contact: {_target_: maniptrans.envs.rewards.contact, _partial_: true, weight: 1.0, decay: 1.0, near: 0.03,
            width: 0.01}

terminations:
  # position error (m) or rotation error (deg), times scale^3 in training
  object: {_target_: maniptrans.envs.terminations.object_failure, _partial_: true, pos: 0.02, rot_deg: 30.0}
  # a reference fingertip within ref_distance (m) of the object while, for `frames` frames, nothing touches it:
  # scope fingers (the paper) needs that finger's own contact body; hand (this project's default) any body of
  # that hand, palm included: flat-hand holds of large boxes rest on the palms (README, "Contacts")
  contact: {_target_: maniptrans.envs.terminations.contact_failure, _partial_: true, ref_distance: 0.005,
            frames: 3, scope: hand}

curriculum:
  threshold_scale: {horizon: 3200}
  # training only: gravity 0 -> 1 and object friction 3x -> 1x over 1920 frames
  gravity: {_target_: maniptrans.envs.curriculum.linear_ramp, _partial_: true, start: 0.0, final: 1.0,
            horizon: 1920}
  object_friction: {_target_: maniptrans.envs.curriculum.linear_ramp, _partial_: true, start: 3.0, final: 1.0,
                    horizon: 1920}
