"""Batched rigid-body math in torch. Quaternions are wxyz (MuJoCo's convention), angles in radians."""

from __future__ import annotations

import math

import torch

_AXES = {"x": 0, "y": 1, "z": 2}


def quat_to_matrix(q: torch.Tensor) -> torch.Tensor:
    """Rotation matrices ``(..., 3, 3)`` from unit quaternions ``(..., 4)`` (wxyz)."""
    q = q / q.norm(dim=-1, keepdim=True)
    w, x, y, z = q.unbind(-1)
    return torch.stack(
        [
            1 - 2 * (y * y + z * z),
            2 * (x * y - w * z),
            2 * (x * z + w * y),
            2 * (x * y + w * z),
            1 - 2 * (x * x + z * z),
            2 * (y * z - w * x),
            2 * (x * z - w * y),
            2 * (y * z + w * x),
            1 - 2 * (x * x + y * y),
        ],
        dim=-1,
    ).reshape(*q.shape[:-1], 3, 3)


def matrix_to_quat(R: torch.Tensor) -> torch.Tensor:
    """Unit quaternions ``(..., 4)`` (wxyz, w >= 0) from rotation matrices ``(..., 3, 3)``."""
    m = R.reshape(*R.shape[:-2], 9)
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m.unbind(-1)
    cand = torch.stack(
        [
            torch.stack([1 + m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01], -1),
            torch.stack([m21 - m12, 1 + m00 - m11 - m22, m01 + m10, m02 + m20], -1),
            torch.stack([m02 - m20, m01 + m10, 1 - m00 + m11 - m22, m12 + m21], -1),
            torch.stack([m10 - m01, m02 + m20, m12 + m21, 1 - m00 - m11 + m22], -1),
        ],
        dim=-2,
    )
    best = torch.stack([m00 + m11 + m22, m00, m11, m22], -1).argmax(-1)
    q = torch.gather(cand, -2, best[..., None, None].expand(*best.shape, 1, 4)).squeeze(-2)
    q = q / q.norm(dim=-1, keepdim=True)
    return torch.where(q[..., :1] < 0, -q, q)


def axis_angle_matrix(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rotation matrices ``(..., 3, 3)`` about unit ``axis`` ``(3,)`` by ``angle`` ``(...)`` (Rodrigues)."""
    c, s = torch.cos(angle)[..., None, None], torch.sin(angle)[..., None, None]
    x, y, z = axis
    zero = torch.zeros((), dtype=axis.dtype, device=axis.device)
    K = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero]).reshape(3, 3)
    eye = torch.eye(3, dtype=axis.dtype, device=axis.device)
    return eye + s * K + (1 - c) * (K @ K)


def axis_rotations_matrix(rotations: list[tuple[str, float]], dtype=torch.float64) -> torch.Tensor:
    """Product ``R_1 @ R_2 @ ...`` of elementary rotations ``[(axis, degrees), ...]`` as ``(3, 3)``."""
    R = torch.eye(3, dtype=dtype)
    for axis, deg in rotations:
        if axis not in _AXES:
            raise ValueError(f"rotation axis must be one of x, y, z; got {axis!r}")
        a = torch.zeros(3, dtype=dtype)
        a[_AXES[axis]] = 1.0
        R = R @ axis_angle_matrix(a, torch.tensor(math.radians(deg), dtype=dtype))
    return R


# the Hamilton product as a bilinear map: (a b)_k = sum_ij a_i b_j H[i, j, k], from
#   w = aw bw - ax bx - ay by - az bz,  x = aw bx + ax bw + ay bz - az by,
#   y = aw by - ax bz + ay bw + az bx,  z = aw bz + ax by - ay bx + az bw
_HAMILTON_TERMS = (
    ((0, 0, 1), (1, 1, -1), (2, 2, -1), (3, 3, -1)),
    ((0, 1, 1), (1, 0, 1), (2, 3, 1), (3, 2, -1)),
    ((0, 2, 1), (1, 3, -1), (2, 0, 1), (3, 1, 1)),
    ((0, 3, 1), (1, 2, 1), (2, 1, -1), (3, 0, 1)),
)


def _hamilton_matrix() -> torch.Tensor:
    H = torch.zeros(4, 4, 4, dtype=torch.float64)
    for k, terms in enumerate(_HAMILTON_TERMS):
        for i, j, sign in terms:
            H[i, j, k] = sign
    return H.reshape(16, 4)


_HAMILTON = _hamilton_matrix()  # (16, 4); .to(x) is free where x has its dtype and device
_CONJ_SIGN = torch.tensor([1.0, -1.0, -1.0, -1.0], dtype=torch.float64)


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product ``a * b`` of quaternions ``(..., 4)`` (wxyz, broadcasting), as one outer product and
    one matrix product (three ops: this runs in every environment step)."""
    outer = (a[..., :, None] * b[..., None, :]).flatten(-2)  # (..., 16): a_i b_j
    return outer @ _HAMILTON.to(outer)


def quat_conj(q: torch.Tensor) -> torch.Tensor:
    """Conjugate (the inverse of a unit quaternion), ``(..., 4)`` wxyz."""
    return q * _CONJ_SIGN.to(q)


def quat_apply(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate vectors ``v`` ``(..., 3)`` by unit quaternions ``q`` ``(..., 4)`` (broadcasting)."""
    w, xyz = q[..., :1], q[..., 1:]
    t = 2.0 * torch.linalg.cross(xyz.expand_as(v), v)
    return v + w * t + torch.linalg.cross(xyz.expand_as(v), t)


def quat_to_rotvec(q: torch.Tensor) -> torch.Tensor:
    """Rotation vectors ``(..., 3)`` (axis * angle, angle in [0, pi]) of unit quaternions ``(..., 4)``."""
    q = torch.where(q[..., :1] < 0, -q, q)
    xyz = q[..., 1:]
    s = xyz.norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(s, q[..., :1])
    scale = torch.where(s > 1e-8, angle / s.clamp_min(1e-12), 2.0 / q[..., :1].clamp_min(1e-12))
    return xyz * scale


def rotvec_to_quat(r: torch.Tensor) -> torch.Tensor:
    """Unit quaternions ``(..., 4)`` wxyz from rotation vectors ``(..., 3)``."""
    angle = r.norm(dim=-1, keepdim=True)
    half = angle / 2.0
    scale = torch.where(angle > 1e-8, torch.sin(half) / angle.clamp_min(1e-12), 0.5 - angle**2 / 48.0)
    return torch.cat([torch.cos(half), r * scale], dim=-1)


def quat_angle(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Geodesic angle (rad) between unit quaternions ``a`` and ``b`` ``(..., 4)``."""
    dot = (a * b).sum(-1).abs().clamp(max=1.0)
    return 2.0 * torch.acos(dot)


def quat_slerp(a: torch.Tensor, b: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """Spherical interpolation between unit quaternions ``a``, ``b`` ``(..., 4)`` at ``t`` ``(...)`` in [0, 1]."""
    b = torch.where(((a * b).sum(-1, keepdim=True)) < 0, -b, b)
    rel = quat_to_rotvec(quat_mul(quat_conj(a), b))
    return quat_mul(a, rotvec_to_quat(rel * t[..., None]))
