"""Object clearance for the keypoint IK: how deep the robot hand's collision shapes sit inside the objects.

Human keypoints are joint centres, and a robot finger is shaped differently from a human one, so a pose that
fits the keypoints can put a robot finger 1-2 cm inside the object (Shadow's distal boxes reach 6 mm past its
fingertip points). A PD-tracked hand then pushes the object wherever the reference does: before the grasp (the
object is shoved and tilted as the hand approaches) and after the human lets go (the robot still grips it and
drags it off as the hand withdraws). This term lets the IK trade keypoint error for clearance:

    clearance_weight * sum_s relu(depth_s,t - allowed_t)^2   (cm^2)

over the hand's collision shapes, each covered by spheres ``s`` (:func:`hand_spheres`); ``depth`` is how far a
sphere reaches inside an object's convex hull (its radius minus the signed distance of its centre to the hull:
exact inside, a lower bound outside), and ``allowed_t`` ramps from ``clearance_free_depth`` while the object rests
to ``clearance_held_depth`` while it is held off its support (the ramps of
:func:`maniptrans.data.preprocess.held_weight`), so that the grip that lifts it may still press in.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from maniptrans.embodiments import Hand
from maniptrans.geometry import quat_to_matrix

_CM2 = 1.0e4  # m^2 -> cm^2


@dataclass
class HandSpheres:
    """Spheres covering a hand's collision shapes, fixed to its links.

    Attributes:
        links: ``(S,)`` link index of each sphere (into the hand's kinematic tree).
        offsets: ``(S, 3)`` sphere centres in their link's frame (m).
        radii: ``(S,)`` sphere radii (m).
    """

    links: torch.Tensor
    offsets: torch.Tensor
    radii: torch.Tensor


def _grid(extent: np.ndarray, spacing: float) -> np.ndarray:
    """``(K, 3)`` points on a regular grid over ``[-extent, extent]`` per axis, at most ``spacing`` apart."""
    axes = [np.linspace(-e, e, max(1, math.ceil(2 * e / spacing) + 1)) if e > 1e-9 else np.zeros(1) for e in extent]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)


def hand_spheres(hand: Hand) -> HandSpheres:
    """Spheres covering every colliding primitive geom of ``hand`` (spheres, capsules, cylinders, boxes).

    A capsule or cylinder becomes spheres of its radius along its axis, a box spheres of its smallest half-size on
    a grid over the other two axes; neighbours are at most one radius apart. Mesh geoms are skipped (the project's
    hands collide with primitives).
    """
    m = hand.model
    links, offsets, radii = [], [], []
    for g in range(m.ngeom):
        if m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0:
            continue
        body = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, int(m.geom_bodyid[g]))
        link = hand.tree.link_index.get(body)
        if link is None:
            continue
        # a plain int: the enum's own == is False against numpy integers, so `in (enum, ...)` would never match
        size, kind = m.geom_size[g], int(m.geom_type[g])
        if kind == int(mujoco.mjtGeom.mjGEOM_SPHERE):
            r, local = float(size[0]), np.zeros((1, 3))
        elif kind in (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER)):
            r = float(size[0])
            half = float(size[1]) if kind == int(mujoco.mjtGeom.mjGEOM_CAPSULE) else max(float(size[1]) - r, 0.0)
            local = _grid(np.array([0.0, 0.0, half]), r)
        elif kind == int(mujoco.mjtGeom.mjGEOM_BOX):
            r = float(size.min())
            local = _grid(np.asarray(size, dtype=float) - r, r)
        else:
            continue
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, m.geom_quat[g])
        centres = local @ rot.reshape(3, 3).T + m.geom_pos[g]
        links += [link] * len(centres)
        offsets.append(centres)
        radii += [r] * len(centres)
    if not links:
        raise ValueError(f"{hand.urdf_path}: no primitive collision geoms to keep clear of objects")
    return HandSpheres(
        torch.tensor(links), torch.as_tensor(np.concatenate(offsets), dtype=torch.float32), torch.tensor(radii)
    )


def hull_planes(mesh) -> torch.Tensor:
    """``(F, 4)`` the faces of a mesh's convex hull as planes ``(n, d)``: ``n . x - d`` is the signed distance of
    ``x`` to the face's plane (positive outside); coplanar faces are merged."""
    hull = mesh.convex_hull
    n = np.asarray(hull.face_normals, dtype=float)
    d = np.einsum("fi,fi->f", n, np.asarray(hull.vertices)[hull.faces[:, 0]])
    planes = np.unique(np.round(np.concatenate([n, d[:, None]], 1), 6), axis=0)
    return torch.as_tensor(planes, dtype=torch.float32)


@dataclass
class ObjectClearance:
    """The clearance term of one hand against a sequence's objects (see the module docstring).

    Attributes:
        spheres: the hand's spheres.
        planes: per object, ``(F, 4)`` hull planes in the object frame.
        rot: per object, ``(T, 3, 3)`` object rotation per frame.
        pos: per object, ``(T, 3)`` object position per frame (m).
        allowed: per object, ``(T,)`` depth a sphere may reach inside it (m).
        weight: the term's weight, relative to the weighted mean squared keypoint error (cm^2).
    """

    spheres: HandSpheres
    planes: list[torch.Tensor]
    rot: list[torch.Tensor]
    pos: list[torch.Tensor]
    allowed: list[torch.Tensor]
    weight: float

    def to(self, device: torch.device, dtype: torch.dtype) -> ObjectClearance:
        """The same term on ``device`` in ``dtype``."""

        def cast(xs):
            return [x.to(device, dtype) for x in xs]

        s = self.spheres
        spheres = HandSpheres(s.links.to(device), s.offsets.to(device, dtype), s.radii.to(device, dtype))
        return ObjectClearance(
            spheres, cast(self.planes), cast(self.rot), cast(self.pos), cast(self.allowed), self.weight
        )

    def depth(self, centres: torch.Tensor, frames: torch.Tensor) -> torch.Tensor:
        """``(B, S)`` the deepest reach (m) of each sphere inside any object beyond what its frame allows (0 where
        it stays clear).

        Args:
            centres: ``(B, S, 3)`` sphere centres in the world (m).
            frames: ``(B,)`` the frame of each row.
        """
        excess = torch.zeros(centres.shape[:2], dtype=centres.dtype, device=centres.device)
        for planes, rot, pos, allowed in zip(self.planes, self.rot, self.pos, self.allowed, strict=True):
            local = (centres - pos[frames][:, None]) @ rot[frames]  # world -> object frame, (B, S, 3)
            signed = (local @ planes[:, :3].T - planes[:, 3]).amax(-1)  # (B, S) distance to the hull
            reach = self.spheres.radii - signed - allowed[frames][:, None]
            excess = torch.maximum(excess, reach)
        return excess

    def loss(self, centres: torch.Tensor, frames: torch.Tensor) -> torch.Tensor:
        """``(B,)`` the term per row (cm^2, weighted)."""
        return self.weight * _CM2 * self.depth(centres, frames).square().sum(-1)

    def digest(self) -> bytes:
        """Bytes that identify the term (for the retargeting cache key): its weight, the hand's spheres, and the
        objects' hulls, poses and allowed depths."""
        h = hashlib.sha256(repr(self.weight).encode())
        s = self.spheres
        for x in (s.links, s.offsets, s.radii, *self.planes, *self.rot, *self.pos, *self.allowed):
            h.update(np.ascontiguousarray(x.detach().cpu().numpy()).tobytes())
        return h.digest()


def object_clearance(hand: Hand, seq, settings) -> ObjectClearance | None:
    """The clearance term of ``hand`` against ``seq``'s objects, or None when off (``settings.clearance_weight``
    0) or the sequence has no objects.

    Args:
        hand: the robot hand.
        seq: the :class:`~maniptrans.data.schema.Sequence` (its objects' meshes and poses).
        settings: :class:`~maniptrans.retarget.settings.RetargetSettings`.
    """
    if settings.clearance_weight <= 0 or not seq.object_names:
        return None
    from maniptrans.data.objects import object_mesh
    from maniptrans.data.preprocess import held_weight

    planes, rot, pos, allowed = [], [], [], []
    free, held = settings.clearance_free_depth, settings.clearance_held_depth
    for name in seq.object_names:
        obj = seq.objects[name]
        planes.append(hull_planes(object_mesh(obj.mesh_path)))
        rot.append(quat_to_matrix(obj.quat.float()))
        pos.append(obj.pos.float())
        w = held_weight(obj.pos[:, 2].double(), seq.fps, lead=settings.clearance_lead, lag=settings.clearance_lag)
        allowed.append(free + (held - free) * w.float())
    return ObjectClearance(hand_spheres(hand), planes, rot, pos, allowed, float(settings.clearance_weight))
