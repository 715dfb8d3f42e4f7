"""Reward terms (REFERENCE.md section 5), each a pure function ``(state, ref, params) -> (N,)``.

Every term is ``weight * exp(-decay * error)``; hand terms are summed over the hands (bimanual), object terms
over the objects. ``ref`` holds the reference at the frame the state should match (see
:meth:`maniptrans.envs.reference.ReferenceBank.frame`), plus the robot-root targets.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from maniptrans.envs.errors import contact_magnitudes, group_errors, object_angles, object_distances
from maniptrans.envs.state import SimState
from maniptrans.geometry import quat_angle


@dataclass
class RewardParams:
    """Weights and decays, and the finger-group masks of the tracked points.

    Attributes:
        terms: ``{term name: (weight, decay)}``.
        group_mask: ``(G, P)`` float, which tracked points belong to each finger group.
        group_weight: ``(G,)`` group weights (0 for a group with no robot points).
        group_decay: ``(G,)``.
        group_names: the G names (``thumb_tip`` ... ``level_2``).
    """

    terms: dict[str, tuple[float, float]]
    group_mask: torch.Tensor
    group_weight: torch.Tensor
    group_decay: torch.Tensor
    group_names: list[str]


def exp_term(weight: float, decay: float, error: torch.Tensor) -> torch.Tensor:
    """``weight * exp(-decay * error)``."""
    return weight * torch.exp(-decay * error)


def wrist_pos(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """Robot root vs its target from the human wrist: ``0.1 exp(-40 d)``."""
    return exp_term(*p.terms["wrist_pos"], (s.root_pos - ref["root_pos"]).norm(dim=-1)).sum(-1)


def wrist_rot(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.6 exp(-angle)`` between the robot root and its target orientation (rad)."""
    return exp_term(*p.terms["wrist_rot"], quat_angle(s.root_quat, ref["root_quat"])).sum(-1)


def fingers(s: SimState, ref: dict, p: RewardParams) -> dict[str, torch.Tensor]:
    """One term per finger group: ``w_g exp(-lambda_g mean d)`` (tips, level 1, level 2)."""
    err = group_errors(s, ref, p.group_mask)  # (N, H, G)
    r = (p.group_weight * torch.exp(-p.group_decay * err)).sum(1)  # (N, G)
    return {name: r[:, g] for g, name in enumerate(p.group_names)}


def wrist_vel(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.1 exp(-mean |v - v_ref|)``."""
    return exp_term(*p.terms["wrist_vel"], (s.root_lin_vel - ref["wrist_lin_vel"]).abs().mean(-1)).sum(-1)


def wrist_ang_vel(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.05 exp(-mean |w - w_ref|)``."""
    return exp_term(*p.terms["wrist_ang_vel"], (s.root_ang_vel - ref["wrist_ang_vel"]).abs().mean(-1)).sum(-1)


def joints_vel(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.1 exp(-mean |v_k - v_k,ref|)`` over the tracked points."""
    err = (s.points_vel - ref["points_vel"]).abs().mean((-1, -2))
    return exp_term(*p.terms["joints_vel"], err).sum(-1)


def power(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """Smoothness: ``0.5 exp(-10 sum |tau qdot|)`` over the finger joints (W)."""
    return exp_term(*p.terms["power"], (s.joint_torque * s.dq).abs().sum(-1)).sum(-1)


def wrist_power(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.5 exp(-2 (|F . v| + |T . w|))`` (W)."""
    pw = (s.wrist_force * s.root_lin_vel).sum(-1).abs() + (s.wrist_torque * s.root_ang_vel).sum(-1).abs()
    return exp_term(*p.terms["wrist_power"], pw).sum(-1)


def object_pos(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``5 exp(-80 d)`` per object."""
    return exp_term(*p.terms["object_pos"], object_distances(s, ref)).sum(-1)


def object_rot(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``1 exp(-3 angle)`` per object."""
    return exp_term(*p.terms["object_rot"], object_angles(s, ref)).sum(-1)


def object_vel(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.1 exp(-mean |v - v_ref|)`` per object."""
    return exp_term(*p.terms["object_vel"], (s.obj_lin_vel - ref["obj_lin_vel"]).abs().mean(-1)).sum(-1)


def object_ang_vel(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``0.1 exp(-mean |w - w_ref|)`` per object."""
    return exp_term(*p.terms["object_ang_vel"], (s.obj_ang_vel - ref["obj_ang_vel"]).abs().mean(-1)).sum(-1)


def contact_weights(tip_dist: torch.Tensor) -> torch.Tensor:
    """``w_i = clamp((0.03 - d_ref_i) / 0.01, 0, 1)`` from reference fingertip distances ``(..., 5)`` (m)."""
    return ((0.03 - tip_dist) / 0.01).clamp(0.0, 1.0)


def contact(s: SimState, ref: dict, p: RewardParams) -> torch.Tensor:
    """``1 exp(-1 / (sum_i |f_i| w_i + 1e-5))`` per hand (forces in N)."""
    weight, decay = p.terms["contact"]
    total = (contact_magnitudes(s) * contact_weights(ref["tip_dist"])).sum(-1)  # (N, H)
    return (weight * torch.exp(-decay / (total + 1e-5))).sum(-1)


IMITATOR_TERMS = {
    "wrist_pos": wrist_pos,
    "wrist_rot": wrist_rot,
    "wrist_vel": wrist_vel,
    "wrist_ang_vel": wrist_ang_vel,
    "joints_vel": joints_vel,
    "power": power,
    "wrist_power": wrist_power,
}
RESIDUAL_TERMS = {
    "object_pos": object_pos,
    "object_rot": object_rot,
    "object_vel": object_vel,
    "object_ang_vel": object_ang_vel,
    "contact": contact,
}
