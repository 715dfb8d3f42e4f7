"""OakInk-V2 loader (oakink.net/v2, official layout), native 120 Hz mocap, both hands and up to two objects.

Layout: ``anno_preview/<seq>.pkl`` (``<seq>`` = ``scene_0x__A00y++seq__<hash>__<date>``), a dict with
``mocap_frame_id_list``, ``obj_list``, ``obj_transf[obj][fid]`` (4, 4) object-to-world, ``raw_mano[fid]`` =
``{rh__pose_coeffs (1, 16, 4) wxyz quaternions incl. the global rotation, rh__tsl (1, 3), rh__betas (1, 10), lh__*}``
and ``raw_smplx[fid]`` (``world_rot (1, 4)`` wxyz, ...); object meshes in ``object_preview/align_ds/<obj>/`` (one
``.obj``/``.ply``, metres); task texts in ``program/task_target.json``.

Conventions applied here (those of the official toolkit's ``ManoLayer(rot_mode="quat", center_idx=0,
use_pca=False, flat_hand_mean=True)`` plus ``tsl``):

- Hands: the quaternions are converted to axis-angle (joint 0 = global rotation, 1..15 the fingers), MANO with
  ``flat_hand_mean=True`` and no PCA; the posed hand is centred on joint 0 and moved to ``tsl``, so the wrist
  keypoint equals ``tsl``. Wrist orientation = the joint-0 quaternion.
- Objects: ``obj_transf`` gives position and rotation. A ``Sequence`` holds at most two objects: the two that move
  most (path length + 0.05 m per radian turned) are kept, the others are logged and dropped.
- World: OakInk-V2 is y-up (the official code maps it to z-up with ``Rz(-90 deg) Rx(90 deg)``, used here too);
  the up axis is confirmed from the SMPL-X body's ``world_rot`` (its +y is up) when ``raw_smplx`` is there.
- Table at z = 0: OakInk-V2 has no table model; the lowest point of any object with a mesh over the sequence
  (the objects rest on the table at some time) is moved to z = 0.
- ``data.use_smplx=true`` (ManipTrans' SMPL-X hand route) is not implemented and raises ``NotImplementedError``.
"""

from __future__ import annotations

import json
import logging
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import torch

from maniptrans.data.loaders.files import find_sequence_files
from maniptrans.data.mano_model import (
    ManoModel,
    RawHand,
    RawObject,
    as_array,
    build_sequence,
    config_value,
    get_key,
    lowest_point,
    quat_pose_to_axis_angle,
    rotate_world,
    up_axis_from_body,
    up_rotation,
)
from maniptrans.data.objects import load_mesh
from maniptrans.data.schema import Sequence
from maniptrans.geometry import quat_to_matrix

log = logging.getLogger(__name__)

FPS = 120.0
DEFAULT_UP = "y"
MAX_OBJECTS = 2
TURN_WEIGHT = 0.05  # metres of "motion" per radian turned, when ranking objects
PREFIXES = {"right": "rh", "left": "lh"}


def _np(value: Any) -> np.ndarray:
    if isinstance(value, torch.Tensor):
        return value.detach().cpu().numpy()
    return np.asarray(value)


def stack_frames(table: Any, fids: list, key: str | None, file: Path, where: str, shape: tuple[int, ...]) -> np.ndarray:
    """Stack ``table[fid][key]`` (or ``table[fid]``) over frames into a validated ``(T, *shape)`` array.

    Per-frame values may carry leading singleton dimensions (``(1, 16, 4)`` -> ``(16, 4)``).

    Raises:
        ValueError: a missing frame or key, a wrong size or NaNs (naming the file and key).
    """
    size = int(np.prod(shape))
    rows = []
    for fid in fids:
        try:
            frame = table[fid]
        except (KeyError, IndexError, TypeError):
            raise ValueError(f"{file}: missing key '{where}[{fid}]'") from None
        if key is not None:
            if key not in frame:
                raise ValueError(f"{file}: missing key '{where}[{fid}].{key}'")
            frame = frame[key]
        v = _np(frame)
        if v.size != size:
            label = f"{where}[{fid}]" + (f".{key}" if key else "")
            raise ValueError(f"{file}: key '{label}' has shape {v.shape}, expected {shape}")
        rows.append(v.reshape(shape))
    label = f"{where}[*]" + (f".{key}" if key else "")
    return as_array(np.stack(rows) if rows else np.zeros((0, *shape)), file, label, (len(fids), *shape))


