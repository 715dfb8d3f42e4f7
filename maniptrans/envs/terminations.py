"""Early terminations (REFERENCE.md section 6), pure functions ``(state, ref, ctx, **params) -> (N,) bool``.

A task lists its terminations in ``conf/task/<task>.yaml`` with their thresholds. Thresholds hold at the end of the
curriculum (evaluation); in training they are wider by the curriculum's ``ctx.scale`` (>= 1).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import torch

from maniptrans.envs.errors import articulation_errors, group_errors, object_angles, object_distances
from maniptrans.envs.state import SimState


class ContactScope(enum.StrEnum):
    """What must touch the object while a reference fingertip is on it (:func:`contact_failure`)."""

    FINGERS = "fingers"  # that finger's own contact body (the paper)
    HAND = "hand"  # any body of that hand, palm included


@dataclass
class TerminationContext:
    """What the termination terms share.

    Attributes:
        scale: the threshold curriculum's scale relative to its final value (1 in evaluation, > 1 early in training):
            a float or a 0-d tensor.
        group_threshold: ``(G,)`` hand-failure distance per finger group at the end of the curriculum (m).
        group_mask: ``(G, P)`` which tracked points belong to each finger group.
        no_contact_frames: ``(N, H, 6)`` consecutive frames without contact with the objects: each of the five
            contact bodies, then the whole hand.
    """

    scale: float | torch.Tensor
    group_threshold: torch.Tensor
    group_mask: torch.Tensor
    no_contact_frames: torch.Tensor | None = None


def hand_failure(s: SimState, ref: dict, ctx: TerminationContext) -> torch.Tensor:
    """Any finger-group mean distance above ``threshold * scale`` (the embodiment's ``reward_groups``
    thresholds; groups without robot points ignored)."""
    err = group_errors(s, ref, ctx.group_mask)  # (N, H, G)
    limit = ctx.group_threshold * ctx.scale
    active = ctx.group_mask.sum(-1) > 0
    return ((err > limit) & active).any(-1).any(-1)


def object_failure(s: SimState, ref: dict, ctx: TerminationContext, *, pos: float, rot_deg: float) -> torch.Tensor:
    """Object position error above ``pos scale^3`` (m) or rotation error above ``rot_deg scale^3`` (deg)."""
    k = ctx.scale**3
    far = object_distances(s, ref) > pos * k
    turned = object_angles(s, ref) > math.radians(rot_deg) * k
    return (far | turned).any(-1)


def articulation_failure(
    s: SimState, ref: dict, ctx: TerminationContext, *, rot_deg: float, pos: float
) -> torch.Tensor:
    """An articulated object's joint error above ``rot_deg scale^3`` (deg, hinge) or ``pos scale^3`` (m, slide)."""
    limit = torch.where(s.art_hinge, math.radians(rot_deg), pos).to(s.art_q.dtype) * ctx.scale**3
    return (articulation_errors(s, ref) > limit).any(-1)


def contact_failure(
    s: SimState, ref: dict, ctx: TerminationContext, *, ref_distance: float, frames: int, scope: ContactScope
) -> torch.Tensor:
    """A firm reference grasp (a fingertip within ``ref_distance`` m of the object) while, for ``frames`` frames,
    that finger's contact body (``scope: fingers``) or no body of that hand (``scope: hand``) has touched it."""
    firm = ref["tip_dist"] < ref_distance  # (N, H, 5)
    counters = ctx.no_contact_frames[..., :5] if scope == ContactScope.FINGERS else ctx.no_contact_frames[..., 5:]
    return (firm & (counters >= frames)).any(-1).any(-1)


def sanity_failure(
    s: SimState,
    ref: dict,
    ctx: TerminationContext,
    *,
    max_wrist_vel: float,
    max_wrist_ang_vel: float,
    max_joint_vel: float,
    max_object_vel: float,
    max_object_ang_vel: float,
) -> torch.Tensor:
    """Velocities beyond physical sense: wrist (m/s, rad/s), mean joint (rad/s) and object speeds."""
    bad = (s.root_lin_vel.norm(dim=-1) > max_wrist_vel) | (s.root_ang_vel.norm(dim=-1) > max_wrist_ang_vel)
    bad = bad | (s.dq.abs().mean(-1) > max_joint_vel)
    out = bad.any(-1)
    if s.obj_pos is not None:
        obj = (s.obj_lin_vel.norm(dim=-1) > max_object_vel) | (s.obj_ang_vel.norm(dim=-1) > max_object_ang_vel)
        out = out | obj.any(-1)
    return out
