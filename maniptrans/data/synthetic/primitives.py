"""Primitive objects (box, cylinder, sphere) with analytic signed distances and surface points."""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from maniptrans.data.objects import primitive_uri
from maniptrans.data.synthetic.common import GRASPABLE, LARGE, SHAPES
from maniptrans.geometry import quat_apply, quat_conj, quat_to_matrix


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


def rest_pose(prim: Primitive, xy: tuple[float, float], yaw: float) -> tuple[torch.Tensor, torch.Tensor]:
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