def find_oakink2_files(path: str | Path, patterns: list[str] | None = None) -> list[Path]:
    """Annotation files: ``path`` itself (a ``.pkl``), ``path/anno_preview/*.pkl`` or ``path/*.pkl``, sorted.

    Raises:
        FileNotFoundError: ``path`` does not exist or holds no (matching) sequence.
    """

    def list_folder(root: Path) -> list[Path]:
        folder = root / "anno_preview" if (root / "anno_preview").is_dir() else root
        return sorted(folder.glob("*.pkl"))

    return find_sequence_files(
        path, patterns, "OakInk-V2", "anno_preview/<seq>.pkl", list_folder, lambda f: [f.stem, _key(f)]
    )


def _key(pkl: Path) -> str:
    """The sequence key with ``/`` (file names use ``++``)."""
    return pkl.stem.replace("++", "/")


def find_oakink2_mesh(obj_id: str, folders: list[Path]) -> Path | None:
    """The single ``.obj``/``.ply`` in ``<folder>/<obj_id>/`` of the first folder that has one."""
    for folder in folders:
        d = folder / obj_id
        if d.is_dir():
            cands = sorted(p for p in d.iterdir() if p.suffix.lower() in (".obj", ".ply"))
            if len(cands) > 1:
                log.warning("%s: several meshes, using %s", d, cands[0].name)
            if cands:
                return cands[0]
    return None


def _motion_score(pos: np.ndarray, rot: np.ndarray) -> float:
    step = np.linalg.norm(np.diff(pos, axis=0), axis=-1).sum()
    rel = np.einsum("tji,tjk->tik", rot[:-1], rot[1:])  # R_t^T R_{t+1}
    cos = np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    return float(step + TURN_WEIGHT * np.arccos(cos).sum())


