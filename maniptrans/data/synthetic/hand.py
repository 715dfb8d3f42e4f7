"""The articulated MANO hand of the generator: batched torch forward kinematics, bone lengths and natural poses."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import torch

from maniptrans.config import TIPS
from maniptrans.data.synthetic.common import PALM, PARENTS, POSES
from maniptrans.geometry import quat_to_matrix


# --------------------------------------------------------------------------------------------- hand model
@functools.cache
def mano_hand(side: str):
    """The articulated MANO hand of ``side`` (``maniptrans.embodiments.Hand``, loaded once per process)."""
    from maniptrans.embodiments import load_embodiment

    return load_embodiment("mano").hand(side)


@dataclass(frozen=True)
class FingerChains:
    """The mano embodiment's kinematic tree as five parallel finger chains, for fast batched FK.

    Each keypoint 1..20 sits at the end of one step of one finger's chain (a chain step is a joint origin then a
    rotation about its axis); the chains are padded with identity steps to a common length ``L``.

    Attributes:
        rot: ``(5, L, 3, 3)`` joint origin rotations.
        trans: ``(5, L, 3)`` joint origin translations (m).
        axis: ``(5, L, 3, 3)`` skew matrices of the joint axes (zero for fixed joints and padding).
        q_index: ``(5, L)`` column of each step's angle in ``q`` padded with a zero column (index 22).
        kp_finger: ``(20,)`` finger of keypoints 1..20.
        kp_step: ``(20,)`` chain step of keypoints 1..20.
        kp_offset: ``(20, 3)`` keypoint offsets in their link frames (m).
        wrist_offset: ``(3,)`` the embodiment's keypoint 0 in the root frame (the ManipTrans-shifted wrist).
    """

    rot: torch.Tensor
    trans: torch.Tensor
    axis: torch.Tensor
    q_index: torch.Tensor
    kp_finger: torch.Tensor
    kp_step: torch.Tensor
    kp_offset: torch.Tensor
    wrist_offset: torch.Tensor

    @classmethod
    def from_hand(cls, hand) -> FingerChains:
        """Build the chains from a ``Hand`` (its ``tree`` and keypoint map); each finger must be a serial chain."""
        tree = hand.tree
        by_child = {j.child: j for j in tree._joints}
        kp_idx, kp_links, kp_offs = hand.keypoint_points
        chains: list[list] = []
        link_at: dict[int, tuple[int, int]] = {}
        for finger in range(5):
            tip_link = int(kp_links[kp_idx == TIPS[finger]][0])
            path, link = [], tip_link
            while link in by_child:
                path.append(by_child[link])
                link = by_child[link].parent
            path.reverse()
            for step, j in enumerate(path):
                link_at[j.child] = (finger, step)
            chains.append(path)
        L = max(len(c) for c in chains)
        rot = torch.eye(3).expand(5, L, 3, 3).clone()
        trans = torch.zeros(5, L, 3)
        axis = torch.zeros(5, L, 3, 3)
        q_index = torch.full((5, L), hand.num_joints, dtype=torch.long)
        for f, path in enumerate(chains):
            for step, j in enumerate(path):
                rot[f, step], trans[f, step] = j.origin[:3, :3].float(), j.origin[:3, 3].float()
                if j.kind == "revolute":
                    x, y, z = j.axis.float().tolist()
                    axis[f, step] = torch.tensor([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
                    q_index[f, step] = j.q_index
                elif j.kind != "fixed":
                    raise ValueError(f"FingerChains supports revolute and fixed joints, got {j.kind}")
        finger, step = torch.zeros(20, dtype=torch.long), torch.zeros(20, dtype=torch.long)
        offset, wrist = torch.zeros(20, 3), torch.zeros(3)
        for k, link, off in zip(kp_idx.tolist(), kp_links.tolist(), kp_offs, strict=True):
            if k == 0:
                wrist = off.clone()
                continue
            finger[k - 1], step[k - 1] = link_at[link]
            offset[k - 1] = off
        return cls(rot, trans, axis, q_index, finger, step, offset, wrist)

    def keypoints(self, q: torch.Tensor, root_pos: torch.Tensor, root_rot: torch.Tensor) -> torch.Tensor:
        """Keypoints ``(B, 21, 3)`` (m); keypoint 0 is the root position.

        Args:
            q: ``(B, 22)`` joint angles (rad).
            root_pos: ``(B, 3)`` root position (m).
            root_rot: ``(B, 4)`` root orientation (wxyz) or ``(B, 3, 3)`` rotation matrices.
        """
        B = q.shape[0]
        R = root_rot.to(q) if root_rot.shape[-1] == 3 else quat_to_matrix(root_rot.to(q))
        ang = torch.cat([q, q.new_zeros(B, 1)], dim=1)[:, self.q_index]  # (B, 5, L)
        K = self.axis.to(q)
        s, c = torch.sin(ang)[..., None, None], torch.cos(ang)[..., None, None]
        motion = torch.eye(3, dtype=q.dtype) + s * K + (1 - c) * (K @ K)  # (B, 5, L, 3, 3)
        local = self.rot.to(q) @ motion
        R = R[:, None].expand(B, 5, 3, 3)
        p = root_pos.to(q)[:, None].expand(B, 5, 3)
        Rs, ps = [], []
        for step in range(self.rot.shape[1]):
            p = p + (R @ self.trans[:, step].to(q)[..., None]).squeeze(-1)
            R = R @ local[:, :, step]
            Rs.append(R)
            ps.append(p)
        R_all, p_all = torch.stack(Rs, dim=2), torch.stack(ps, dim=2)  # (B, 5, L, ...)
        Rk, pk = R_all[:, self.kp_finger, self.kp_step], p_all[:, self.kp_finger, self.kp_step]
        kp = pk + (Rk @ self.kp_offset.to(q)[None, :, :, None]).squeeze(-1)
        return torch.cat([root_pos.to(q)[:, None], kp], dim=1)


@functools.cache
def finger_chains(side: str) -> FingerChains:
    """The :class:`FingerChains` of the mano hand of ``side`` (built once per process)."""
    return FingerChains.from_hand(mano_hand(side))


def mano_keypoints(side: str, q: torch.Tensor, wrist_pos: torch.Tensor, wrist_rot: torch.Tensor) -> torch.Tensor:
    """MANO keypoints ``(B, 21, 3)`` (m) with keypoint 0 the wrist joint (the FK root, unshifted).

    The mano embodiment's forward kinematics, evaluated finger-parallel (:class:`FingerChains`); keypoints 1..20
    equal ``mano_hand(side).keypoints``.

    Args:
        side: ``"right"`` or ``"left"``.
        q: ``(B, 22)`` joint angles (rad), mano embodiment order.
        wrist_pos: ``(B, 3)`` root position (m).
        wrist_rot: ``(B, 4)`` root orientation (wxyz) or ``(B, 3, 3)`` rotation matrices.
    """
    return finger_chains(side).keypoints(q, wrist_pos, wrist_rot)


def bone_lengths(joints: torch.Tensor) -> torch.Tensor:
    """Lengths ``(..., 20)`` (m) of the 20 bones of keypoints ``(..., 21, 3)`` (child minus parent)."""
    child = torch.arange(1, 21)
    return (joints[..., child, :] - joints[..., list(PARENTS[1:]), :]).norm(dim=-1)


def skeleton_points(joints: torch.Tensor) -> torch.Tensor:
    """Keypoints plus bone midpoints ``(..., 41, 3)``: the points kept out of objects."""
    mid = 0.5 * (joints[..., 1:, :] + joints[..., list(PARENTS[1:]), :])
    return torch.cat([joints, mid], dim=-2)


def point_margins() -> torch.Tensor:
    """``(41,)`` clearance (m) each :func:`skeleton_points` point keeps from an object surface.

    Palm keypoints 12 mm, midpoints of the palm bones (wrist to CMC/MCPs) 10 mm, the thumb's metacarpal 8 mm,
    the other finger joints and bone midpoints 6 mm (about the finger radius); tips 0 (handled per contact).
    """
    m = torch.full((41,), 0.006)
    m[list(PALM)] = 0.012
    m[list(TIPS)] = 0.0
    m[[20 + c for c in (1, 5, 9, 13, 17)]] = 0.010  # bone midpoint of child c sits at 20 + c
    m[20 + 2] = 0.008
    return m


def natural_pose(name: str) -> torch.Tensor:
    """A named natural pose ``(22,)`` (rad) of :data:`POSES`, clamped to the joint limits."""
    if name not in POSES:
        raise ValueError(f"unknown hand pose {name!r}; expected one of {sorted(POSES)}")
    lo, hi = mano_hand("right").joint_limits.unbind(-1)
    return torch.tensor(POSES[name]).clamp(lo, hi)


def random_pose(gen: torch.Generator, names: tuple[str, ...] | None = None, noise: float = 0.08) -> torch.Tensor:
    """A natural pose ``(22,)`` drawn from ``names`` with Gaussian joint noise ``noise`` (rad), within limits."""
    names = tuple(POSES) if names is None else names
    k = int(torch.randint(len(names), (1,), generator=gen))
    lo, hi = mano_hand("right").joint_limits.unbind(-1)
    return (natural_pose(names[k]) + noise * torch.randn(22, generator=gen)).clamp(lo, hi)
