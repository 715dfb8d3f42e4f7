"""Early terminations (REFERENCE.md section 6), pure functions ``(state, ref, params) -> (N,) bool``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from maniptrans.envs.errors import group_errors, object_angles, object_distances
from maniptrans.envs.state import SimState


@dataclass
class TerminationParams:
    """Thresholds, the curriculum scale and what the contact test needs.

    Attributes:
        scale: curriculum scale ``s`` (0.7 in evaluation): a float or a 0-d tensor.
        group_threshold: ``(G,)`` hand-failure distance per finger group at s = 0.7 (m).
        reward: the reward parameters (finger-group masks).
        cfg: a :class:`maniptrans.config.TerminationConfig`.
        no_contact_frames: ``(N, H, 5)`` consecutive frames each contact body has felt no force.
    """

    scale: float | torch.Tensor
    group_threshold: torch.Tensor
    reward: object
    cfg: object
    no_contact_frames: torch.Tensor | None = None


def hand_failure(s: SimState, ref: dict, p: TerminationParams) -> torch.Tensor:
    """Any finger-group mean distance above ``threshold * s / 0.7`` (groups without robot points ignored)."""
    err = group_errors(s, ref, p.reward.group_mask)  # (N, H, G)
    limit = p.group_threshold * p.scale / 0.7
    active = p.reward.group_mask.sum(-1) > 0
    return ((err > limit) & active).any(-1).any(-1)


def object_failure(s: SimState, ref: dict, p: TerminationParams) -> torch.Tensor:
    """Object position error above ``0.02 s^3/0.343`` m or rotation error above ``30 deg s^3/0.343``."""
    k = p.scale**3 / 0.343
    pos = object_distances(s, ref) > p.cfg.object_pos * k
    rot = object_angles(s, ref) > math.radians(p.cfg.object_rot_deg) * k
    return (pos | rot).any(-1)


def contact_failure(s: SimState, ref: dict, p: TerminationParams) -> torch.Tensor:
    """A firm reference grasp (fingertip within 5 mm of the object) while the robot's contact body has felt no
    force for the last 3 frames (with ``contact_scope: hand``: while no body of that hand has touched the object).
    """
    firm = ref["tip_dist"] < p.cfg.contact_ref_distance  # (N, H, 5)
    lost = p.no_contact_frames >= p.cfg.contact_frames
    return (firm & lost).any(-1).any(-1)


def sanity_failure(s: SimState, ref: dict, p: TerminationParams) -> torch.Tensor:
    """Velocities beyond physical sense: wrist, mean joint and object speeds."""
    c = p.cfg
    bad = (s.root_lin_vel.norm(dim=-1) > c.max_wrist_vel) | (s.root_ang_vel.norm(dim=-1) > c.max_wrist_ang_vel)
    bad = bad | (s.dq.abs().mean(-1) > c.max_joint_vel)
    out = bad.any(-1)
    if s.obj_pos is not None:
        obj = (s.obj_lin_vel.norm(dim=-1) > c.max_object_vel) | (s.obj_ang_vel.norm(dim=-1) > c.max_object_ang_vel)
        out = out | obj.any(-1)
    return out


IMITATOR_TERMINATIONS = {"hand": hand_failure, "sanity": sanity_failure}
RESIDUAL_TERMINATIONS = {"object": object_failure, "contact": contact_failure}
