"""Baselines without learning. Retarget-Only: the retargeted joint targets replayed with the joint PD, and the
wrist driven to the retargeted root pose by a fixed PD on the wrist force/torque commands."""

from __future__ import annotations

import torch
from torch import nn

from maniptrans.envs.tracking import TrackingEnv
from maniptrans.geometry import quat_conj, quat_mul, quat_to_rotvec


class RetargetOnlyPolicy(nn.Module):
    """``td -> td["action"]`` for a :class:`TrackingEnv` from its retargeted initial states (no learning).

    Joints: the retargeted angles of the next frame, as actions in [-1, 1]. Wrist: ``kp * error - kd * velocity``
    towards the retargeted root pose of the next frame, in units of the wrist command (clamped to [-1, 1]).

    Args:
        env: the environment (its reference bank holds the retargeted states).
        kp_pos: 1/m; kd_pos: s/m; kp_rot: 1/rad; kd_rot: s/rad.
    """

    def __init__(
        self, env: TrackingEnv, kp_pos: float = 30.0, kd_pos: float = 3.0, kp_rot: float = 3.0, kd_rot: float = 0.3
    ):
        super().__init__()
        self.env = env
        self.gains = (kp_pos, kd_pos, kp_rot, kd_rot)

    def forward(self, td):
        env, (kp, kd, kr, kw) = self.env, self.gains
        s = env.state
        t = torch.minimum(env.t + 1, env.bank.length[env.seq] - 1)
        q = env.bank.init_q[env.seq, t].double()
        lo, hi = env.limits[..., 0], env.limits[..., 1]
        joints = (2 * (q - lo) / (hi - lo).clamp_min(1e-9) - 1).clamp(-1, 1)
        pos = env.bank.init_root_pos[env.seq, t].double()
        quat = env.bank.init_root_quat[env.seq, t].double()
        force = kp * (pos - s.root_pos) - kd * s.root_lin_vel
        torque = kr * quat_to_rotvec(quat_mul(quat, quat_conj(s.root_quat))) - kw * s.root_ang_vel
        wrist = torch.cat([force, torque], -1).clamp(-1, 1)
        td["action"] = torch.cat([wrist, joints], -1).reshape(env.cfg.num_envs, -1).float()
        return td
