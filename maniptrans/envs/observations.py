"""Observation terms (REFERENCE.md section 4), pure functions ``(state, next_ref, ctx) -> (N, D)``; a task lists
its groups in ``conf/task/<task>.yaml``.

Per hand the parts are concatenated right then left (bimanual). ``next_ref`` is the reference at frame t + 1
(what the policy should reach next). "delta" = reference minus current. World frame throughout.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from maniptrans.envs.errors import contact_magnitudes
from maniptrans.envs.state import SimState
from maniptrans.geometry import quat_conj, quat_mul, quat_to_rotvec

# wrist PD of the retargeted action, in wrist-command units: kp 1/m, kd s/m, kp 1/rad, kd s/rad
RETARGET_WRIST_GAINS = (30.0, 3.0, 3.0, 0.3)


@dataclass
class ObsContext:
    """Static or slowly changing inputs of the observation terms.

    Attributes:
        bps: ``(K, 128)`` BPS code of each object (m), or None.
        gravity: ``(N,)`` current gravity magnitude per env (m/s^2).
        joint_limits: ``(H, n, 2)`` joint limits (rad), for actions in [-1, 1].
    """

    bps: torch.Tensor | None = None
    gravity: torch.Tensor | None = None
    joint_limits: torch.Tensor | None = None  # (H, n, 2) rad


def _flat(x: torch.Tensor) -> torch.Tensor:
    return x.reshape(x.shape[0], -1)


def proprioception(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per hand: q, cos q, sin q, and the wrist state (13: position zeroed, quaternion, linear and angular
    velocity).
    """
    zeros = torch.zeros_like(s.root_pos)
    wrist = torch.cat([zeros, s.root_quat, s.root_lin_vel, s.root_ang_vel], -1)
    return _flat(torch.cat([s.q, torch.cos(s.q), torch.sin(s.q), wrist], -1))


