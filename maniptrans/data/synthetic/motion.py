"""Motion curves: minimum-jerk keyframe interpolation, wrist frames, and free hand motion (hand-only sequences)."""

from __future__ import annotations

import math

import torch

from maniptrans.data.preprocess import make_hand
from maniptrans.data.schema import HandTrajectory, Sequence, make_sequence
from maniptrans.data.synthetic.common import FPS, SIDES, WORKSPACE, one_thread
from maniptrans.data.synthetic.hand import mano_keypoints, random_pose
from maniptrans.geometry import matrix_to_quat, quat_slerp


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
    with one_thread():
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
