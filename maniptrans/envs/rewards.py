"""Reward terms (REFERENCE.md section 5), pure functions ``(state, ref, ctx, **params) -> (N,)``.

A task lists its terms in ``conf/task/<task>.yaml`` with their parameters (weights and decays live there, not
here). Most terms are ``weight * exp(-decay * error)``, written as their error function ``(N, M)`` under
:func:`exp_reward`; hand terms are summed over the hands (bimanual), object terms over the objects. ``ref``
holds the reference at the frame the state should match (see
:meth:`maniptrans.envs.reference.ReferenceBank.frame`), plus the robot-root targets. A term marked
:func:`per_group` returns ``{finger group: (N,)}`` (one reward column each) instead.
"""

from __future__ import annotations

import inspect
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


def exp_reward(error: Callable) -> Callable:
    """The reward term ``sum_m weight * exp(-decay * e_m)`` of an error function ``(state, ref, ctx, **params) ->
    (N, M)`` (one column per hand or object, in its units).

    The term takes the error function's parameters plus keyword-only ``weight`` and ``decay``, and keeps the error
    function as ``term.error``: the step's terms evaluate every such term with one ``exp`` over all their columns
    (:func:`maniptrans.envs.step_terms.reward_terms`), the same values as calling each.
    """

    def term(s: SimState, ref: dict, ctx: RewardContext, *, weight: float, decay: float, **params) -> torch.Tensor:
        return exp_term(weight, decay, error(s, ref, ctx, **params)).sum(-1)

    sig = inspect.signature(error)
    extra = [inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, annotation=float) for k in ("weight", "decay")]
    params = list(sig.parameters.values())
    term.__signature__ = sig.replace(parameters=params[:3] + extra + params[3:])
    term.__annotations__ = {**getattr(error, "__annotations__", {}), "weight": float, "decay": float}
    term.__name__, term.__qualname__, term.__module__ = error.__name__, error.__qualname__, error.__module__
    term.__doc__ = error.__doc__
    term.error = error
    return term