def privileged(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per hand: joint velocities ``dq``."""
    return _flat(s.dq)


def pose_target(ref: tuple[torch.Tensor, ...], sim: tuple[torch.Tensor, ...]) -> torch.Tensor:
    """A tracked pose's target features ``(..., 23)``: delta pos, ref lin vel, delta lin vel, ref quat, delta quat
    (``q_ref q^-1``), ref ang vel, delta ang vel.

    Args:
        ref: the next reference frame's ``(pos (..., 3), lin_vel (..., 3), quat (..., 4), ang_vel (..., 3))``.
        sim: the simulated body's, in the same order.
    """
    (rp, rv, rq, rw), (p, v, q, w) = ref, sim
    return torch.cat([rp - p, rv, rv - v, rq, quat_mul(rq, quat_conj(q)), rw, rw - w], -1)


def hand_target(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per hand, from the next reference frame: delta wrist pos, wrist lin vel, delta lin vel, wrist quat, delta
    quat, ang vel, delta ang vel, then delta keypoint pos, keypoint vel, delta keypoint vel (3 per tracked point).
    """
    wrist = pose_target(
        (r["root_pos"], r["wrist_lin_vel"], r["root_quat"], r["wrist_ang_vel"]),
        (s.root_pos, s.root_lin_vel, s.root_quat, s.root_ang_vel),
    )  # (N, H, 23)
    pts = torch.cat([r["points"] - s.points, r["points_vel"], r["points_vel"] - s.points_vel], -1)
    return _flat(torch.cat([wrist, pts.flatten(-2)], -1))


def object_privileged(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per hand and object: object pos relative to the wrist, quat, lin vel, ang vel, centre of mass relative
    to the wrist, weight (N); per hand: contact force on the five contact bodies as xyz + norm.
    """
    rel = s.obj_pos[:, None] - s.root_pos[:, :, None]  # (N, H, K, 3)
    com = s.obj_com[:, None] - s.root_pos[:, :, None]
    H = s.root_pos.shape[1]
    weight = (s.obj_mass * c.gravity[:, None])[:, None, :, None].expand(-1, H, -1, -1)
    per_obj = torch.cat(
        [
            rel,
            s.obj_quat[:, None].expand(-1, H, -1, -1),
            s.obj_lin_vel[:, None].expand(-1, H, -1, -1),
            s.obj_ang_vel[:, None].expand(-1, H, -1, -1),
            com,
            weight,
        ],
        -1,
    )  # (N, H, K, 17)
    forces = torch.cat([s.contact_force, contact_magnitudes(s)[..., None]], -1)  # (N, H, 5, 4)
    return _flat(torch.cat([per_obj.flatten(-2), forces.flatten(-2)], -1))


def object_target(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per object: delta pos, ref lin vel, delta lin vel, ref quat, delta quat, ref ang vel, delta ang vel, BPS;
    per hand: object-to-keypoint-body distances (per object) and the reference fingertip-object distances.
    """
    pose = pose_target(
        (r["obj_pos"], r["obj_lin_vel"], r["obj_quat"], r["obj_ang_vel"]),
        (s.obj_pos, s.obj_lin_vel, s.obj_quat, s.obj_ang_vel),
    )  # (N, K, 23)
    per_obj = torch.cat([pose, c.bps[None].expand(s.obj_pos.shape[0], -1, -1)], -1)  # (N, K, 23 + 128)
    dist = (s.points[:, :, None] - s.obj_pos[:, None, :, None]).norm(dim=-1)  # (N, H, K, P)
    per_hand = torch.cat([dist.flatten(-2), r["tip_dist"].clamp(max=1.0)], -1)
    return torch.cat([_flat(per_obj), _flat(per_hand)], -1)


def joint_action_units(q: torch.Tensor, limits: torch.Tensor) -> torch.Tensor:
    """Joint angles ``(N, H, n)`` (rad) in action units: [-1, 1] over the joint limits ``(H, n, 2)``, clamped."""
    lo, hi = limits[..., 0].to(q), limits[..., 1].to(q)
    return (2 * (q - lo) / (hi - lo).clamp_min(1e-9) - 1).clamp(-1, 1)


def lookahead(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per hand, what lies ``k`` frames past the next one (``env.lookahead_frames``; a departure: the paper's policies
    see the next frame only): the robot-root target minus the root position (3, m), the reference fingertip-object
    distances (5, m, at most 1) and the retargeted joints in action units (n, [-1, 1] over the joint limits).

    A policy that sees only the next frame learns of a release when the human hand already lifts off; this shows the
    withdrawal and the opening fingers ``k`` frames earlier.

    Raises:
        KeyError: the reference rows carry no look-ahead (``env.lookahead_frames`` is 0).
    """
    if "ahead_q" not in r:
        raise KeyError("observation 'lookahead' needs the reference rows of frame t + k: set env.lookahead_frames > 0")
    joints = joint_action_units(r["ahead_q"], c.joint_limits)
    return _flat(torch.cat([r["ahead_root_pos"] - s.root_pos, r["ahead_tip_dist"].clamp(max=1.0), joints], -1))


def articulation(s: SimState, r: dict, c: ObsContext) -> torch.Tensor:
    """Per articulated object: joint value, velocity, and the next reference frame's minus them (4 each)."""
    return torch.cat([s.art_q, s.art_dq, r["art_q"] - s.art_q, r["art_dq"] - s.art_dq], -1)


def wrist_pd(s: SimState, r: dict, gains: tuple[float, float, float, float] = RETARGET_WRIST_GAINS) -> torch.Tensor:
    """Per hand, ``(N, H, 6)`` in wrist-command units clamped to [-1, 1]: the force ``kp (p_ref - p) + kd (v_ref -
    v)`` and torque ``kr rotvec(q_ref q^-1) + kw (w_ref - w)`` towards the next frame's retargeted root pose
    (``r["root_pos"]``, ``r["root_quat"]``); ``gains`` are ``(kp 1/m, kd s/m, kr 1/rad, kw s/rad)``."""
    kp, kd, kr, kw = gains
    force = kp * (r["root_pos"] - s.root_pos) + kd * (r["wrist_lin_vel"] - s.root_lin_vel)
    rot_err = quat_to_rotvec(quat_mul(r["root_quat"], quat_conj(s.root_quat)))
    torque = kr * rot_err + kw * (r["wrist_ang_vel"] - s.root_ang_vel)
    return torch.cat([force, torque], -1).clamp(-1, 1)


def retarget_action(
    s: SimState, r: dict, c: ObsContext, gains: tuple[float, float, float, float] = RETARGET_WRIST_GAINS
) -> torch.Tensor:
    """The action that replays retargeting (the Retarget-Only baseline; the base of Retarget+Residual), per hand
    ``[wrist force (3), wrist torque (3), joints (n)]`` in action units.

    Joints: the retargeted angles of the next frame ``r["q"]`` mapped to [-1, 1] by the joint limits. Wrist:
    :func:`wrist_pd` with ``gains``.
    """
    joints = joint_action_units(r["q"], c.joint_limits)
    return _flat(torch.cat([wrist_pd(s, r, gains), joints], -1))


def wrist_feedback(
    s: SimState, r: dict, c: ObsContext, gains: tuple[float, float, float, float] = (30.0, 0.0, 0.0, 0.0)
) -> torch.Tensor:
    """Per hand ``[wrist force (3), wrist torque (3)]``: :func:`wrist_pd` towards the retargeted root pose, by
    default on the position only (the base ``imitator_wrist_pd`` adds it to the imitators' wrist commands:
    ``conf/task/residual_wrist_pd.yaml`` says why)."""
    return _flat(wrist_pd(s, r, gains))
