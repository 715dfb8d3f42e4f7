"""Keypoint sequences made by a robot hand's own forward kinematics (retargeting round trips, a MANO stand-in
human), on the generator's motion curves.

A smooth random motion (joint angles within limits, root pose) is made from a few random key poses with the
generator's minimum-jerk keyframe interpolation (:mod:`maniptrans.data.synthetic.motion`); the hand's keypoints
along it become a one-hand :class:`Sequence` whose wrist pose is the one that
:meth:`~maniptrans.embodiments.Hand.root_pose_from_wrist` maps back onto the generating root pose.
"""

from __future__ import annotations

import torch

from maniptrans.data.preprocess import make_hand, wrist_frame_from_keypoints
from maniptrans.data.schema import Sequence, make_sequence
from maniptrans.data.synthetic.motion import interpolate_keyframes, interpolate_poses
from maniptrans.embodiments import Hand
from maniptrans.geometry import matrix_to_quat, quat_to_matrix, rotvec_to_quat


def random_motion(
    hand: Hand,
    num_frames: int,
    num_keys: int = 4,
    seed: int = 0,
    range_fraction: float = 0.8,
    root_pos: tuple[float, float, float] = (0.0, 0.0, 0.2),
    pos_radius: float = 0.05,
    rot_radius: float = 0.6,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """A smooth random motion of ``hand``: key poses drawn uniformly, evenly spaced, minimum-jerk interpolated.

    Args:
        hand: the hand whose limits bound the joint angles.
        num_frames: ``T``.
        num_keys: number of random key poses.
        seed: seed of the ``torch.Generator``.
        range_fraction: joint angles are drawn from this central fraction of each joint range.
        root_pos: centre of the root positions (m).
        pos_radius: half-size of the cube the root positions are drawn from (m).
        rot_radius: largest root rotation angle about identity (rad).

    Returns:
        ``(q (T, n_joints), root_pos (T, 3), root_quat (T, 4))``, float32.

    """
    g = torch.Generator().manual_seed(seed)
    lo, hi = hand.joint_limits.double().unbind(-1)
    margin = 0.5 * (1 - range_fraction) * (hi - lo)
    u = torch.rand(num_keys, hand.num_joints, generator=g, dtype=torch.float64)
    q_keys = lo + margin + u * (hi - lo - 2 * margin)
    p_keys = torch.tensor(root_pos, dtype=torch.float64) + pos_radius * (
        2 * torch.rand(num_keys, 3, generator=g, dtype=torch.float64) - 1
    )
    axis = torch.nn.functional.normalize(torch.randn(num_keys, 3, generator=g, dtype=torch.float64), dim=-1)
    angle = rot_radius * torch.rand(num_keys, 1, generator=g, dtype=torch.float64)
    r_keys = rotvec_to_quat(axis * angle)
    keys = torch.arange(num_keys, dtype=torch.float64)  # key times, one per unit
    t = torch.linspace(0.0, num_keys - 1.0, num_frames, dtype=torch.float64)
    q = interpolate_keyframes(keys, q_keys, t)
    pos, quat = interpolate_poses(keys, p_keys, r_keys, t)
    return q.float(), pos.float(), quat.float()


def wrist_from_root(hand: Hand, root_pos: torch.Tensor, root_quat: torch.Tensor):
    """The human wrist pose that :meth:`Hand.root_pose_from_wrist` maps onto a robot root pose.

    Args:
        hand: the robot hand.
        root_pos: ``(B, 3)`` root position (m).
        root_quat: ``(B, 4)`` root orientation (wxyz).

    Returns:
        ``(wrist_pos (B, 3), wrist_quat (B, 4))``.

    """
    R, t = hand.wrist_alignment
    R_root = quat_to_matrix(root_quat)
    R_wrist = R_root @ R.to(R_root).T
    return root_pos + R_root @ t.to(R_root), matrix_to_quat(R_wrist)


def fk_sequence(
    hand: Hand,
    q: torch.Tensor,
    root_pos: torch.Tensor,
    root_quat: torch.Tensor,
    fps: float = 60.0,
    name: str = "fk",
    wrist: str = "root",
) -> Sequence:
    """A one-hand :class:`Sequence` of the keypoints a hand's own FK gives along a motion.

    Keypoints the hand does not map (NaN) are filled with the wrist keypoint so that the sequence stays finite;
    they carry no weight for that hand.

    Args:
        hand: the hand that makes the keypoints.
        q: ``(T, n_joints)`` joint angles.
        root_pos: ``(T, 3)`` root position (m).
        root_quat: ``(T, 4)`` root orientation (wxyz).
        fps: frame rate.
        name: sequence name.
        wrist: ``"root"``: the wrist pose that maps exactly onto the generating root pose
            (:func:`wrist_from_root`); ``"keypoints"``: as the keypoint loader makes it, the wrist keypoint and
            the orientation estimated from the palm keypoints.

    Raises:
        ValueError: an unknown ``wrist``.

    """
    with torch.no_grad():
        joints = hand.keypoints(q, root_pos, root_quat)
    joints = torch.where(torch.isnan(joints), joints[:, :1].expand_as(joints), joints)
    if wrist == "root":
        wrist_pos, wrist_quat = wrist_from_root(hand, root_pos, root_quat)
    elif wrist == "keypoints":
        wrist_pos, wrist_quat = joints[:, 0].clone(), wrist_frame_from_keypoints(joints, hand.side)
    else:
        raise ValueError(f"wrist must be 'root' or 'keypoints', got {wrist!r}")
    traj = make_hand(joints, wrist_quat, fps, hand.side, wrist_pos=wrist_pos)
    return make_sequence(
        {hand.side: traj},
        name=name,
        fps=fps,
        source=f"fk:{hand.cfg.name}",
        description=f"keypoints of {hand.cfg.name}'s own FK along a smooth random motion",
    )


def mano_standin(num_frames: int = 240, seed: int = 0, side: str = "right", num_keys: int = 6) -> Sequence:
    """A stand-in human: the articulated MANO hand's keypoints along a smooth random in-limit motion.

    The wrist keypoint includes ManipTrans' shift (the MANO embodiment's wrist offset) and the wrist pose is
    estimated from the keypoints, as the keypoint loader produces a human track.
    """
    from maniptrans.embodiments import load_embodiment

    hand = load_embodiment("mano").hand(side)
    q, pos, quat = random_motion(hand, num_frames, num_keys=num_keys, seed=seed)
    return fk_sequence(hand, q, pos, quat, name=f"mano_standin_{side}_{seed}", wrist="keypoints")
