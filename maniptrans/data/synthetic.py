"""Synthetic hand and hand-object motion, deterministic from a seed (the ``synthetic`` loader).

Two products, both built on the articulated MANO hand (``load_embodiment("mano")``, batched torch FK):

- **hand-only** motion for imitator pre-training: the 21 MANO keypoints animated with smooth wrist paths in SE(3)
  (sums of sinusoids in position inside a workspace above the table and in rotation-vector space) and finger motion
  blended (minimum jerk) between natural poses of the 22-DoF joint space (open, relaxed, fist, point, pinch, grasp,
  ...) with small random variation;
- **hand-object** sequences for the residual stage: a box, cylinder or sphere on the table, grasped by one or two
  hands (approach, grasp, lift, move/rotate, place, release). Grasps are solved by a small batched torch
  optimisation of the wrist pose and the 22 joint angles that puts the contacting fingertips on the object surface
  (analytic signed distances), keeps the other keypoints out of the object and above the table; while carried the
  object moves rigidly with the grasping hand(s).

Frames and units follow DESIGN.md: metres, radians, wxyz quaternions, world z up with the table top at z = 0.
``HandTrajectory.wrist_pos``/``wrist_quat`` are the MANO wrist frame (the FK root); keypoint 0 is MANO joint 0
(the root position, *unshifted*, as the MANO loaders deliver it; the preprocessing chain applies the ManipTrans
wrist shift, after which it equals the mano embodiment's own keypoint 0).

Everything draws from a local ``torch.Generator`` seeded per sequence from ``cfg.seed`` and the sequence index;
no global random state is touched.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import torch

from maniptrans.config import TIPS, SyntheticDataConfig
from maniptrans.data.loaders import register_loader
from maniptrans.data.objects import primitive_uri
from maniptrans.data.preprocess import make_hand, make_object
from maniptrans.data.schema import HandTrajectory, Sequence, make_sequence
from maniptrans.geometry import matrix_to_quat, quat_apply, quat_conj, quat_mul, quat_slerp, quat_to_matrix

FPS = 60.0
KINDS = ("hand_only", "hand_object")
TASKS = ("single", "bimanual_lift", "bimanual_two", "handover")
SHAPES = ("box", "cylinder", "sphere")
SIDES = ("right", "left")
PALM = (0, 1, 5, 9, 13, 17)  # keypoints inside the palm
#: parent of every keypoint (the 20 bones of the 21-keypoint skeleton)
PARENTS = (-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19)
#: hand-only wrist workspace (m): x per side, y, z above the table
WORKSPACE = {"right": (0.02, 0.32), "left": (-0.32, -0.02), "y": (-0.15, 0.15), "z": (0.05, 0.35)}
TABLE_MARGIN = 0.008  # m: keypoints (bone axes) stay at least this high above the table
GRASPABLE = (0.04, 0.08)  # m: graspable width of a one-hand object
LARGE = (0.15, 0.25)  # m: size of a bimanual object

# joint order of the mano embodiment: index, middle, ring, pinky (1y, 1z, 2, 3) then thumb (1x, 1y, 1z, 2y, 2z, 3)
_F = {"open": (0.0, 0.05, 0.05, 0.05), "relaxed": (0.0, 0.3, 0.4, 0.25), "curl": (0.0, 0.9, 1.0, 0.6)}
_FIST = (0.0, 1.45, 1.6, 1.1)
_THUMB = {
    "out": (0.0, 0.25, -0.2, 0.2, 0.0, 0.05),
    "relaxed": (0.2, 0.0, 0.2, 0.0, 0.2, 0.2),
    "over": (0.5, -0.3, 0.8, 0.0, 0.8, 0.9),
    "oppose": (0.5, -0.25, 0.6, 0.0, 0.4, 0.3),
}


def _pose(index, middle, ring, pinky, thumb, spread: float = 0.0) -> tuple[float, ...]:
    fingers = [list(index), list(middle), list(ring), list(pinky)]
    for f, s in zip(fingers, (1.0, 0.3, -0.4, -1.0), strict=True):
        f[0] = spread * s
    return tuple(v for f in fingers for v in f) + tuple(thumb)


#: natural hand poses in the 22-DoF joint space (rad), the keyframes of the finger motion
POSES: dict[str, tuple[float, ...]] = {
    "flat": _pose(_F["open"], _F["open"], _F["open"], _F["open"], _THUMB["out"]),
    "spread": _pose(_F["open"], _F["open"], _F["open"], _F["open"], _THUMB["out"], spread=0.17),
    "relaxed": _pose(_F["relaxed"], _F["relaxed"], _F["relaxed"], (0.0, 0.4, 0.5, 0.3), _THUMB["relaxed"]),
    "fist": _pose(_FIST, _FIST, _FIST, _FIST, _THUMB["over"]),
    "point": _pose(_F["open"], _FIST, _FIST, _FIST, _THUMB["over"]),
    "pinch": _pose((0.0, 0.6, 0.7, 0.4), (0.0, 0.4, 0.4, 0.3), _F["relaxed"], _F["relaxed"], _THUMB["oppose"]),
    "tripod": _pose((0.0, 0.6, 0.7, 0.4), (0.0, 0.6, 0.7, 0.4), _F["curl"], _F["curl"], _THUMB["oppose"]),
    "grasp": _pose(_F["curl"], _F["curl"], _F["curl"], _F["curl"], _THUMB["oppose"]),
    "hook": _pose((0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0),
                  _THUMB["relaxed"]),
}  # fmt: skip


class _one_thread:
    """Run on one intra-op thread, then restore the previous count.

    The generator's tensors are small (at most a few thousand frames); on one thread they run several times faster
    than split over contended cores.
    """

    def __enter__(self):
        self.n = torch.get_num_threads()
        torch.set_num_threads(1)

    def __exit__(self, *exc):
        torch.set_num_threads(self.n)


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


def _point_margins() -> torch.Tensor:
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


# --------------------------------------------------------------------------------------------- interpolation
def min_jerk(s: torch.Tensor) -> torch.Tensor:
    """Minimum-jerk blend ``10 s^3 - 15 s^4 + 6 s^5`` of ``s`` in [0, 1] (zero velocity and acceleration at ends)."""
    s = s.clamp(0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


def _segments(times: torch.Tensor, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    idx = (torch.searchsorted(times, t, right=True) - 1).clamp(0, len(times) - 2)
    span = (times[idx + 1] - times[idx]).clamp_min(1e-9)
    return idx, min_jerk((t - times[idx]) / span)


def interpolate_keyframes(times: torch.Tensor, values: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """Piecewise minimum-jerk interpolation of keyframes, held constant outside them.

    Args:
        times: ``(K,)`` non-decreasing keyframe times (s), ``K >= 2``.
        values: ``(K, D)`` keyframe values.
        t: ``(T,)`` query times (s).

    Returns:
        ``(T, D)`` values.
    """
    idx, w = _segments(times, t)
    return values[idx] + w[:, None] * (values[idx + 1] - values[idx])


def interpolate_poses(
    times: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor, t: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Minimum-jerk interpolation of poses: positions ``(K, 3)`` linearly, orientations ``(K, 4)`` by slerp.

    Returns:
        ``(pos (T, 3), quat (T, 4))`` at times ``t`` ``(T,)``.
    """
    idx, w = _segments(times, t)
    p = pos[idx] + w[:, None] * (pos[idx + 1] - pos[idx])
    return p, quat_slerp(quat[idx], quat[idx + 1], w)


