"""Baselines without learning. Retarget-Only: the retargeted joint targets replayed with the joint PD, and the
wrist driven to the retargeted root pose by a fixed PD on the wrist force/torque commands."""

from __future__ import annotations

from torch import nn

from maniptrans.envs.observations import RETARGET_WRIST_GAINS, retarget_action
from maniptrans.envs.tracking import TrackingEnv


class RetargetOnlyPolicy(nn.Module):
    """``td -> td["action"]`` for a :class:`TrackingEnv` from its retargeted states (no learning).

    The action is :func:`maniptrans.envs.observations.retarget_action` of the env's current state and next
    reference frame: joints at the retargeted angles of the next frame, the wrist PD-driven to the retargeted root.

    Args:
        env: the environment (its reference bank holds the retargeted states).
        gains: wrist PD gains ``(kp 1/m, kd s/m, kp 1/rad, kd s/rad)`` in wrist-command units.
    """

    def __init__(self, env: TrackingEnv, gains: tuple[float, float, float, float] = RETARGET_WRIST_GAINS):
        super().__init__()
        self.env = env
        self.gains = gains

    def forward(self, td):
        env = self.env
        action = retarget_action(env.state, env.reference(env.t + 1), env.obs_ctx, self.gains)
        td["action"] = action.reshape(env.cfg.num_envs, -1).float()
        return td
