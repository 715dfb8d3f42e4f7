"""Reward terms (REFERENCE.md section 5), pure functions ``(state, ref, ctx, **params) -> (N,)``.

A task lists its terms in ``conf/task/<task>.yaml`` with their parameters (weights and decays live there, not
here). Most terms are ``weight * exp(-decay * error)``; hand terms are summed over the hands (bimanual), object
terms over the objects. ``ref`` holds the reference at the frame the state should match (see
:meth:`maniptrans.envs.reference.ReferenceBank.frame`), plus the robot-root targets. A term marked
:func:`per_group` returns ``{finger group: (N,)}`` (one reward column each) instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch

from maniptrans.envs.errors import (
    articulation_errors,
    contact_magnitudes,
    group_errors,
    object_angles,
    object_distances,
)
from maniptrans.envs.state import SimState
from maniptrans.geometry import quat_angle


@dataclass
class RewardContext:
    """The embodiment's finger groups, which the per-group terms (and the hand termination) read.

    Attributes:
        group_mask: ``(G, P)`` float, which tracked points belong to each finger group.
        group_weight: ``(G,)`` group weights (0 for a group with no robot points).
        group_decay: ``(G,)``.
        group_names: the G names (``thumb_tip`` ... ``level_2``).
    """

    group_mask: torch.Tensor
    group_weight: torch.Tensor
    group_decay: torch.Tensor
    group_names: list[str]


def per_group(fn: Callable) -> Callable:
    """Mark a reward term that returns one column per finger group (``{group name: (N,)}``)."""
    fn.per_group = True
    return fn


def exp_term(weight: float, decay: float, error: torch.Tensor) -> torch.Tensor:
    """``weight * exp(-decay * error)``."""
    return weight * torch.exp(-decay * error)


def wrist_pos(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay d)``: robot root vs its target from the human wrist (m)."""
    return exp_term(weight, decay, (s.root_pos - ref["root_pos"]).norm(dim=-1)).sum(-1)


def wrist_rot(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay angle)`` between the robot root and its target orientation (rad)."""
    return exp_term(weight, decay, quat_angle(s.root_quat, ref["root_quat"])).sum(-1)


@per_group
def fingers(s: SimState, ref: dict, ctx: RewardContext) -> dict[str, torch.Tensor]:
    """One term per finger group: ``w_g exp(-lambda_g mean d)`` (tips, level 1, level 2), with the weights and
    decays of the embodiment's ``reward_groups``."""
    err = group_errors(s, ref, ctx.group_mask)  # (N, H, G)
    r = (ctx.group_weight * torch.exp(-ctx.group_decay * err)).sum(1)  # (N, G)
    return {name: r[:, g] for g, name in enumerate(ctx.group_names)}


def wrist_vel(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay mean |v - v_ref|)``: wrist linear velocity (m/s)."""
    return exp_term(weight, decay, (s.root_lin_vel - ref["wrist_lin_vel"]).abs().mean(-1)).sum(-1)


def wrist_ang_vel(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay mean |w - w_ref|)``: wrist angular velocity (rad/s)."""
    return exp_term(weight, decay, (s.root_ang_vel - ref["wrist_ang_vel"]).abs().mean(-1)).sum(-1)


def joints_vel(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay mean |v_k - v_k,ref|)`` over the tracked points (m/s)."""
    err = (s.points_vel - ref["points_vel"]).abs().mean((-1, -2))
    return exp_term(weight, decay, err).sum(-1)


def power(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """Smoothness: ``w exp(-decay sum |tau qdot|)`` over the finger joints (W)."""
    return exp_term(weight, decay, (s.joint_torque * s.dq).abs().sum(-1)).sum(-1)


def wrist_power(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay (|F . v| + |T . w|))``: the wrist actuation power (W)."""
    pw = (s.wrist_force * s.root_lin_vel).sum(-1).abs() + (s.wrist_torque * s.root_ang_vel).sum(-1).abs()
    return exp_term(weight, decay, pw).sum(-1)


def object_pos(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay d)`` per object: position error (m)."""
    return exp_term(weight, decay, object_distances(s, ref)).sum(-1)


def object_rot(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay angle)`` per object: rotation error (rad)."""
    return exp_term(weight, decay, object_angles(s, ref)).sum(-1)


def object_vel(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay mean |v - v_ref|)`` per object: linear velocity (m/s)."""
    return exp_term(weight, decay, (s.obj_lin_vel - ref["obj_lin_vel"]).abs().mean(-1)).sum(-1)


def object_ang_vel(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float) -> torch.Tensor:
    """``w exp(-decay mean |w - w_ref|)`` per object: angular velocity (rad/s)."""
    return exp_term(weight, decay, (s.obj_ang_vel - ref["obj_ang_vel"]).abs().mean(-1)).sum(-1)


def contact_weights(tip_dist: torch.Tensor, near: float, width: float) -> torch.Tensor:
    """``w_i = clamp((near - d_ref_i) / width, 0, 1)`` from reference fingertip distances ``(..., 5)`` (m)."""
    return ((near - tip_dist) / width).clamp(0.0, 1.0)


def contact(
    s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float, near: float, width: float
) -> torch.Tensor:
    """``w exp(-decay / (sum_i |f_i| w_i + 1e-5))`` per hand (forces in N), with the fingertip weights
    :func:`contact_weights` of the reference fingertip-to-object distances (``near``, ``width`` in m)."""
    total = (contact_magnitudes(s) * contact_weights(ref["tip_dist"], near, width)).sum(-1)  # (N, H)
    return (weight * torch.exp(-decay / (total + 1e-5))).sum(-1)


def _joint_units(s: SimState, slide_scale: float) -> torch.Tensor:
    """``(A,)`` per articulated joint: 1 for a hinge (rad), ``slide_scale`` for a slide (per m)."""
    return torch.where(s.art_hinge, 1.0, slide_scale).to(s.art_q.dtype)


def object_articulation(
    s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float, slide_scale: float
) -> torch.Tensor:
    """``w exp(-decay |theta - theta_ref|)`` per articulated object (rad; a slide's m times ``slide_scale``)."""
    return exp_term(weight, decay, articulation_errors(s, ref) * _joint_units(s, slide_scale)).sum(-1)


def object_articulation_vel(
    s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float, slide_scale: float
) -> torch.Tensor:
    """``w exp(-decay |dtheta - dtheta_ref|)`` per articulated object (rad/s; a slide's m/s times ``slide_scale``)."""
    return exp_term(weight, decay, (s.art_dq - ref["art_dq"]).abs() * _joint_units(s, slide_scale)).sum(-1)
