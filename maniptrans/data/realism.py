"""Make a clean sequence look like real capture, written as a ``tracks`` clip (``maniptrans.data.loaders.tracks``).

Real hand-object capture (OakInk-V2, GRAB, ARCTIC, DexYCB) breaks naive pipelines in ways clean synthetic data
does not. :func:`write_capture_clip` applies them to a :class:`~maniptrans.data.schema.Sequence` (e.g. from the
synthetic generator) and writes the clip the way such datasets ship it:

- **rate**: resampled to ``fps`` (30 like ARCTIC/DexYCB, 120 like GRAB);
- **invalid frames**: the first and last frames of the hands lost (NaN, zeros or the wrist at the origin);
- **keypoint offsets**: keypoints are joint centres, not skin: during contact the fingertip keypoints sit
  ``tip_offset`` off the object surface, and a fraction of those frames penetrate it by a few mm;
- **hand size**: the hands scaled about their wrists (MANO mean x ``hand_scale``);
- **units**: keypoints, translations and mesh in ``unit_scale`` (mm by default), the mesh origin off-centre;
- **mesh quality**: a few faces removed, so the mesh is not watertight.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from maniptrans.atomic import temp_path
from maniptrans.config import TIPS
from maniptrans.data.objects import object_mesh
from maniptrans.data.preprocess import resample
from maniptrans.data.schema import Sequence
from maniptrans.geometry import quat_to_matrix

INVALID_KINDS = ("nan", "zeros", "origin")


@dataclass
class CaptureRealism:
    """How messy the written clip is (defaults: an ARCTIC-like 30 fps clip in mm).

    Attributes:
        fps: frame rate of the clip.
        unit_scale: the clip's unit in metres (0.001: mm); the loader's ``data.unit_scale`` undoes it.
        invalid_start: frames at the start where the hands are lost.
        invalid_end: frames at the end where the hands are lost.
        invalid_kind: how a lost hand is written: ``nan``, ``zeros`` or ``origin`` (wrist at the origin).
        hand_scale: hand size relative to the sequence's (about 0.9-1.1 across people).
        tip_offset: ``(min, max)`` m: fingertip keypoints this far off the object surface during contact.
        penetrate_fraction: fraction of contact frames whose fingertip keypoints are inside the object instead.
        penetrate_depth: ``(min, max)`` m of that penetration.
        mesh_origin: ``(3,)`` m: where the mesh file's origin sits relative to the object's centre.
        mesh_holes: faces removed from each mesh.
        seed: random seed of the offsets.
    """

    fps: float = 30.0
    unit_scale: float = 0.001
    invalid_start: int = 3
    invalid_end: int = 4
    invalid_kind: str = "nan"
    hand_scale: float = 1.0
    tip_offset: tuple[float, float] = (0.004, 0.010)
    penetrate_fraction: float = 0.1
    penetrate_depth: tuple[float, float] = (0.001, 0.004)
    mesh_origin: list[float] = field(default_factory=lambda: [0.04, -0.03, 0.02])
    mesh_holes: int = 4
    seed: int = 0


def _offset_tips(
    joints: np.ndarray, tip_dist: np.ndarray, meshes: list, poses: list, r: CaptureRealism, rng: np.random.Generator
) -> np.ndarray:
    """Fingertip keypoints ``(T, 21, 3)`` (m) moved along the surface normal to ``tip_offset`` off the nearest
    object surface (or into it) in the frames where the reference fingertip touches (within 1 cm)."""
    out = joints.copy()
    contact = np.isfinite(tip_dist) & (tip_dist < 0.01)  # (T, 5)
    ts, ks = np.nonzero(contact)
    if len(ts) == 0:
        return out
    tips = joints[ts, np.array(TIPS)[ks]]  # (C, 3)
    best = np.full(len(ts), np.inf)
    surface = np.zeros_like(tips)
    normal = np.zeros_like(tips)
    for mesh, (R, p) in zip(meshes, poses, strict=True):
        local = np.einsum("cji,cj->ci", R[ts], tips - p[ts])  # R^T (x - p)
        closest, dist, tri = trimesh.proximity.closest_point(mesh, local)
        better = dist < best
        best[better] = dist[better]
        n_local = mesh.face_normals[tri]
        surface[better] = (np.einsum("cij,cj->ci", R[ts], closest) + p[ts])[better]
        normal[better] = np.einsum("cij,cj->ci", R[ts], n_local)[better]
    depth = rng.uniform(*r.tip_offset, size=len(ts))
    inside = rng.random(len(ts)) < r.penetrate_fraction
    depth[inside] = -rng.uniform(*r.penetrate_depth, size=int(inside.sum()))
    out[ts, np.array(TIPS)[ks]] = surface + depth[:, None] * normal
    return out


def write_capture_clip(seq: Sequence, out_dir: str | Path, realism: CaptureRealism | None = None) -> Path:
    """Write ``seq`` as a messy ``tracks`` clip ``<out_dir>/<seq.name>.npz`` plus one OBJ mesh per object.

    Args:
        seq: a clean sequence (objects with primitive or file meshes, metres, z up, table at z = 0).
        out_dir: where the clip and its meshes go.
        realism: what to make messy (default :class:`CaptureRealism`).

    Returns:
        The clip's path. Load it with ``data=tracks data.path=<out_dir> data.unit_scale=<unit_scale>``.
    """
    r = realism or CaptureRealism()
    if r.invalid_kind not in INVALID_KINDS:
        raise ValueError(f"invalid_kind must be one of {INVALID_KINDS}, got {r.invalid_kind!r}")
    rng = np.random.default_rng(r.seed)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    seq = resample(seq, r.fps)
    T = seq.num_frames
    unit = 1.0 / r.unit_scale
    c = np.asarray(r.mesh_origin, dtype=np.float64)
    arrays: dict[str, np.ndarray] = {"fps": np.asarray(r.fps)}
    meshes, poses = [], []
    for name in seq.object_names:
        o = seq.objects[name]
        R = quat_to_matrix(o.quat.double()).numpy()
        p = o.pos.double().numpy()
        mesh = object_mesh(o.mesh_path)
        meshes.append(mesh)
        poses.append((R, p))
        shifted = trimesh.Trimesh(np.asarray(mesh.vertices) - c, np.asarray(mesh.faces), process=False)
        if r.mesh_holes:
            keep = np.ones(len(shifted.faces), dtype=bool)
            keep[rng.choice(len(shifted.faces), size=min(r.mesh_holes, len(shifted.faces) - 4), replace=False)] = False
            shifted.update_faces(keep)
        shifted.vertices = np.asarray(shifted.vertices) * unit
        mesh_file = out_dir / f"{seq.name}_{name}.obj"
        tmp = temp_path(mesh_file, keep_suffix=True)
        shifted.export(tmp)
        tmp.replace(mesh_file)
        origin = p + np.einsum("tij,j->ti", R, c)  # world position of the mesh file's origin
        quat = o.quat.double().numpy()
        arrays[f"{name}_pose"] = np.concatenate([quat, origin * unit], -1)
        arrays[f"{name}_mesh"] = np.asarray(mesh_file.name)
        if np.isfinite(o.mass):
            arrays[f"{name}_mass"] = np.asarray(o.mass)
    arrays["objects"] = np.asarray(list(seq.object_names))
    for side in seq.sides:
        h = seq.hands[side]
        j = h.joints.double().numpy()
        j = j[:, :1] + r.hand_scale * (j - j[:, :1])
        if meshes:
            j = _offset_tips(j, h.tip_object_dist.double().numpy(), meshes, poses, r, rng)
        j = j * unit
        lost = np.zeros(T, dtype=bool)
        lost[: r.invalid_start] = True
        if r.invalid_end:
            lost[T - r.invalid_end :] = True
        if r.invalid_kind == "nan":
            j[lost] = np.nan
        elif r.invalid_kind == "zeros":
            j[lost] = 0.0
        else:
            j[lost] = j[lost] - j[lost][:, :1]
        arrays[f"{side}_joints"] = j
    path = out_dir / f"{seq.name}.npz"
    tmp = temp_path(path, keep_suffix=True)
    np.savez(tmp, **arrays)
    tmp.replace(path)
    return path