def rotvec_matrix(r: torch.Tensor) -> torch.Tensor:
    """Rotation matrices ``(..., 3, 3)`` of rotation vectors ``(..., 3)`` (Rodrigues; differentiable at zero)."""
    zero = torch.zeros_like(r[..., 0])
    x, y, z = r.unbind(-1)
    K = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(*r.shape[:-1], 3, 3)
    a2 = (r * r).sum(-1)[..., None, None]
    small = a2 < 1e-8
    a = a2.clamp_min(1e-8).sqrt()
    s = torch.where(small, 1.0 - a2 / 6.0, torch.sin(a) / a)
    c = torch.where(small, 0.5 - a2 / 24.0, (1.0 - torch.cos(a)) / a2.clamp_min(1e-8))
    return torch.eye(3, dtype=r.dtype) + s * K + c * (K @ K)


def _frame(x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
    """Rotation ``(3, 3)`` with columns ``x``, ``y`` (orthonormalised) and ``x cross y``."""
    x = torch.nn.functional.normalize(x, dim=-1)
    y = torch.nn.functional.normalize(y - (y * x).sum(-1, keepdim=True) * x, dim=-1)
    return torch.stack([x, y, torch.linalg.cross(x, y)], dim=-1)


def wrist_frame(side: str, palm_normal: torch.Tensor, fingers: torch.Tensor) -> torch.Tensor:
    """MANO wrist orientation ``(3, 3)`` whose palm faces ``palm_normal`` and whose fingers point along ``fingers``.

    MANO's right wrist frame has the fingers along -x and the palm facing -y; the left one (the mirror image)
    has the fingers along +x.
    """
    x = -fingers if side == "right" else fingers
    return _frame(x, -palm_normal)


# --------------------------------------------------------------------------------------------- hand-only motion
def sinusoid_curve(
    gen: torch.Generator, t: torch.Tensor, dims: int, amplitude: torch.Tensor, freq: tuple[float, float] = (0.1, 0.5)
) -> torch.Tensor:
    """A smooth random curve ``(T, dims)``: per dimension a sum of three sinusoids bounded by ``amplitude``.

    Args:
        gen: random generator.
        t: ``(T,)`` times (s).
        dims: number of dimensions.
        amplitude: ``(dims,)`` bound on ``|curve|`` per dimension.
        freq: frequency range (Hz) of the terms.
    """
    n = 3
    f = freq[0] + (freq[1] - freq[0]) * torch.rand(dims, n, generator=gen)
    phase = 2 * math.pi * torch.rand(dims, n, generator=gen)
    w = torch.rand(dims, n, generator=gen) + 0.2
    w = w / w.sum(-1, keepdim=True) * amplitude[:, None]
    return (w[None] * torch.sin(2 * math.pi * f[None] * t[:, None, None] + phase[None])).sum(-1)


def home_orientation(side: str) -> torch.Tensor:
    """``(3, 3)`` the resting wrist orientation: palm down, fingers forward (+y)."""
    return wrist_frame(side, torch.tensor([0.0, 0.0, -1.0]), torch.tensor([0.0, 1.0, 0.0]))


def wrist_path(gen: torch.Generator, t: torch.Tensor, side: str) -> tuple[torch.Tensor, torch.Tensor]:
    """A smooth random wrist path inside :data:`WORKSPACE`.

    Positions are the workspace centre plus a sum of sinusoids bounded by the workspace half-size; orientations
    are a random base (yaw, roll, pitch about the palm-down, fingers-forward pose) times the exponential of a
    smooth rotation-vector curve (up to about 0.8 rad).

    Returns:
        ``(pos (T, 3), quat (T, 4))``.
    """
    lo = torch.tensor([WORKSPACE[side][0], WORKSPACE["y"][0], WORKSPACE["z"][0]])
    hi = torch.tensor([WORKSPACE[side][1], WORKSPACE["y"][1], WORKSPACE["z"][1]])
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    amp = half * (0.4 + 0.55 * torch.rand(3, generator=gen))
    pos = centre + sinusoid_curve(gen, t, 3, amp)
    base_rv = torch.tensor([0.5, 0.4, 0.8]) * (2 * torch.rand(3, generator=gen) - 1)
    rv = sinusoid_curve(gen, t, 3, torch.full((3,), 0.35) + 0.45 * torch.rand(3, generator=gen), (0.1, 0.4))
    R = rotvec_matrix(rv) @ rotvec_matrix(base_rv) @ home_orientation(side)
    return pos, matrix_to_quat(R)


def finger_motion(gen: torch.Generator, t: torch.Tensor, hold: tuple[float, float] = (0.35, 0.9)) -> torch.Tensor:
    """Joint angles ``(T, 22)`` (rad) blended (minimum jerk) between random natural poses every ``hold`` seconds."""
    times = [0.0]
    while times[-1] < float(t[-1]):
        times.append(times[-1] + hold[0] + (hold[1] - hold[0]) * float(torch.rand(1, generator=gen)))
    keys = torch.stack([random_pose(gen) for _ in times])
    return interpolate_keyframes(torch.tensor(times), keys, t)


def table_lift(joints: torch.Tensor, fps: float, margin: float = 0.01, window_s: float = 0.25) -> torch.Tensor:
    """Smooth upward offset ``(T,)`` (m) that keeps every keypoint ``(T, 21, 3)`` at least ``margin`` above z = 0.

    The per-frame need is dilated over ``window_s`` and then twice box-filtered over half of it, so the result
    is continuous with a continuous derivative and never below the need.
    """
    need = (margin - joints[..., 2].amin(-1)).clamp_min(0.0)
    w = max(int(window_s * fps) | 1, 3)
    pad = torch.nn.functional.pad(need[None, None], (w // 2, w // 2), mode="replicate")
    lift = torch.nn.functional.max_pool1d(pad, w, stride=1)
    half = max((w // 2) | 1, 1)
    for _ in range(2):
        padded = torch.nn.functional.pad(lift, (half // 2, half // 2), mode="replicate")
        lift = torch.nn.functional.avg_pool1d(padded, half, stride=1)
    return lift[0, 0]


def hand_only_trajectory(gen: torch.Generator, num_frames: int, fps: float, side: str) -> HandTrajectory:
    """One hand moving freely: smooth wrist path and finger motion, keypoints by batched FK.

    Args:
        gen: random generator.
        num_frames: ``T``.
        fps: frames per second.
        side: ``"right"`` or ``"left"``.

    Returns:
        The trajectory; the wrist stays inside :data:`WORKSPACE` and every keypoint above the table.
    """
    with _one_thread():
        t = torch.arange(num_frames, dtype=torch.float32) / fps
        pos, quat = wrist_path(gen, t, side)
        q = finger_motion(gen, t)
        joints = mano_keypoints(side, q, pos, quat)
        lift = table_lift(joints, fps)
        if bool((lift > 0).any()):
            pos = pos.clone()
            pos[:, 2] = (pos[:, 2] + lift).clamp(*WORKSPACE["z"])
            joints = mano_keypoints(side, q, pos, quat)
        return make_hand(joints, quat, fps, side, wrist_pos=pos)


def hand_only_sequence(
    gen: torch.Generator, seconds: float, fps: float = FPS, sides: tuple[str, ...] = ("right",), name: str = "hand"
) -> Sequence:
    """A hand-only :class:`Sequence` (no objects) with one independent motion per side."""
    T = max(int(round(seconds * fps)) + 1, 2)
    hands = {side: hand_only_trajectory(gen, T, fps, side) for side in SIDES if side in sides}
    desc = f"hand_only: {' and '.join(hands)} hand{'s' if len(hands) > 1 else ''} moving freely"
    return make_sequence(hands, name=name, fps=fps, source="synthetic", description=desc)


# --------------------------------------------------------------------------------------------- primitives
def _safe_norm(x: torch.Tensor) -> torch.Tensor:
    return (x * x).sum(-1).clamp_min(1e-18).sqrt()


@dataclass(frozen=True)
class Primitive:
    """A box, cylinder (axis z) or sphere centred at its frame origin.

    Attributes:
        kind: ``box``, ``cylinder`` or ``sphere``.
        size: box full extents ``(x, y, z)``, cylinder ``(radius, height)``, sphere ``(radius,)`` (m), as
            :func:`maniptrans.data.objects.make_mesh`.
    """

    kind: str
    size: tuple[float, ...]

    @property
    def half_extents(self) -> torch.Tensor:
        """``(3,)`` half size of the bounding box (m)."""
        s = self.size
        if self.kind == "box":
            return torch.tensor(s[:3]) / 2
        if self.kind == "cylinder":
            return torch.tensor([s[0], s[0], s[1] / 2])
        return torch.tensor([s[0]] * 3)

    @property
    def uri(self) -> str:
        """Primitive mesh reference (``primitive:<kind>:<size>``)."""
        return primitive_uri(self.kind, self.size)

    def sdf(self, p: torch.Tensor) -> torch.Tensor:
        """Signed distance ``(...)`` (m, positive outside) of points ``(..., 3)`` in the object frame."""
        if self.kind == "box":
            d = p.abs() - self.half_extents.to(p)
            return _safe_norm(d.clamp_min(0.0)) + d.amax(-1).clamp_max(0.0)
        if self.kind == "cylinder":
            r, hh = self.size[0], self.size[1] / 2
            d = torch.stack([_safe_norm(p[..., :2]) - r, p[..., 2].abs() - hh], dim=-1)
            return _safe_norm(d.clamp_min(0.0)) + d.amax(-1).clamp_max(0.0)
        return _safe_norm(p) - self.size[0]

    def world_sdf(self, p: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
        """Signed distance ``(B, P)`` of world points ``(B, P, 3)`` to the object at ``pos (B, 3)``, ``quat (B, 4)``."""
        local = quat_apply(quat_conj(quat)[:, None], p - pos[:, None])
        return self.sdf(local)

    def lowest_z(self, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
        """Height ``(B,)`` (m) of the lowest surface point of the object at ``pos (B, 3)``, ``quat (B, 4)``."""
        Rz = quat_to_matrix(quat)[:, 2]  # world z row: Rz[i] = z-component of the object's axis i
        if self.kind == "box":
            return pos[:, 2] - (Rz.abs() * self.half_extents).sum(-1)
        if self.kind == "cylinder":
            r, hh = self.size[0], self.size[1] / 2
            c = Rz[:, 2].abs()
            return pos[:, 2] - hh * c - r * (1 - c * c).clamp_min(0).sqrt()
        return pos[:, 2] - self.size[0]


def sample_primitive(gen: torch.Generator, kind: str, large: bool = False) -> Primitive:
    """A primitive of plausible random size: graspable (4-8 cm wide) or, with ``large``, bimanual (15-25 cm)."""
    if kind not in SHAPES:
        raise ValueError(f"unknown object shape {kind!r}; expected one of {SHAPES}")
    lo, hi = LARGE if large else GRASPABLE

    def u(a: float, b: float) -> float:
        return round(a + (b - a) * float(torch.rand(1, generator=gen)), 4)

    if kind == "box":
        return Primitive("box", (u(lo, hi), u(lo, hi), u(lo, hi) if large else u(0.04, 0.10)))
    if kind == "cylinder":
        return Primitive("cylinder", (u(lo, hi) / 2, u(lo, hi) if large else u(0.05, 0.11)))
    return Primitive("sphere", (u(lo, hi) / 2,))


def _rest_pose(prim: Primitive, xy: tuple[float, float], yaw: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Object pose ``(pos (3,), quat (4,))`` resting on the table at ``xy`` with heading ``yaw``."""
    quat = torch.tensor([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    pos = torch.tensor([xy[0], xy[1], 0.0])
    pos[2] = -prim.lowest_z(pos[None], quat[None])[0]
    return pos, quat


def tip_object_distance(
    tips: torch.Tensor, objects: list[tuple[Primitive, torch.Tensor, torch.Tensor]]
) -> torch.Tensor:
    """Signed distance ``(T, 5)`` (m, positive outside) from fingertips ``(T, 5, 3)`` to the nearest object.

    Args:
        tips: fingertip positions, thumb..pinky.
        objects: ``[(primitive, pos (T, 3), quat (T, 4)), ...]``; empty gives ``inf``.
    """
    out = torch.full(tips.shape[:2], math.inf)
    for prim, pos, quat in objects:
        out = torch.minimum(out, prim.world_sdf(tips, pos, quat))
    return out


# --------------------------------------------------------------------------------------------- grasps
@dataclass
class GraspSpec:
    """Where and how a hand grasps an object (axes in the object frame).

    Attributes:
        mode: ``wrap`` (thumb against fingers across ``axis``, palm on the ``normal`` side), ``press`` (all five
            fingertips on the face whose outward normal is ``normal``) or ``flat`` (palm and finger pads flat on that
            face, every joint centre at its skin depth from the surface: how people hold a big box between two
            hands; the large bimanual objects).
        normal: ``(3,)`` unit object-frame direction from the object towards the palm.
        axis: ``(3,)`` wrap: the opposition axis (fingers on its + side, thumb on its - side); press and flat: the
            direction the fingers point.
        depth: wrap: how far (m) from the ``normal`` extreme of the object the contacts lie.
        fingers: wrap: how many of index, middle, ring, pinky touch (1-4); press: all do.
        avoid: ``(P, 3)`` world points (another hand) to keep at least 2 cm away from, or None.
        table: keep the hand above the table (the object rests on it at grasp time).
    """

    mode: str
    normal: torch.Tensor
    axis: torch.Tensor
    depth: float = 0.02
    fingers: int = 4
    avoid: torch.Tensor | None = None
    table: bool = True


@dataclass
class Grasp:
    """A solved grasp (world frame at the object's pose of grasp time).

    Attributes:
        side: ``"right"`` or ``"left"``.
        q: ``(22,)`` joint angles (rad).
        wrist_pos: ``(3,)`` m.
        wrist_quat: ``(4,)`` wxyz.
        q_open: ``(22,)`` the pre-grasp (opened) joint angles at the same wrist pose.
        contacts: ``(5,)`` bool, which fingertips touch (thumb..pinky).
        tip_dist: ``(5,)`` signed fingertip-surface distances (m).
        palm_normal: ``(3,)`` world direction from the object towards the palm (the approach direction reversed).
        loss: the optimiser's final objective.
    """

    side: str
    q: torch.Tensor
    wrist_pos: torch.Tensor
    wrist_quat: torch.Tensor
    q_open: torch.Tensor
    contacts: torch.Tensor
    tip_dist: torch.Tensor
    palm_normal: torch.Tensor
    loss: float = 0.0


def surface_along(
    prim: Primitive, start: torch.Tensor, direction: torch.Tensor, max_dist: float = 0.5, steps: int = 40
) -> torch.Tensor:
    """Where rays from interior points ``start (N, 3)`` along unit ``direction (N, 3)`` leave the object (bisection)."""
    lo = torch.zeros(start.shape[0])
    hi = torch.full((start.shape[0],), max_dist)
    for _ in range(steps):
        mid = (lo + hi) / 2
        inside = prim.sdf(start + mid[:, None] * direction) < 0
        lo, hi = torch.where(inside, mid, lo), torch.where(inside, hi, mid)
    return start + ((lo + hi) / 2)[:, None] * direction


def extent_along(prim: Primitive, direction: torch.Tensor, start: torch.Tensor | None = None) -> float:
    """Distance (m) from ``start`` (default: the centre) to the surface along the unit ``direction`` (object frame)."""
    start = torch.zeros(3) if start is None else start
    return float((surface_along(prim, start[None], direction[None])[0] - start).norm())


def _wrap_targets(prim: Primitive, spec: GraspSpec, lateral: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Object-frame contact targets ``(5, 3)`` and mask ``(5,)`` of a wrap grasp (thumb opposite the fingers)."""
    n, g = spec.normal, spec.axis
    centre = n * (extent_along(prim, n) - spec.depth)
    width = min(extent_along(prim, lateral, centre), extent_along(prim, -lateral, centre))
    spacing = 0.019
    k = torch.arange(spec.fingers, dtype=torch.float32)
    offsets = ((spec.fingers - 1) / 2 - k) * spacing
    offsets = offsets.clamp(-(width - 0.007), width - 0.007)
    starts = torch.cat([centre[None], centre + offsets[:, None] * lateral])
    dirs = torch.cat([-g[None], g.expand(spec.fingers, 3)])
    pts = surface_along(prim, starts, dirs)
    targets = torch.zeros(5, 3)
    targets[: 1 + spec.fingers] = pts
    mask = torch.zeros(5, dtype=torch.bool)
    mask[: 1 + spec.fingers] = True
    return targets, mask


def _grasp_objective(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    spec: GraspSpec,
    goal: torch.Tensor,
    mask: torch.Tensor,
    q: torch.Tensor,
    pos: torch.Tensor,
    R: torch.Tensor,
    q_ref: torch.Tensor,
    pull: float = 0.3,
) -> torch.Tensor:
    """Per-candidate grasp cost ``(K,)`` (distances in cm, squared).

    ``goal`` is ``(5, 3)`` world contact targets (wrap; rows of ``mask``) or ``(3,)`` the point the fingertips'
    centroid is pulled to (press).
    """
    K = q.shape[0]
    kp = mano_keypoints(side, q, pos, R)
    pts = skeleton_points(kp)
    sd = prim.world_sdf(pts, obj_pos.expand(K, 3), obj_quat.expand(K, 4)) * 100.0
    tips = sd[:, list(TIPS)]
    cost = 30.0 * (tips[:, mask] ** 2).sum(-1)
    cost = cost + 30.0 * ((_point_margins() * 100.0 - sd).clamp_min(0.0) ** 2).sum(-1)
    cost = cost + 30.0 * ((0.8 - tips[:, ~mask]).clamp_min(0.0) ** 2).sum(-1)  # free tips 8 mm clear
    tip_pos = kp[:, list(TIPS)]
    if goal.dim() == 2:
        cost = cost + pull * (((tip_pos[:, mask] - goal[mask]) * 100.0) ** 2).sum((-1, -2))
    else:  # press: the tips centre on the face; flat: the palm does, so that the grip spans the centre of mass
        centre = kp[:, list(PALM)].mean(1) if spec.mode == "flat" else tip_pos.mean(1)
        cost = cost + pull * (((centre - goal) * 100.0) ** 2).sum(-1)
    if spec.mode == "flat":  # palm and finger joints at skin depth: pressed onto the face, not hovering
        skin = _point_margins() * 100.0
        skin[list(TIPS)] = 0.5  # tip keypoints are the pads' centres, 5 mm under the skin
        cost = cost + 10.0 * ((sd - skin).clamp_min(0.0) ** 2).sum(-1)
    if spec.table:
        cost = cost + 30.0 * ((TABLE_MARGIN - pts[..., 2]).clamp_min(0.0) * 100.0).pow(2).sum(-1)
    if spec.avoid is not None:
        d = torch.cdist(pts, spec.avoid.expand(K, *spec.avoid.shape)) * 100.0
        cost = cost + 10.0 * ((2.0 - d).clamp_min(0.0) ** 2).sum((-1, -2))
    return cost + 0.05 * ((q - q_ref) ** 2).sum(-1)


def solve_grasp(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    spec: GraspSpec,
    gen: torch.Generator,
    candidates: int = 6,
    iters: int = 160,
) -> Grasp:
    """Solve a grasp: wrist pose and 22 joint angles putting the contacting fingertips on the object surface.

    Batched Adam over ``candidates`` random starts (orientation jitter, natural grasp poses with noise) on: squared
    fingertip signed distances, weak pulls towards contact targets (thumb opposite the fingers) or the face centre,
    hinge penalties on skeleton points closer to the surface than their clearance (palm 12 mm, bones 6-10 mm), on
    non-contacting tips closer than 8 mm, on points below the table and near ``spec.avoid``; joints are clamped to
    their limits after every step. The best candidate wins.

    Args:
        side: ``"right"`` or ``"left"``.
        prim: the object shape.
        obj_pos: ``(3,)`` object position (m).
        obj_quat: ``(4,)`` object orientation (wxyz).
        spec: grasp type and placement.
        gen: random generator.
        candidates: parallel random starts.
        iters: optimiser steps.

    Returns:
        The solved :class:`Grasp`.
    """
    with _one_thread():
        grasp = _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, candidates, iters)
        if float(grasp.tip_dist[grasp.contacts].abs().max()) > 0.003:  # rare: once more, wider and longer
            again = _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, 2 * candidates, 2 * iters)
            grasp = again if again.loss < grasp.loss else grasp
        return grasp


def _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, candidates, iters) -> Grasp:
    R_o = quat_to_matrix(obj_quat)
    n_w, a_w = R_o @ spec.normal, R_o @ spec.axis
    R0 = wrist_frame(side, -n_w, a_w)
    lo, hi = mano_hand(side).joint_limits.unbind(-1)
    K = candidates
    if spec.mode == "wrap":
        lateral = R_o.T @ R0[:, 2]  # thumb side, object frame: the index finger sits nearest the thumb
        targets, mask = _wrap_targets(prim, spec, lateral)
        goal = obj_pos + targets @ R_o.T
        centre = goal[mask].mean(0)
        names = ("grasp", "tripod", "pinch")
    elif spec.mode in ("press", "flat"):
        mask = torch.ones(5, dtype=torch.bool)
        goal = obj_pos + R_o @ (spec.normal * extent_along(prim, spec.normal))
        centre = goal + 0.01 * n_w
        names = ("relaxed",) if spec.mode == "press" else ("flat",)
    else:
        raise ValueError(f"unknown grasp mode {spec.mode!r}; expected wrap, press or flat")
    q_ref = torch.stack([random_pose(gen, names, noise=0.05) for _ in range(K)])
    jitter = 0.12 * torch.randn(K, 3, generator=gen)
    jitter[0] = 0.0
    R_init = rotvec_matrix(jitter) @ R0
    # place the wrist so that the reference pose's contacting tips centre on the contacts
    kp0 = mano_keypoints(side, q_ref, torch.zeros(K, 3), torch.eye(3).expand(K, 3, 3))
    anchor = kp0[:, list(PALM)].mean(1) if spec.mode == "flat" else kp0[:, list(TIPS)][:, mask].mean(1)
    pos_init = centre - (R_init @ anchor[..., None]).squeeze(-1)
    dp = torch.zeros(K, 3, requires_grad=True)  # cm
    rv = torch.zeros(K, 3, requires_grad=True)
    q = q_ref.clone().requires_grad_(True)
    opt = torch.optim.Adam([dp, rv, q], lr=0.03)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, iters, eta_min=0.002)
    args = (side, prim, obj_pos, obj_quat, spec, goal, mask)
    for i in range(iters):
        opt.zero_grad()
        pull = 0.3 * max(1.0 - 1.5 * i / iters, 0.03)  # the targets guide early on, then the surface decides
        cost = _grasp_objective(*args, q, pos_init + 0.01 * dp, rotvec_matrix(rv) @ R_init, q_ref, pull)
        cost.sum().backward()
        opt.step()
        sched.step()
        with torch.no_grad():
            q.copy_(torch.maximum(torch.minimum(q, hi), lo))
    with torch.no_grad():
        pos, R = pos_init + 0.01 * dp, rotvec_matrix(rv) @ R_init
        cost = _grasp_objective(*args, q, pos, R, q_ref, 0.0)
        best = int(cost.argmin())
        quat = matrix_to_quat(R[best])
        tips = mano_keypoints(side, q[best : best + 1], pos[best : best + 1], quat[None])[:, list(TIPS)]
        tip_dist = prim.world_sdf(tips, obj_pos[None], obj_quat[None])[0]
        q_best = q[best].detach().clone()
    q_open = open_pose(side, prim, obj_pos, obj_quat, q_best, pos[best], quat)
    return Grasp(side, q_best, pos[best].clone(), quat, q_open, mask, tip_dist, n_w, float(cost[best]))


def _surface_normal(prim: Primitive, p: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
    """Outward unit normals ``(P, 3)`` (world) of the object's distance field at world points ``p (P, 3)``."""
    p = p.detach().clone().requires_grad_(True)
    with torch.enable_grad():
        prim.world_sdf(p[None], pos[None], quat[None]).sum().backward()
    return torch.nn.functional.normalize(p.grad, dim=-1)


def open_pose(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    q: torch.Tensor,
    wrist_pos: torch.Tensor,
    wrist_quat: torch.Tensor,
    clearance: float = 0.02,
    iters: int = 60,
) -> torch.Tensor:
    """The pre-grasp joint angles ``(22,)``: every fingertip backed off ``clearance`` (m) along the surface normal.

    Adam on the joints at the fixed wrist pose: fingertips towards their backed-off targets, and the skeleton kept
    clear of the object (as in :func:`solve_grasp`) at the open pose and at three points of the straight joint
    path back to ``q``, so that closing (and opening) the hand moves each tip onto the surface without cutting
    through the object.
    """
    lo, hi = mano_hand(side).joint_limits.unbind(-1)
    s = torch.tensor([0.25, 0.5, 0.75, 1.0])[:, None]
    n = len(s)
    wp, wq = wrist_pos.expand(n, 3), wrist_quat.expand(n, 4)
    op, oq = obj_pos.expand(n, 3), obj_quat.expand(n, 4)
    start = mano_keypoints(side, q[None], wp[:1], wq[:1])[0, list(TIPS)]
    target = start + clearance * _surface_normal(prim, start, obj_pos, obj_quat)
    margin = _point_margins() * 100.0
    margin[list(TIPS)] = 0.3
    dq = torch.zeros(22, requires_grad=True)
    opt = torch.optim.Adam([dq], lr=0.03)
    for _ in range(iters):
        opt.zero_grad()
        x = (q + dq).clamp(lo, hi)
        kp = mano_keypoints(side, q + s * (x - q), wp, wq)
        sd = prim.world_sdf(skeleton_points(kp), op, oq) * 100.0
        cost = (((kp[-1, list(TIPS)] - target) * 100.0) ** 2).sum() + 30.0 * ((margin - sd).clamp_min(0) ** 2).sum()
        cost.backward()
        opt.step()
    return (q + dq).detach().clamp(lo, hi)


# --------------------------------------------------------------------------------------------- hand-object timelines
@dataclass
class ObjectPlan:
    """An object's keyframed motion.

    Attributes:
        name: object name.
        prim: its shape.
        times: keyframe times (s).
        pos: ``(K, 3)`` positions.
        quat: ``(K, 4)`` orientations.
    """

    name: str
    prim: Primitive
    times: list[float]
    pos: list[torch.Tensor]
    quat: list[torch.Tensor]

    def add(self, time: float, pos: torch.Tensor, quat: torch.Tensor) -> None:
        """Append a keyframe."""
        self.times.append(time)
        self.pos.append(pos)
        self.quat.append(quat)

    def at(self, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Poses ``(pos (T, 3), quat (T, 4))`` at times ``t`` ``(T,)``."""
        return interpolate_poses(torch.tensor(self.times), torch.stack(self.pos), torch.stack(self.quat), t)


@dataclass
class HandPlan:
    """One hand's keyframed motion around one grasp.

    Attributes:
        side: ``"right"`` or ``"left"``.
        grasp: the solved grasp.
        obj: the grasped object.
        t_attach: from this time (s) the wrist moves rigidly with the object ...
        t_detach: ... until this time (s).
        hold: ``(start, stop)`` times (s) during which the grasp is closed (fingertips on the surface).
        before: wrist keyframes ``[(time, pos (3,), quat (4,)), ...]`` up to ``t_attach``.
        after_offset: ``[(time, offset (3,)), ...]`` wrist keyframes after ``t_detach``, as world offsets from the
            detach pose.
        joints: joint keyframes ``[(time, q (22,)), ...]``.
    """

    side: str
    grasp: Grasp
    obj: ObjectPlan
    t_attach: float
    t_detach: float
    hold: tuple[float, float]
    before: list[tuple[float, torch.Tensor, torch.Tensor]] = field(default_factory=list)
    after_offset: list[tuple[float, torch.Tensor]] = field(default_factory=list)
    joints: list[tuple[float, torch.Tensor]] = field(default_factory=list)


def _relative(obj_pos, obj_quat, pos, quat) -> tuple[torch.Tensor, torch.Tensor]:
    """Pose ``(pos, quat)`` expressed in the frame ``(obj_pos, obj_quat)``."""
    inv = quat_conj(obj_quat)
    return quat_apply(inv, pos - obj_pos), quat_mul(inv, quat)


def _compose(obj_pos, obj_quat, rel_pos, rel_quat) -> tuple[torch.Tensor, torch.Tensor]:
    """World pose of a pose ``(rel_pos, rel_quat)`` given in the frame ``(obj_pos (..., 3), obj_quat (..., 4))``."""
    return obj_pos + quat_apply(obj_quat, rel_pos.expand_as(obj_pos)), quat_mul(obj_quat, rel_quat.expand_as(obj_quat))


def attached_wrist(plan: HandPlan, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Wrist poses ``(pos (T, 3), quat (T, 4))`` at times ``t`` ``(T,)`` of a hand rigidly holding its object."""
    g = plan.grasp
    o_pos, o_quat = plan.obj.at(torch.tensor([plan.t_attach]))
    rel_pos, rel_quat = _relative(o_pos[0], o_quat[0], g.wrist_pos, g.wrist_quat)
    return _compose(*plan.obj.at(t), rel_pos, rel_quat)


def render_hand(plan: HandPlan, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Joint angles ``(T, 22)``, wrist positions ``(T, 3)`` and orientations ``(T, 4)`` of a hand plan at ``t``."""
    g = plan.grasp
    # before: free keyframes ending at the grasp pose
    times = torch.tensor([k[0] for k in plan.before] + [plan.t_attach])
    key_pos = torch.stack([k[1] for k in plan.before] + [g.wrist_pos])
    key_quat = torch.stack([k[2] for k in plan.before] + [g.wrist_quat])
    pos_b, quat_b = interpolate_poses(times, key_pos, key_quat, t)
    # attached: rigid with the object
    pos_a, quat_a = attached_wrist(plan, t)
    # after: offsets from the detach pose, same orientation
    d_pos, d_quat = attached_wrist(plan, torch.tensor([plan.t_detach]))
    times = torch.tensor([plan.t_detach] + [k[0] for k in plan.after_offset])
    offs = torch.stack([torch.zeros(3)] + [k[1] for k in plan.after_offset])
    pos_c = d_pos + interpolate_keyframes(times, offs, t)
    quat_c = d_quat.expand(len(t), 4)
    before, after = (t < plan.t_attach)[:, None], (t > plan.t_detach)[:, None]
    pos = torch.where(before, pos_b, torch.where(after, pos_c, pos_a))
    quat = torch.where(before, quat_b, torch.where(after, quat_c, quat_a))
    jt = torch.tensor([k[0] for k in plan.joints])
    q = interpolate_keyframes(jt, torch.stack([k[1] for k in plan.joints]), t)
    return q, pos, quat


# --------------------------------------------------------------------------------------------- task plans
@dataclass
class SequenceInfo:
    """What a hand-object sequence contains beyond the :class:`Sequence` (for tests and inspection).

    Attributes:
        task: the task name.
        hold: per side, ``(first, last)`` frame (inclusive) during which its grasp is closed.
        contacts: per side, ``(5,)`` bool: the fingertips that touch the object while holding.
        object_of: per side, the name of the object it grasps.
        receiver: the receiving side of a handover, else None.
        grasps: per side, the solved :class:`Grasp`.
    """

    task: str
    hold: dict[str, tuple[int, int]]
    contacts: dict[str, torch.Tensor]
    object_of: dict[str, str]
    receiver: str | None = None
    grasps: dict[str, Grasp] = field(default_factory=dict)


def _u(gen: torch.Generator, lo: float, hi: float) -> float:
    return lo + (hi - lo) * float(torch.rand(1, generator=gen))


def _yaw_quat(yaw: float) -> torch.Tensor:
    return torch.tensor([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def _rv_quat(rv) -> torch.Tensor:
    return matrix_to_quat(rotvec_matrix(torch.as_tensor(rv, dtype=torch.float32)))


def _best_axis(prim: Primitive, quat: torch.Tensor, world_dir: torch.Tensor, normal: torch.Tensor) -> torch.Tensor:
    """Object-frame unit axis perpendicular to ``normal`` closest to ``world_dir``: a face axis for boxes."""
    local = quat_apply(quat_conj(quat), world_dir)
    local = local - (local @ normal) * normal
    if prim.kind == "box":
        axes = torch.cat([torch.eye(3), -torch.eye(3)])
        axes = axes[(axes @ normal).abs() < 0.5]
        return axes[int((axes @ local).argmax())]
    return torch.nn.functional.normalize(local, dim=0)


def _wrap_spec(
    prim: Primitive, quat: torch.Tensor, normal: torch.Tensor, forward: torch.Tensor, latitude: float = 0.0, **kw
) -> GraspSpec:
    """A wrap grasp from the object-frame face ``normal`` with the fingers towards world ``forward``.

    Contacts lie 35 % of the object's extent along ``normal`` (1.2-3.5 cm) below its extreme, on a sphere at
    ``latitude`` (rad) above its equator; two to four fingers oppose the thumb, depending on the width available.
    """
    axis = _best_axis(prim, quat, forward, normal)
    extent = 2 * extent_along(prim, normal)
    if prim.kind == "sphere":
        depth = prim.size[0] * (1 - math.sin(latitude))
    else:
        depth = min(max(0.35 * extent, 0.012), 0.035, extent - 0.012)
    lateral = torch.linalg.cross(normal, axis)
    centre = normal * (extent / 2 - depth)
    width = extent_along(prim, lateral, centre) + extent_along(prim, -lateral, centre)
    fingers = 2 if width < 0.05 else 3 if width < 0.065 else 4
    if prim.kind == "sphere":  # a ball's curvature leaves room for at most three fingers opposite the thumb
        fingers = 2 if width < 0.06 else 3
    return GraspSpec("wrap", normal, axis, depth=depth, fingers=fingers, **kw)


def _press_spec(
    prim: Primitive, quat: torch.Tensor, world_normal: torch.Tensor, forward: torch.Tensor, mode: str = "press"
) -> GraspSpec:
    """A ``press`` (fingertips) or ``flat`` (palm and finger pads) grasp on the side of a large object facing
    ``world_normal``, fingers towards world ``forward``."""
    local = quat_apply(quat_conj(quat), world_normal)
    if prim.kind == "box":
        axes = torch.cat([torch.eye(3), -torch.eye(3)])
        normal = axes[int((axes @ local).argmax())]
    else:
        normal = torch.nn.functional.normalize(local - local[2] * torch.tensor([0.0, 0.0, 1.0]), dim=0)
    return GraspSpec(mode, normal, _best_axis(prim, quat, forward, normal))


def _approach(
    plan: HandPlan,
    gen: torch.Generator,
    t_start: float,
    t_pre: float,
    home: torch.Tensor,
    back: float = 0.06,
    hover: float = 0.08,
) -> None:
    """Wrist keyframes of the approach: rest at ``home`` until ``t_start``, pass a hover point (``hover`` m above
    and ``back`` m further out than the pre-grasp), reach the pre-grasp (``back`` m behind the palm) at ``t_pre``,
    then move in along the palm normal to the grasp (at ``plan.t_attach``)."""
    g = plan.grasp
    pre = g.wrist_pos + back * g.palm_normal
    above = pre + back * g.palm_normal + torch.tensor([0.0, 0.0, hover])
    quat0 = quat_mul(_rv_quat(0.25 * torch.randn(3, generator=gen)), g.wrist_quat)
    t_hover = t_start + 0.65 * (t_pre - t_start)
    plan.before = [
        (0.0, home, quat0),
        (t_start, home, quat0),
        (t_hover, above, g.wrist_quat),
        (t_pre, pre, g.wrist_quat),
    ]


def _retreat(plan: HandPlan, t_end: float, back: float = 0.07) -> None:
    """Wrist keyframes after release: back off along the palm normal and up."""
    o_pos, o_quat = plan.obj.at(torch.tensor([plan.t_attach, plan.t_detach]))
    n = quat_apply(quat_mul(o_quat[1], quat_conj(o_quat[0])), plan.grasp.palm_normal)
    up = torch.tensor([0.0, 0.0, 1.0])
    t_mid = plan.t_detach + 0.6 * (t_end - plan.t_detach)
    plan.after_offset = [(t_mid, back * n + 0.03 * up), (t_end, back * n + 0.06 * up)]


def _joint_keys(plan: HandPlan, gen: torch.Generator, t_pre: float, t_release_end: float, t_end: float) -> None:
    """Joint keyframes: relaxed, opened at the pre-grasp, closed over ``hold``, opened again, relaxed."""
    g = plan.grasp
    relaxed = random_pose(gen, ("relaxed", "flat"), noise=0.05)
    t_closed, t_release = plan.hold
    plan.joints = [
        (0.0, relaxed),
        (t_pre, g.q_open),
        (plan.t_attach, g.q_open),
        (t_closed, g.q),
        (t_release, g.q),
        (t_release_end, g.q_open),
        (t_release_end + 0.3 * (t_end - t_release_end), g.q_open),
        (t_end, relaxed),
    ]


def _carry_keys(
    obj: ObjectPlan,
    t: dict[str, float],
    lift: float,
    place_xy: tuple[float, float],
    yaw: float,
    tilt: torch.Tensor,
) -> None:
    """Object keyframes of a pick-and-place: rest, lift, move while rotated by ``tilt`` (rotation vector), put
    down at ``place_xy`` turned by ``yaw``, rest."""
    p0, q0 = obj.pos[0], obj.quat[0]
    up = torch.tensor([0.0, 0.0, lift])
    q_place = quat_mul(_yaw_quat(yaw), q0)
    q_move = quat_mul(_rv_quat(tilt), quat_mul(_yaw_quat(yaw / 2), q0))
    p_place = torch.tensor([place_xy[0], place_xy[1], float(p0[2])])
    p_move = (p0 + p_place) / 2 + up * 1.15
    obj.add(t["closed"], p0, q0)
    obj.add(t["lift"], p0 + up, q0)
    obj.add(t["move"], p_move, q_move)
    obj.add(t["above"], p_place + up, q_place)
    obj.add(t["place"], p_place, q_place)
    obj.add(t["end"], p_place, q_place)


#: phase times of the pick-and-place tasks, as fractions of the duration
PICK_PLACE = {
    "pre": 0.15,
    "grasp": 0.24,
    "closed": 0.32,
    "lift": 0.44,
    "move": 0.58,
    "above": 0.70,
    "place": 0.79,
    "released": 0.87,
    "end": 1.0,
}


def _pick_place_plan(
    side: str, obj: ObjectPlan, spec: GraspSpec, gen: torch.Generator, times: dict[str, float], home: torch.Tensor
) -> HandPlan:
    """Solve the grasp of ``obj`` (at its first keyframe) and key one hand's pick-and-place around it."""
    grasp = solve_grasp(side, obj.prim, obj.pos[0], obj.quat[0], spec, gen)
    plan = HandPlan(side, grasp, obj, times["grasp"], times["released"], (times["closed"], times["place"]))
    _approach(plan, gen, 0.0, times["pre"], home)
    _retreat(plan, times["end"])
    _joint_keys(plan, gen, times["pre"], times["released"], times["end"])
    return plan


def _home(side: str, gen: torch.Generator) -> torch.Tensor:
    """A random starting wrist position on ``side``'s half of the workspace (m)."""
    sx = 1.0 if side == "right" else -1.0
    return torch.tensor([sx * _u(gen, 0.18, 0.28), _u(gen, -0.16, -0.08), _u(gen, 0.18, 0.26)])


def _times(fractions: dict[str, float], seconds: float, shift: float = 0.0) -> dict[str, float]:
    return {k: min(max(v + shift * (k != "end"), 0.0), 1.0) * seconds for k, v in fractions.items()}


def single_task(
    gen: torch.Generator, seconds: float, side: str, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """One hand picks a graspable object from the table, lifts, moves and rotates it, places it and lets go."""
    prim = sample_primitive(gen, shape)
    sx = 1.0 if side == "right" else -1.0
    start_xy = (sx * _u(gen, 0.05, 0.15), _u(gen, 0.0, 0.10))
    pos, quat = _rest_pose(prim, start_xy, _u(gen, -math.pi, math.pi))
    obj = ObjectPlan("object", prim, [0.0], [pos], [quat])
    spec = _wrap_spec(prim, quat, torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0]))
    times = _times(PICK_PLACE, seconds)
    dxy = (sx * _u(gen, -0.08, 0.08), _u(gen, 0.04, 0.10))
    tilt = torch.nn.functional.normalize(torch.randn(3, generator=gen), dim=0) * _u(gen, 0.3, 0.7)
    _carry_keys(obj, times, _u(gen, 0.10, 0.16), (start_xy[0] + dxy[0], start_xy[1] + dxy[1]), _u(gen, -0.8, 0.8), tilt)
    plan = _pick_place_plan(side, obj, spec, gen, times, _home(side, gen))
    return [plan], [obj], f"single: {side} hand grasps a {shape}, lifts, rotates, places"


def bimanual_lift_task(
    gen: torch.Generator, seconds: float, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """Both hands hold a large object between their flat palms from its sides, lift it, turn it, put it down and
    let go."""
    prim = sample_primitive(gen, shape, large=True)
    pos, quat = _rest_pose(prim, (_u(gen, -0.03, 0.03), _u(gen, 0.05, 0.12)), _u(gen, -0.3, 0.3))
    obj = ObjectPlan("object", prim, [0.0], [pos], [quat])
    times = _times(PICK_PLACE, seconds)
    tilt = torch.tensor([0.0, 1.0, 0.0]) * _u(gen, -0.15, 0.15)
    place = (float(pos[0]) + _u(gen, -0.05, 0.05), float(pos[1]) + _u(gen, -0.03, 0.05))
    _carry_keys(obj, times, _u(gen, 0.10, 0.15), place, _u(gen, -0.5, 0.5), tilt)
    plans = []
    for side, sx in (("right", 1.0), ("left", -1.0)):
        spec = _press_spec(prim, quat, torch.tensor([sx, 0.0, 0.0]), torch.tensor([0.0, 1.0, 0.0]), "flat")
        plans.append(_pick_place_plan(side, obj, spec, gen, times, _home(side, gen)))
    return plans, [obj], f"bimanual_lift: both hands lift a large {shape}, turn it, place it"


def bimanual_two_task(
    gen: torch.Generator, seconds: float, shapes: tuple[str, str]
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """Each hand picks, moves and places its own graspable object (slightly offset in time)."""
    plans, objects = [], []
    for side, sx, shape in (("right", 1.0, shapes[0]), ("left", -1.0, shapes[1])):
        prim = sample_primitive(gen, shape)
        start_xy = (sx * _u(gen, 0.10, 0.18), _u(gen, 0.0, 0.10))
        pos, quat = _rest_pose(prim, start_xy, _u(gen, -math.pi, math.pi))
        obj = ObjectPlan(f"object_{side}", prim, [0.0], [pos], [quat])
        spec = _wrap_spec(prim, quat, torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0]))
        times = _times(PICK_PLACE, seconds, shift=_u(gen, -0.04, 0.04))
        tilt = torch.nn.functional.normalize(torch.randn(3, generator=gen), dim=0) * _u(gen, 0.2, 0.5)
        place = (sx * _u(gen, 0.10, 0.20), start_xy[1] + _u(gen, 0.03, 0.08))
        _carry_keys(obj, times, _u(gen, 0.10, 0.15), place, _u(gen, -0.8, 0.8), tilt)
        plans.append(_pick_place_plan(side, obj, spec, gen, times, _home(side, gen)))
        objects.append(obj)
    return plans, objects, f"bimanual_two: right hand moves a {shapes[0]}, left hand moves a {shapes[1]}"


#: phase times of the handover, as fractions of the duration
HANDOVER = {
    "g_pre": 0.10,
    "g_grasp": 0.17,
    "g_closed": 0.23,
    "lift": 0.31,
    "meet": 0.42,
    "r_start": 0.26,
    "r_pre": 0.45,
    "r_grasp": 0.51,
    "r_closed": 0.57,
    "g_release": 0.58,
    "g_released": 0.64,
    "above": 0.80,
    "place": 0.88,
    "r_released": 0.94,
    "end": 1.0,
}


def handover_task(
    gen: torch.Generator, seconds: float, giver: str, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """The giver picks the object from the table, lifts it and turns it (palm towards its own side) in front of
    the body; the receiver grasps the other end, the giver lets go, the receiver turns it once more (the object
    ends upside down), places it on its own side and lets go."""
    receiver = "left" if giver == "right" else "right"
    sx = 1.0 if giver == "right" else -1.0
    t = _times(HANDOVER, seconds)
    prim = sample_primitive(gen, shape)
    pos0, quat0 = _rest_pose(prim, (sx * _u(gen, 0.12, 0.18), _u(gen, 0.02, 0.08)), _u(gen, -0.4, 0.4))
    obj = ObjectPlan("object", prim, [0.0], [pos0], [quat0])
    up, forward = torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0])
    g_spec = _wrap_spec(prim, quat0, up, forward, latitude=math.radians(25))
    g_grasp = solve_grasp(giver, prim, pos0, quat0, g_spec, gen)
    # the turn: 90 degrees about the giver's finger direction, bringing its palm to its own side
    axis = torch.nn.functional.normalize(quat_apply(quat0, g_spec.axis) * torch.tensor([1.0, 1.0, 0.0]), dim=0)
    sign = 1.0 if float(torch.linalg.cross(axis, up)[0]) * sx > 0 else -1.0
    turn = _rv_quat(axis * sign * math.pi / 2)
    meet = torch.tensor([_u(gen, -0.02, 0.02), _u(gen, 0.02, 0.08), _u(gen, 0.18, 0.24)])
    q_meet = quat_mul(turn, quat0)
    obj.add(t["g_closed"], pos0, quat0)
    obj.add(t["lift"], pos0 + torch.tensor([0.0, 0.0, 0.08]), quat0)
    obj.add(t["meet"], meet, q_meet)
    obj.add(t["g_released"], meet, q_meet)
    # the receiver grasps the former bottom, fingers up, keeping clear of the giver's hand
    g_plan = HandPlan(giver, g_grasp, obj, t["g_grasp"], t["g_released"], (t["g_closed"], t["g_release"]))
    g_pos, g_quat = attached_wrist(g_plan, torch.tensor([t["meet"]]))
    avoid = skeleton_points(mano_keypoints(giver, g_grasp.q[None], g_pos, g_quat))[0]
    r_spec = _wrap_spec(prim, q_meet, -up, up, latitude=math.radians(25), avoid=avoid, table=False)
    r_grasp = solve_grasp(receiver, prim, meet, q_meet, r_spec, gen)
    q_end = quat_mul(turn, q_meet)
    p_end = torch.tensor([-sx * _u(gen, 0.12, 0.20), _u(gen, 0.0, 0.10), 0.0])
    p_end[2] = -float(prim.lowest_z(p_end[None], q_end[None])[0])
    obj.add(t["above"], p_end + torch.tensor([0.0, 0.0, 0.08]), q_end)
    obj.add(t["place"], p_end, q_end)
    obj.add(t["end"], p_end, q_end)
    r_plan = HandPlan(receiver, r_grasp, obj, t["r_grasp"], t["r_released"], (t["r_closed"], t["place"]))
    _approach(g_plan, gen, 0.0, t["g_pre"], _home(giver, gen))
    _retreat(g_plan, t["end"] * 0.8 + t["g_released"] * 0.2)
    _joint_keys(g_plan, gen, t["g_pre"], t["g_released"], t["end"])
    _approach(r_plan, gen, t["r_start"], t["r_pre"], _home(receiver, gen))
    _retreat(r_plan, t["end"])
    _joint_keys(r_plan, gen, t["r_pre"], t["r_released"], t["end"])
    return [g_plan, r_plan], [obj], f"handover: {giver} hand passes a {shape} to the {receiver} hand, which places it"


# --------------------------------------------------------------------------------------------- assembly
def assemble(
    plans: list[HandPlan], objects: list[ObjectPlan], num_frames: int, fps: float, **meta
) -> tuple[Sequence, dict[str, tuple[int, int]]]:
    """Render plans into a :class:`Sequence` (keypoints by FK, velocities, fingertip-surface distances).

    Returns:
        The sequence and, per side, the inclusive frame range of its closed grasp.
    """
    t = torch.arange(num_frames, dtype=torch.float32) / fps
    obj_traj = {o.name: (o.prim, *o.at(t)) for o in objects}
    hands, hold = {}, {}
    for plan in sorted(plans, key=lambda p: SIDES.index(p.side)):
        q, pos, quat = render_hand(plan, t)
        joints = mano_keypoints(plan.side, q, pos, quat)
        hand = make_hand(joints, quat, fps, plan.side, wrist_pos=pos)
        hand.tip_object_dist = tip_object_distance(joints[:, list(TIPS)], list(obj_traj.values()))
        hands[plan.side] = hand
        inside = ((t >= plan.hold[0] - 1e-6) & (t <= plan.hold[1] + 1e-6)).nonzero()[:, 0]
        hold[plan.side] = (int(inside[0]), int(inside[-1]))
    objs = {
        name: make_object(pos, quat, fps, mesh_path=prim.uri, name=name) for name, (prim, pos, quat) in obj_traj.items()
    }
    return make_sequence(hands, objs, fps=fps, **meta), hold


def hand_object_sequence(
    task: str,
    gen: torch.Generator,
    seconds: float = 4.0,
    fps: float = FPS,
    shapes: tuple[str, ...] = SHAPES,
    sides: tuple[str, ...] = ("right",),
    name: str = "hand_object",
) -> tuple[Sequence, SequenceInfo]:
    """One hand-object sequence of ``task`` (see :data:`TASKS`) with objects drawn from ``shapes``.

    ``sides`` picks the hand of ``single`` and the giver of ``handover`` (at random among them); the bimanual
    tasks always use both hands. Phase times are fractions of ``seconds``: 3-6 s give human-like speeds (peak
    wrist speed about 1 m/s at 4 s, twice that at 2 s).

    Returns:
        The sequence (60 fps by default, ``seconds`` long) and its :class:`SequenceInfo`.

    Raises:
        ValueError: unknown task, shape or side.
    """
    _check(task, TASKS, "task")
    for s in shapes:
        _check(s, SHAPES, "object shape")
    for s in sides:
        _check(s, SIDES, "side")

    def pick(options):
        return options[int(torch.randint(len(options), (1,), generator=gen))]

    if task == "single":
        plans, objects, desc = single_task(gen, seconds, pick(sides), pick(shapes))
    elif task == "bimanual_lift":
        plans, objects, desc = bimanual_lift_task(gen, seconds, pick(shapes))
    elif task == "bimanual_two":
        plans, objects, desc = bimanual_two_task(gen, seconds, (pick(shapes), pick(shapes)))
    else:
        plans, objects, desc = handover_task(gen, seconds, pick(sides), pick(shapes))
    T = max(int(round(seconds * fps)) + 1, 2)
    seq, hold = assemble(plans, objects, T, fps, name=name, source="synthetic", description=desc)
    info = SequenceInfo(
        task,
        hold,
        {p.side: p.grasp.contacts for p in plans},
        {p.side: p.obj.name for p in plans},
        receiver=plans[1].side if task == "handover" else None,
        grasps={p.side: p.grasp for p in plans},
    )
    return seq, info


def _check(value: str, options: tuple[str, ...], what: str) -> None:
    if value not in options:
        raise ValueError(f"unknown {what} {value!r}; expected one of {list(options)}")


def sequence_generator(seed: int, index: int) -> torch.Generator:
    """The generator of sequence ``index`` for ``seed`` (independent of how many sequences are made)."""
    return torch.Generator().manual_seed((int(seed) * 1_000_003 + int(index)) % (2**63))


@register_loader("synthetic")
def generate(cfg: SyntheticDataConfig) -> list[Sequence]:
    """The ``synthetic`` loader: ``cfg.num_sequences`` sequences of ``cfg.seconds`` at 60 fps from ``cfg.seed``.

    ``cfg.kind`` ``hand_only`` gives free hand motion of every side in ``cfg.sides``; ``hand_object`` cycles
    through ``cfg.tasks`` with objects drawn from ``cfg.shapes``.

    Raises:
        ValueError: unknown kind, task, shape or side, no sequences or a non-positive duration.
    """
    _check(cfg.kind, KINDS, "synthetic data kind")
    if cfg.num_sequences < 1 or cfg.seconds <= 0:
        raise ValueError(f"need num_sequences >= 1 and seconds > 0, got {cfg.num_sequences} and {cfg.seconds}")
    sides, tasks, shapes = tuple(cfg.sides), tuple(cfg.tasks), tuple(cfg.shapes)
    for values, options, what in ((sides, SIDES, "side"), (tasks, TASKS, "task"), (shapes, SHAPES, "object shape")):
        if not values:
            raise ValueError(f"the synthetic data config lists no {what}")
        for v in values:
            _check(v, options, what)
    out = []
    for i in range(cfg.num_sequences):
        gen = sequence_generator(cfg.seed, i)
        if cfg.kind == "hand_only":
            name = f"synthetic_hand_only_s{cfg.seed}_{i:03d}"
            seq = hand_only_sequence(gen, cfg.seconds, FPS, sides, name)
        else:
            task = tasks[i % len(tasks)]
            name = f"synthetic_{task}_s{cfg.seed}_{i:03d}"
            seq, _ = hand_object_sequence(task, gen, cfg.seconds, FPS, shapes, sides, name)
        seq.source = f"synthetic(seed={cfg.seed}, index={i})"
        out.append(seq)
    return out
