# The residual task plus a virtual object controller in training (a departure from the paper; README, "Measured
# departures"): a PD wrench pulls each object towards its reference, at full strength at first and gone after
# `horizon` frames, so that early episodes live past the lift while the hands learn to take the load over.
# Evaluation never has it. Choose it with task@stage.env.task=residual_assist.
defaults:
  - residual
  - _self_

name: residual_assist
# per unit of mass (inertia): kd = 2 sqrt(kp), a critically damped pull of natural frequency 15 rad/s
object_assist: {_target_: maniptrans.envs.object_assist.pd_wrench, _partial_: true, stiffness: 225.0, damping: 30.0,
                rot_stiffness: 225.0, rot_damping: 30.0, gravity_compensation: true}
curriculum:
  object_assist: {_target_: maniptrans.envs.curriculum.linear_ramp, _partial_: true, start: 1.0, final: 0.0,
                  horizon: 1600}
