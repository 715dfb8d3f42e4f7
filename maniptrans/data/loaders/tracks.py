"""Loader ``tracks``: hand joint tracks plus object poses, without MANO (hand trackers, DexYCB/HO3D exports, ARCTIC
joints, motion capture).

One ``.npz`` file per clip (``datasets/README.md`` documents the keys):

- ``<side>_joints`` ``(T, 21, 3)`` for ``right`` and/or ``left``, in OpenPose or MANO order (``data.order``);
  optionally ``<side>_wrist_rot``: ``(T, 3)`` axis-angle or ``(T, 3, 3)`` matrices, else estimated from the palm.
- per object ``<name>_pose``: ``(T, 7)`` quaternion + translation (``data.quat_order``), ``(T, 6)`` axis-angle +
  translation or ``(T, 4, 4)`` homogeneous matrices, and ``<name>_mesh``: the mesh file, relative to the clip.
  Objects are listed in ``objects`` (default: ``object`` when ``object_pose`` exists). ``<name>_mass`` (kg) is
  optional. A ``<name>_mesh`` that is a two-link URDF (metres unless ``data.mesh_scale`` says otherwise) makes an
  articulated object: its base link is the object, its child link the part, and ``<name>_articulation`` ``(T,)``
  gives the joint value (rad, or m times ``data.unit_scale`` for a slide).
- optionally ``fps``; else ``data.fps``.

Translations and keypoints are multiplied by ``data.unit_scale`` and mesh vertices by ``data.mesh_scale`` (default:
the same) to get metres; ``data.up_axis`` names the dataset's up axis. Invalid frames (NaN or inf, all-zero
keypoints, a wrist at the origin, a zero or non-finite pose) at the start and end of a clip are cropped; inside the
clip, gaps of at most ``data.max_gap`` frames are interpolated with a warning naming them, longer ones are refused.
The table is put at z = 0 from the object's lowest point over the clip (the hands' lowest keypoint without
objects).
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numpy as np
import torch
import trimesh

from maniptrans.atomic import temp_path
from maniptrans.config import TracksDataConfig
from maniptrans.data.articulated import joint_json, parse_joint, read_urdf
from maniptrans.data.loaders.files import select_files
from maniptrans.data.loaders.keypoints import ORDERS
from maniptrans.data.mano_model import RawHand, RawObject, build_sequence, lowest_point, rotate_world, up_rotation
from maniptrans.data.objects import cache_dir
from maniptrans.data.plausibility import hand_length_problem
from maniptrans.data.preprocess import wrist_frame_from_keypoints
from maniptrans.data.schema import Sequence
from maniptrans.geometry import quat_to_matrix

log = logging.getLogger(__name__)

SIDES = ("right", "left")
QUAT_ORDERS = ("wxyz", "xyzw")


class TrackError(ValueError):
    """A clip that cannot be used; the message names the file and the key."""


def _array(z: dict, key: str, path: Path) -> np.ndarray:
    try:
        return np.asarray(z[key], dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TrackError(f"{path}: key '{key}' is not a numeric array ({e})") from None


def _rotvec_to_matrix(r: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(r).as_matrix()


def _quat_to_matrix(q: np.ndarray, order: str) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    xyzw = q[:, [1, 2, 3, 0]] if order == "wxyz" else q
    return Rotation.from_quat(xyzw).as_matrix()


def _pose_valid(pose: np.ndarray) -> np.ndarray:
    """``(T,)`` finite and not all zero (a missing frame exported as zeros)."""
    flat = pose.reshape(pose.shape[0], -1)
    return np.isfinite(flat).all(-1) & (np.abs(flat).sum(-1) > 0)


def _hand_valid(joints: np.ndarray) -> np.ndarray:
    """``(T,)`` finite, not all zero, wrist not at the origin (a lost hand in many trackers)."""
    finite = np.isfinite(joints).all((-1, -2))
    wrist = np.where(np.isfinite(joints[:, 0]), joints[:, 0], 0.0)
    return finite & (np.abs(np.nan_to_num(joints)).sum((-1, -2)) > 0) & (np.linalg.norm(wrist, axis=-1) > 1e-9)


def _runs(bad: np.ndarray) -> list[tuple[int, int]]:
    """``[(first, last), ...]`` of the runs of True in ``bad``."""
    out, start = [], None
    for i, b in enumerate(bad):
        if b and start is None:
            start = i
        elif not b and start is not None:
            out.append((start, i - 1))
            start = None
    if start is not None:
        out.append((start, len(bad) - 1))
    return out


def _fill_gaps(x: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """``x`` ``(T, ...)`` with invalid frames linearly interpolated from the valid ones (along the frame axis)."""
    t = np.arange(len(x))
    flat = x.reshape(len(x), -1).copy()
    for c in range(flat.shape[1]):
        flat[~valid, c] = np.interp(t[~valid], t[valid], flat[valid, c])
    return flat.reshape(x.shape)


def _matrix_from_pose(pose: np.ndarray, key: str, path: Path, quat_order: str) -> tuple[np.ndarray, np.ndarray]:
    """``(rot (T, 3, 3), translation (T, 3))`` of an object pose array of one of the accepted layouts."""
    if pose.ndim == 3 and pose.shape[1:] == (4, 4):
        return pose[:, :3, :3], pose[:, :3, 3]
    if pose.ndim == 2 and pose.shape[1] == 7:
        q = pose[:, :4]
        norm = np.linalg.norm(q, axis=-1)
        if np.abs(norm - 1.0).max() > 1e-2:
            bad = np.nonzero(np.abs(norm - 1.0) > 1e-2)[0]
            raise TrackError(
                f"{path}: key '{key}': quaternions (columns 0-3, {quat_order}) are not unit length in {len(bad)} "
                f"frames (first {bad[:5].tolist()}, norm {norm[bad[0]]:.3g}); expected (T, 7) quaternion + "
                "translation"
            )
        return _quat_to_matrix(q / norm[:, None], quat_order), pose[:, 4:]
    if pose.ndim == 2 and pose.shape[1] == 6:
        return _rotvec_to_matrix(pose[:, :3]), pose[:, 3:]
    raise TrackError(
        f"{path}: key '{key}' has shape {pose.shape}; expected (T, 7) quaternion + translation, (T, 6) axis-angle + "
        "translation or (T, 4, 4) matrices"
    )


def metre_mesh(mesh_file: Path, scale: float) -> Path:
    """``mesh_file`` with its vertices multiplied by ``scale`` (e.g. mm -> m), cached; the file itself when 1.

    Raises:
        TrackError: the file is missing or holds no triangles.
    """
    if not mesh_file.is_file():
        raise TrackError(f"{mesh_file}: object mesh not found")
    if scale == 1.0:
        return mesh_file
    stat = mesh_file.stat()
    key = hashlib.sha1(f"{mesh_file.resolve()}|{stat.st_mtime_ns}|{stat.st_size}|{scale!r}".encode()).hexdigest()[:16]
    out = cache_dir() / "track_meshes" / key / f"{mesh_file.stem}.obj"
    if out.is_file():
        return out
    try:
        mesh = trimesh.load(mesh_file, process=False, force="mesh")
    except Exception as e:
        raise TrackError(f"{mesh_file}: cannot be read as a mesh: {e}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise TrackError(f"{mesh_file}: is not a triangle mesh (no faces)")
    mesh.vertices = np.asarray(mesh.vertices) * scale
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(out, keep_suffix=True)
    mesh.export(tmp)
    tmp.replace(out)
    return out


def urdf_meshes(urdf: Path, scale: float) -> tuple[Path, Path, str]:
    """A two-link URDF's base and part meshes written as ``.obj`` (vertices times ``scale``; the part in the base
    frame at joint value 0), cached, and its joint (:func:`maniptrans.data.articulated.joint_json`; a slide's
    anchor and limits scaled too)."""
    if not urdf.is_file():
        raise TrackError(f"{urdf}: object URDF not found")
    try:
        u = read_urdf(urdf)
    except ValueError as e:
        raise TrackError(str(e)) from None
    stat = urdf.stat()
    key = hashlib.sha1(f"{urdf.resolve()}|{stat.st_mtime_ns}|{stat.st_size}|{scale!r}".encode()).hexdigest()[:16]
    out = cache_dir() / "track_meshes" / key
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for label, mesh in (("base", u.base_mesh), ("part", u.part_mesh)):
        target = out / f"{urdf.stem}_{label}.obj"
        if not target.is_file():
            mesh = mesh.copy()
            mesh.vertices = np.asarray(mesh.vertices) * scale
            tmp = temp_path(target, keep_suffix=True)
            mesh.export(tmp)
            tmp.replace(target)
        paths.append(target)
    rng = u.range if u.kind == "hinge" else (u.range[0] * scale, u.range[1] * scale)
    return paths[0], paths[1], joint_json(u.kind, u.axis, u.anchor * scale, rng)


def _check_hand_size(joints: np.ndarray, valid: np.ndarray, path: Path, key: str, unit_scale: float) -> None:
    problem = hand_length_problem(joints[valid], "data.unit_scale", unit_scale)
    if problem:
        raise TrackError(f"{path}: key '{key}': {problem}")


def load_track_file(path: str | Path, cfg: TracksDataConfig) -> Sequence:
    """One clip of the ``tracks`` format as a :class:`Sequence` (native rate, table at z = 0, end frames cropped).

    Raises:
        TrackError: unreadable file, missing key, wrong shape, unusable units, NaNs or long invalid gaps; the message
            names the file and the key.
    """
    path = Path(path)
    if cfg.order not in ORDERS:
        raise TrackError(f"{path}: unknown keypoint order {cfg.order!r} (data.order); expected {sorted(ORDERS)}")
    if cfg.quat_order not in QUAT_ORDERS:
        raise TrackError(f"{path}: data.quat_order must be one of {QUAT_ORDERS}, got {cfg.quat_order!r}")
    try:
        with np.load(path, allow_pickle=False) as f:
            z = {k: f[k] for k in f.files}
    except (OSError, ValueError, EOFError) as e:
        raise TrackError(f"{path}: cannot be read as a tracks .npz file: {e}") from None
    sides = [s for s in SIDES if f"{s}_joints" in z]
    if not sides:
        raise TrackError(f"{path}: no hand: expected a key 'right_joints' and/or 'left_joints' (keys: {sorted(z)})")
    fps = float(z["fps"]) if "fps" in z else float(cfg.fps)
    if not np.isfinite(fps) or fps <= 0:
        raise TrackError(f"{path}: key 'fps' is {fps}; expected a positive frame rate")
    order = ORDERS[cfg.order]
    joints, valid, T = {}, {}, None
    for side in sides:
        key = f"{side}_joints"
        j = _array(z, key, path)
        if j.ndim != 3 or j.shape[1:] != (21, 3):
            raise TrackError(f"{path}: key '{key}' has shape {j.shape}; expected (T, 21, 3)")
        T = j.shape[0] if T is None else T
        if j.shape[0] != T:
            raise TrackError(f"{path}: key '{key}' has {j.shape[0]} frames, the other arrays {T}")
        joints[side] = (j if order is None else j[:, order]) * cfg.unit_scale
        valid[side] = _hand_valid(j)
    names = [str(n) for n in z["objects"]] if "objects" in z else (["object"] if "object_pose" in z else [])
    poses, obj_valid = {}, {}
    for name in names:
        key = f"{name}_pose"
        if key not in z:
            raise TrackError(f"{path}: object '{name}' has no key '{key}'")
        pose = _array(z, key, path)
        if pose.shape[0] != T:
            raise TrackError(f"{path}: key '{key}' has {pose.shape[0]} frames, the hands {T}")
        poses[name], obj_valid[name] = pose, _pose_valid(pose)
    every = np.stack([*valid.values(), *obj_valid.values()]).all(0)
    if not every.any():
        raise TrackError(f"{path}: no frame where every hand and object is valid")
    first, last = int(np.argmax(every)), int(T - 1 - np.argmax(every[::-1]))
    if first or last < T - 1:
        log.warning("%s: cropped invalid end frames: kept %d-%d of %d", path, first, last, T)
    keep = slice(first, last + 1)
    inner_bad = ~every[keep]
    if inner_bad.any():
        runs = [(a + first, b + first) for a, b in _runs(inner_bad)]
        longest = max(b - a + 1 for a, b in runs)
        where = ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in runs[:8])
        if longest > cfg.max_gap:
            raise TrackError(
                f"{path}: invalid frames inside the clip ({where}); the longest gap is {longest} frames, more than "
                f"data.max_gap={cfg.max_gap}: crop the clip (data.preprocess.start_frame/max_frames) or raise max_gap"
            )
        log.warning("%s: interpolated invalid frames inside the clip: %s", path, where)

    hands = []
    for side in sides:
        j = joints[side][keep]
        v = valid[side][keep]
        _check_hand_size(j, v, path, f"{side}_joints", cfg.unit_scale)
        if not v.all():
            j = _fill_gaps(np.nan_to_num(j), v)
        rot_key = f"{side}_wrist_rot"
        if rot_key in z:
            r = _array(z, rot_key, path)
            if r.shape[0] != T:
                raise TrackError(f"{path}: key '{rot_key}' has {r.shape[0]} frames, the hands {T}")
            r = r[keep]
            if r.shape[1:] == (3,):
                r = _rotvec_to_matrix(np.nan_to_num(r))
            elif r.shape[1:] != (3, 3):
                raise TrackError(f"{path}: key '{rot_key}' has shape {r.shape}; expected (T, 3) or (T, 3, 3)")
            rot = r if v.all() else None
        else:
            rot = None
        if rot is None:  # estimated from the palm (after gap filling)
            rot = quat_to_matrix(wrist_frame_from_keypoints(torch.as_tensor(j, dtype=torch.float64), side)).numpy()
        hands.append(RawHand(side, j, rot))

    objects, meshes = [], []
    for name in names:
        pose, v = poses[name][keep].copy(), obj_valid[name][keep]
        pose[~v] = pose[_nearest_valid(v)[~v]]  # rotations from the nearest valid frame, translations interpolated
        rot, pos = _matrix_from_pose(pose, f"{name}_pose", path, cfg.quat_order)
        if not v.all():
            pos = _fill_gaps(pos, v)
        mesh_key = f"{name}_mesh"
        if mesh_key not in z:
            raise TrackError(f"{path}: object '{name}' has no key '{mesh_key}' (its mesh file, relative to the clip)")
        mesh_file = Path(str(z[mesh_key]))
        mesh_file = mesh_file if mesh_file.is_absolute() else path.parent / mesh_file
        mesh_scale = cfg.unit_scale if cfg.mesh_scale is None else cfg.mesh_scale
        if mesh_file.suffix.lower() == ".urdf":  # an articulated object: a base and a part on one joint
            art_key = f"{name}_articulation"
            if art_key not in z:
                raise TrackError(f"{path}: object '{name}' is a URDF; key '{art_key}' (T,) must give its joint value")
            angle = _array(z, art_key, path).astype(np.float64)
            if angle.shape != (poses[name].shape[0],):
                raise TrackError(f"{path}: key '{art_key}' has shape {angle.shape}, expected ({poses[name].shape[0]},)")
            angle = _fill_gaps(angle[keep][:, None], np.isfinite(angle[keep]))[:, 0]
            base, part, joint = urdf_meshes(mesh_file, 1.0 if cfg.mesh_scale is None else cfg.mesh_scale)  # URDF: m
            if parse_joint(joint)["type"] == "slide":
                angle = angle * cfg.unit_scale
            objects.append(RawObject(name, pos * cfg.unit_scale, rot, str(base), angle, str(part), joint))
            meshes.append(np.asarray(trimesh.load(base, process=False, force="mesh").vertices))
            continue
        mesh_path = metre_mesh(mesh_file, mesh_scale)
        vertices = np.asarray(trimesh.load(mesh_path, process=False, force="mesh").vertices)
        extent = float(np.ptp(vertices, axis=0).max())
        if not 0.005 <= extent <= 2.0:
            raise TrackError(
                f"{path}: key '{mesh_key}': the mesh {mesh_file.name} is {extent:.4g} m across after data.mesh_scale="
                f"{mesh_scale}; expected an object 0.005-2 m across"
            )
        objects.append(RawObject(name, pos * cfg.unit_scale, rot, str(mesh_path)))
        meshes.append(vertices)

    rotate_world(up_rotation(cfg.up_axis), hands, objects)
    if objects:
        table_z = min(lowest_point(v, o.rot, o.pos) for v, o in zip(meshes, objects, strict=True))
    else:
        table_z = min(float(h.joints[..., 2].min()) for h in hands) - 0.01
    seq = build_sequence(
        hands, objects, fps, table_z, name=path.stem, source=f"tracks:{path}", description=f"tracks clip {path.name}"
    )
    for name in names:
        if f"{name}_mass" in z:
            seq.objects[name].mass = float(z[f"{name}_mass"])
    return seq


def _nearest_valid(valid: np.ndarray) -> np.ndarray:
    """``(T,)`` index of the nearest valid frame of each frame."""
    idx = np.nonzero(valid)[0]
    return idx[np.abs(np.arange(len(valid))[:, None] - idx[None]).argmin(1)]


def load_tracks(cfg: TracksDataConfig) -> list[Sequence]:
    """Load every ``.npz`` clip under ``cfg.path`` (filtered by ``cfg.sequences``)."""
    files = select_files(cfg.path, cfg.sequences, ("*.npz",), "data.path")
    return [load_track_file(f, cfg) for f in files]