@exp_reward
def wrist_pos(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: robot root vs its target from the human wrist (m)."""
    return (s.root_pos - ref["root_pos"]).norm(dim=-1)


@exp_reward
def wrist_rot(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: angle between the robot root and its target orientation (rad)."""
    return quat_angle(s.root_quat, ref["root_quat"])


@per_group
def fingers(s: SimState, ref: dict, ctx: RewardContext) -> dict[str, torch.Tensor]:
    """One term per finger group: ``w_g exp(-lambda_g mean d)`` (tips, level 1, level 2), with the weights and
    decays of the embodiment's ``reward_groups``."""
    err = group_errors(s, ref, ctx.group_mask)  # (N, H, G)
    r = (ctx.group_weight * torch.exp(-ctx.group_decay * err)).sum(1)  # (N, G)
    return {name: r[:, g] for g, name in enumerate(ctx.group_names)}


@exp_reward
def wrist_vel(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: mean ``|v - v_ref|`` of the wrist linear velocity (m/s)."""
    return (s.root_lin_vel - ref["wrist_lin_vel"]).abs().mean(-1)


@exp_reward
def wrist_ang_vel(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: mean ``|w - w_ref|`` of the wrist angular velocity (rad/s)."""
    return (s.root_ang_vel - ref["wrist_ang_vel"]).abs().mean(-1)


@exp_reward
def joints_vel(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: mean ``|v_k - v_k,ref|`` over the tracked points (m/s)."""
    return (s.points_vel - ref["points_vel"]).abs().mean((-1, -2))


@exp_reward
def power(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Smoothness, per hand ``(N, H)``: ``sum |tau qdot|`` over the finger joints (W)."""
    return (s.joint_torque * s.dq).abs().sum(-1)


@exp_reward
def wrist_power(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per hand ``(N, H)``: the wrist actuation power ``|F . v| + |T . w|`` (W)."""
    return (s.wrist_force * s.root_lin_vel).sum(-1).abs() + (s.wrist_torque * s.root_ang_vel).sum(-1).abs()


@exp_reward
def object_pos(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per object ``(N, K)``: position error (m)."""
    return object_distances(s, ref)


@exp_reward
def object_rot(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per object ``(N, K)``: rotation error (rad)."""
    return object_angles(s, ref)


@exp_reward
def object_vel(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per object ``(N, K)``: mean ``|v - v_ref|`` of the linear velocity (m/s)."""
    return (s.obj_lin_vel - ref["obj_lin_vel"]).abs().mean(-1)


@exp_reward
def object_ang_vel(s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
    """Per object ``(N, K)``: mean ``|w - w_ref|`` of the angular velocity (rad/s)."""
    return (s.obj_ang_vel - ref["obj_ang_vel"]).abs().mean(-1)


def contact_weights(tip_dist: torch.Tensor, near: float, width: float) -> torch.Tensor:
    """``w_i = clamp((near - d_ref_i) / width, 0, 1)`` from reference fingertip distances ``(..., 5)`` (m)."""
    return ((near - tip_dist) / width).clamp(0.0, 1.0)


@exp_reward
def contact(s: SimState, ref: dict, ctx: RewardContext, *, near: float, width: float) -> torch.Tensor:
    """Per hand ``(N, H)``: ``1 / (sum_i |f_i| w_i + 1e-5)`` (1/N), so the term is ``w exp(-decay / (sum_i |f_i|
    w_i + 1e-5))`` (forces in N), with the fingertip weights :func:`contact_weights` of the reference
    fingertip-to-object distances (``near``, ``width`` in m)."""
    total = (contact_magnitudes(s) * contact_weights(ref["tip_dist"], near, width)).sum(-1)  # (N, H)
    return 1.0 / (total + 1e-5)


def release_weights(tip_dist: torch.Tensor, far: float, width: float) -> torch.Tensor:
    """``r_i = clamp((d_ref_i - far) / width, 0, 1)`` from reference fingertip distances ``(..., 5)`` (m): 1 where
    the human fingertip is at least ``far + width`` from the object, 0 within ``far``."""
    return ((tip_dist - far) / width).clamp(0.0, 1.0)


@exp_reward
def release(s: SimState, ref: dict, ctx: RewardContext, *, far: float, width: float) -> torch.Tensor:
    """Per hand ``(N, H)``: ``sum_i |f_i| r_i`` (N), the contact force on the fingertips whose reference has left
    the object (:func:`release_weights`), so the term is ``w exp(-decay sum_i |f_i| r_i)``: 1 when the fingers the
    human lifted off touch nothing. Not in the paper (``conf/task/residual_release.yaml``)."""
    return (contact_magnitudes(s) * release_weights(ref["tip_dist"], far, width)).sum(-1)


def _joint_units(s: SimState, slide_scale: float) -> torch.Tensor:
    """``(A,)`` per articulated joint: 1 for a hinge (rad), ``slide_scale`` for a slide (per m)."""
    return torch.where(s.art_hinge, 1.0, slide_scale).to(s.art_q.dtype)


@exp_reward
def object_articulation(s: SimState, ref: dict, ctx: RewardContext, *, slide_scale: float) -> torch.Tensor:
    """Per articulated object ``(N, A)``: ``|theta - theta_ref|`` (rad; a slide's m times ``slide_scale``)."""
    return articulation_errors(s, ref) * _joint_units(s, slide_scale)


@exp_reward
def object_articulation_vel(s: SimState, ref: dict, ctx: RewardContext, *, slide_scale: float) -> torch.Tensor:
    """Per articulated object ``(N, A)``: ``|dtheta - dtheta_ref|`` (rad/s; a slide's m/s times ``slide_scale``)."""
    return (s.art_dq - ref["art_dq"]).abs() * _joint_units(s, slide_scale)
