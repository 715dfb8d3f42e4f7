"""Tracking errors that several terms read (rewards, terminations, the env's info), computed once per step.

Each is a pure function of ``(state, ref)``; the value is kept in ``state.derived`` under the identity of ``ref``,
so the reward, termination and info terms of one step share one computation while a different reference (the
observation's next frame) gets its own.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

from maniptrans.envs.state import SimState
from maniptrans.geometry import quat_angle


def _memo(s: SimState, ref: dict | None, key, compute: Callable[[], torch.Tensor]) -> torch.Tensor:
    slot = (key, id(ref))
    value = s.derived.get(slot)
    if value is None:
        value = s.derived[slot] = compute()
    return value


def point_distances(s: SimState, ref: dict) -> torch.Tensor:
    """``(N, H, P)`` distance (m) of each tracked robot point to its human keypoint."""
    return _memo(s, ref, "points", lambda: (s.points - ref["points"]).norm(dim=-1))


def tip_distances(s: SimState, ref: dict) -> torch.Tensor:
    """``(N, H, 5)`` distance (m) of each robot fingertip to the human fingertip."""
    return _memo(s, ref, "tips", lambda: (s.tips - ref["tips"]).norm(dim=-1))


def group_errors(s: SimState, ref: dict, group_mask: torch.Tensor) -> torch.Tensor:
    """``(N, H, G)`` mean point distance (m) per finger group of ``group_mask`` ``(G, P)`` (0 for an empty group)."""

    def compute() -> torch.Tensor:
        count = group_mask.sum(-1).clamp_min(1.0)
        return torch.einsum("nhp,gp->nhg", point_distances(s, ref), group_mask) / count

    return _memo(s, ref, ("groups", id(group_mask)), compute)


def object_distances(s: SimState, ref: dict) -> torch.Tensor:
    """``(N, K)`` object position error (m)."""
    return _memo(s, ref, "object_pos", lambda: (s.obj_pos - ref["obj_pos"]).norm(dim=-1))


def object_angles(s: SimState, ref: dict) -> torch.Tensor:
    """``(N, K)`` object rotation error (rad)."""
    return _memo(s, ref, "object_rot", lambda: quat_angle(s.obj_quat, ref["obj_quat"]))


def contact_magnitudes(s: SimState) -> torch.Tensor:
    """``(N, H, 5)`` magnitude (N) of the net contact force on each contact body."""
    return _memo(s, None, "contact", lambda: s.contact_force.norm(dim=-1))


def articulation_errors(s: SimState, ref: dict) -> torch.Tensor:
    """``(N, A)`` absolute joint error of each articulated object's part (rad for a hinge, m for a slide)."""
    return _memo(s, ref, "articulation", lambda: (s.art_q - ref["art_q"]).abs())
