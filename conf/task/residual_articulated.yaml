# The residual task plus the articulation terms of an object with a moving part (a lid on a hinge, a drawer on a
# slide; REFERENCE.md section 11: the object reward adds |theta - theta_ref| and |dtheta - dtheta_ref| terms). A
# scene with an articulated object adds the entries below to whatever object task it runs (an entry the task
# already has, or has set to null, is kept), so `stage=transfer` on an articulated sequence needs no task choice.
# Weights, decays and thresholds are this project's choices (the paper gives none).
defaults:
  - residual
  - _self_

name: residual_articulated

observations:
  # per articulated object: joint value, velocity, and their errors to the next reference frame
  articulation: {_target_: maniptrans.envs.observations.articulation, _partial_: true}

rewards:
  # w exp(-decay |theta - theta_ref|): rad for a hinge (0.2 rad -> e^-1), m for a slide (times slide_scale)
  object_articulation: {_target_: maniptrans.envs.rewards.object_articulation, _partial_: true, weight: 2.0,
                        decay: 5.0, slide_scale: 10.0}
  object_articulation_vel: {_target_: maniptrans.envs.rewards.object_articulation_vel, _partial_: true,
                            weight: 0.1, decay: 1.0, slide_scale: 10.0}

terminations:
  # joint error above rot_deg (hinge) or pos (m, slide), times scale^3 in training, like the object's
  articulation: {_target_: maniptrans.envs.terminations.articulation_failure, _partial_: true, rot_deg: 30.0,
                 pos: 0.04}