def load_oakink2_sequence(
    pkl: str | Path,
    mano_model_dir: str | Path | None = None,
    object_mesh_dir: str | Path | None = None,
    root: str | Path | None = None,
    up_axis: str | None = None,
    max_objects: int = MAX_OBJECTS,
    _models: dict | None = None,
) -> Sequence:
    """Load one OakInk-V2 annotation file (MANO route).

    Args:
        pkl: ``anno_preview/<seq>.pkl``.
        mano_model_dir: folder with ``MANO_RIGHT``/``MANO_LEFT``.
        object_mesh_dir: folder of ``<obj_id>/<mesh>`` (default ``<root>/object_preview/align_ds``).
        root: the OakInk-V2 root (default: the folder above ``anno_preview``).
        up_axis: the dataset's up axis; ``None``: from ``raw_smplx`` when present, else y.
        max_objects: objects kept (the ones that move most).
        _models: cache of MANO layers shared between sequences.

    Returns:
        The sequence at 120 Hz with hands ``right``/``left`` (those in ``raw_mano``) and up to two objects.

    Raises:
        ValueError: a missing key, a wrong shape or NaNs (naming the file and key).
        FileNotFoundError: a kept object's mesh or the MANO model is missing.
    """
    pkl = Path(pkl)
    models = {} if _models is None else _models
    root = Path(root) if root else (pkl.parent.parent if pkl.parent.name == "anno_preview" else pkl.parent)
    try:
        with open(pkl, "rb") as f:
            anno = pickle.load(f)
    except (OSError, pickle.UnpicklingError, EOFError) as e:
        raise ValueError(f"{pkl}: cannot be read as an OakInk-V2 annotation: {e}") from None
    if not isinstance(anno, dict):
        raise ValueError(f"{pkl}: an OakInk-V2 annotation is a dict, got {type(anno).__name__}")
    fids = list(get_key(anno, "mocap_frame_id_list", pkl))
    if not fids:
        raise ValueError(f"{pkl}: key 'mocap_frame_id_list' is empty")
    T = len(fids)

    raw_mano = get_key(anno, "raw_mano", pkl)
    first = raw_mano.get(fids[0], {}) if isinstance(raw_mano, dict) else {}
    hands: list[RawHand] = []
    for side, p in PREFIXES.items():
        if f"{p}__pose_coeffs" not in first:
            continue
        q = stack_frames(raw_mano, fids, f"{p}__pose_coeffs", pkl, "raw_mano", (16, 4))
        tsl = stack_frames(raw_mano, fids, f"{p}__tsl", pkl, "raw_mano", (3,))
        betas = stack_frames(raw_mano, fids, f"{p}__betas", pkl, "raw_mano", (10,))
        if (np.linalg.norm(q, axis=-1) < 1e-8).any():
            raise ValueError(f"{pkl}: key 'raw_mano[*].{p}__pose_coeffs' holds zero quaternions")
        aa = quat_pose_to_axis_angle(torch.from_numpy(q))  # (T, 16, 3)
        if side not in models:
            models[side] = ManoModel(side, mano_model_dir, use_pca=False, flat_hand_mean=True)
        out = models[side](
            aa[:, 0], aa[:, 1:].reshape(T, 45), torch.from_numpy(betas), torch.from_numpy(tsl), center_wrist=True
        )
        rot = quat_to_matrix(torch.from_numpy(q[:, 0])).numpy()
        hands.append(RawHand(side, out.joints.numpy(), rot))
    if not hands:
        raise ValueError(f"{pkl}: missing key 'raw_mano[{fids[0]}].rh__pose_coeffs' (no hand in the file)")

    obj_list = [str(o) for o in get_key(anno, "obj_list", pkl)]
    obj_transf = get_key(anno, "obj_transf", pkl)
    folders = [Path(object_mesh_dir).expanduser()] if object_mesh_dir else []
    folders += [root / "object_preview" / "align_ds", pkl.parent.parent / "object_preview" / "align_ds"]
    tracks = []
    for obj in obj_list:
        if obj not in obj_transf:
            raise ValueError(f"{pkl}: missing key 'obj_transf.{obj}'")
        M = stack_frames(obj_transf[obj], fids, None, pkl, f"obj_transf.{obj}", (4, 4))
        tracks.append(RawObject(obj, M[:, :3, 3].copy(), M[:, :3, :3].copy(), ""))
    ranked = sorted(tracks, key=lambda o: -_motion_score(o.pos, o.rot))
    kept, dropped = ranked[:max_objects], ranked[max_objects:]
    if dropped:
        log.info("%s: keeping objects %s, dropping %s", pkl.name, [o.name for o in kept], [o.name for o in dropped])
    kept_ids = {id(o) for o in kept}
    for o in tracks:
        mesh = find_oakink2_mesh(o.name, folders)
        o.mesh_path = "" if mesh is None else str(mesh)
        if mesh is None and id(o) in kept_ids:
            raise FileNotFoundError(
                f"{pkl}: mesh of object '{o.name}' not found in {', '.join(str(f / o.name) for f in folders)} "
                "(set data.object_mesh_dir to object_preview/align_ds)"
            )

    if up_axis is None:
        up_axis = DEFAULT_UP
        raw_smplx = anno.get("raw_smplx")
        if isinstance(raw_smplx, dict) and all(fid in raw_smplx for fid in fids[:1]):
            if "world_rot" in raw_smplx[fids[0]]:
                wr = stack_frames(raw_smplx, fids, "world_rot", pkl, "raw_smplx", (4,))
                wr = wr / np.linalg.norm(wr, axis=-1, keepdims=True).clip(1e-12)
                up_axis = up_axis_from_body(quat_to_matrix(torch.from_numpy(wr)).numpy()) or DEFAULT_UP
    rotate_world(up_rotation(up_axis), hands, tracks)
    with_mesh = [o for o in tracks if o.mesh_path]
    if with_mesh:
        table_z = min(lowest_point(np.asarray(load_mesh(o.mesh_path).vertices), o.rot, o.pos) for o in with_mesh)
    else:
        log.warning("%s: no object mesh; the lowest hand keypoint defines the table", pkl)
        table_z = float(min(h.joints[..., 2].min() for h in hands))

    description = ""
    task_file = root / "program" / "task_target.json"
    if task_file.is_file():
        try:
            description = str(json.loads(task_file.read_text()).get(_key(pkl), ""))
        except (ValueError, AttributeError):
            log.warning("%s: unreadable, no task description", task_file)
    return build_sequence(hands, kept, FPS, table_z, name=pkl.stem, source=f"oakink2:{pkl}", description=description)


def load_oakink2(cfg) -> list[Sequence]:
    """Load OakInk-V2 sequences (``OakInk2DataConfig``: ``path``, ``sequences``, ``mano_model_dir``, ...).

    Returns:
        One :class:`Sequence` per selected annotation file, at 120 Hz (no preprocessing).

    Raises:
        NotImplementedError: ``use_smplx=True`` (the SMPL-X route is not implemented).
    """
    if config_value(cfg, "use_smplx", False):
        raise NotImplementedError(
            "OakInk-V2 SMPL-X hands (data.use_smplx=true, ManipTrans' route through SMPL-X joints 40-54 and "
            "joint 21) are not implemented; use the MANO fits with data.use_smplx=false"
        )
    path = config_value(cfg, "path")
    if not path:
        raise ValueError("data.path must point at the OakInk-V2 root (holding anno_preview/) or an annotation .pkl")
    root = Path(path).expanduser()
    models: dict = {}
    return [
        load_oakink2_sequence(
            f,
            mano_model_dir=config_value(cfg, "mano_model_dir"),
            object_mesh_dir=config_value(cfg, "object_mesh_dir"),
            root=root if (root / "anno_preview").is_dir() else None,
            up_axis=config_value(cfg, "up_axis"),
            _models=models,
        )
        for f in find_oakink2_files(root, config_value(cfg, "sequences"))
    ]
