"""The ``.npz`` sequence format (documented in ``datasets/README.md``): save and load, exactly round-tripping."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import numpy as np
import torch

from maniptrans.atomic import temp_path
from maniptrans.data.articulated import parse_joint
from maniptrans.data.objects import PRIMITIVE_PREFIX
from maniptrans.data.schema import NUM_KEYPOINTS, HandTrajectory, ObjectTrajectory, Sequence, make_sequence

FORMAT = "maniptrans-sequence"
#: 2 adds articulated objects (``objects.<name>.part_mesh_path`` and ``.joint``); version 1 files read unchanged
VERSION = 2
HAND_FIELDS = {
    "wrist_pos": (3,),
    "wrist_quat": (4,),
    "wrist_lin_vel": (3,),
    "wrist_ang_vel": (3,),
    "joints": (NUM_KEYPOINTS, 3),
    "joints_vel": (NUM_KEYPOINTS, 3),
    "tip_object_dist": (5,),
}
OBJECT_FIELDS = {"pos": (3,), "quat": (4,), "lin_vel": (3,), "ang_vel": (3,)}
OPTIONAL_OBJECT_FIELDS = {"articulation": (), "articulation_vel": ()}


class SequenceFormatError(ValueError):
    """A sequence file is unreadable or malformed; the message names the file and the key."""


def save_sequence(seq: Sequence, path: str | Path) -> Path:
    """Write ``seq`` to ``path`` (``.npz``), atomically (temporary name, then rename).

    Returns:
        The written path.
    """
    path = Path(path)
    arrays: dict[str, np.ndarray] = {
        "format": np.array(FORMAT),
        "format_version": np.array(VERSION),
        "name": np.array(seq.name),
        "fps": np.array(float(seq.fps)),
        "source": np.array(seq.source),
        "description": np.array(seq.description),
        "hands": np.array(seq.sides, dtype=str),
        "objects": np.array(seq.object_names, dtype=str),
    }
    for side in seq.sides:
        h = seq.hands[side]
        for f in HAND_FIELDS:
            arrays[f"hands.{side}.{f}"] = getattr(h, f).numpy()
    for name in seq.object_names:
        o = seq.objects[name]
        for f in OBJECT_FIELDS:
            arrays[f"objects.{name}.{f}"] = getattr(o, f).numpy()
        for f in OPTIONAL_OBJECT_FIELDS:
            if getattr(o, f) is not None:
                arrays[f"objects.{name}.{f}"] = getattr(o, f).numpy()
        arrays[f"objects.{name}.mesh_path"] = np.array(o.mesh_path)
        arrays[f"objects.{name}.mass"] = np.array(float(o.mass))
        if o.articulated:
            arrays[f"objects.{name}.part_mesh_path"] = np.array(o.part_mesh_path)
            arrays[f"objects.{name}.joint"] = np.array(o.joint)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path)
    with open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
    tmp.replace(path)
    return path


def load_sequence(path: str | Path, resolve_paths: bool = True) -> Sequence:
    """Read a sequence written by :func:`save_sequence`.

    Args:
        path: the ``.npz`` file.
        resolve_paths: turn relative object mesh paths into absolute ones (relative to the file's folder).

    Raises:
        SequenceFormatError: not a sequence file, an unknown version, a missing key, a wrong shape or a NaN;
            the message names the file and the key.
    """
    path = Path(path)
    try:
        data = dict(np.load(path, allow_pickle=False))
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:  # EOFError: a 0-byte file
        raise SequenceFormatError(f"{path}: not a readable .npz file ({type(e).__name__}: {e})") from None

    def get(key: str) -> np.ndarray:
        if key not in data:
            raise SequenceFormatError(f"{path}: missing key '{key}'")
        return data[key]

    if str(get("format")) != FORMAT:
        raise SequenceFormatError(f"{path}: key 'format' is {str(data['format'])!r}, expected {FORMAT!r}")
    if int(get("format_version")) > VERSION:
        raise SequenceFormatError(f"{path}: format_version {int(data['format_version'])} is newer than {VERSION}")
    fps = float(get("fps"))
    sides = [str(s) for s in get("hands")]
    T = None

    def tensor(key: str, tail: tuple[int, ...], allow_nonfinite: bool = False) -> torch.Tensor:
        nonlocal T
        arr = get(key)
        if arr.ndim != 1 + len(tail) or tuple(arr.shape[1:]) != tail or (T is not None and arr.shape[0] != T):
            want = ("T" if T is None else str(T),) + tuple(map(str, tail))
            raise SequenceFormatError(f"{path}: key '{key}' has shape {arr.shape}, expected ({', '.join(want)})")
        if not allow_nonfinite and not np.isfinite(arr).all():
            raise SequenceFormatError(f"{path}: key '{key}' contains NaN or inf")
        if allow_nonfinite and np.isnan(arr).any():
            raise SequenceFormatError(f"{path}: key '{key}' contains NaN")
        T = arr.shape[0]
        return torch.from_numpy(np.ascontiguousarray(arr))

    hands = {}
    for side in sides:
        if side not in ("right", "left"):
            raise SequenceFormatError(f"{path}: key 'hands' lists {side!r}, expected 'right' or 'left'")
        fields = {f: tensor(f"hands.{side}.{f}", shape, f == "tip_object_dist") for f, shape in HAND_FIELDS.items()}
        hands[side] = HandTrajectory(**fields, side=side, batch_size=[T])
    objects = {}
    for name in (str(n) for n in get("objects")):
        fields = {f: tensor(f"objects.{name}.{f}", shape) for f, shape in OBJECT_FIELDS.items()}
        for f, shape in OPTIONAL_OBJECT_FIELDS.items():
            fields[f] = tensor(f"objects.{name}.{f}", shape) if f"objects.{name}.{f}" in data else None
        mesh = _resolve(str(get(f"objects.{name}.mesh_path")), path, resolve_paths)
        part_mesh, joint = "", ""
        if f"objects.{name}.part_mesh_path" in data:
            part_mesh = _resolve(str(get(f"objects.{name}.part_mesh_path")), path, resolve_paths)
            joint = str(get(f"objects.{name}.joint"))
            try:
                parse_joint(joint, f"{path}: object '{name}'")
            except ValueError as e:
                raise SequenceFormatError(str(e)) from None
            if fields["articulation"] is None:
                raise SequenceFormatError(
                    f"{path}: articulated object '{name}' has no key 'objects.{name}.articulation' (T,)"
                )
        objects[name] = ObjectTrajectory(
            **fields,
            mesh_path=mesh,
            mass=float(get(f"objects.{name}.mass")),
            name=name,
            part_mesh_path=part_mesh,
            joint=joint,
            batch_size=[T],
        )
    try:
        return make_sequence(
            hands,
            objects,
            name=str(get("name")),
            fps=fps,
            source=str(data.get("source", "")),
            description=str(data.get("description", "")),
        )
    except ValueError as e:
        raise SequenceFormatError(f"{path}: {e}") from None


def _resolve(mesh: str, path: Path, resolve_paths: bool) -> str:
    """A mesh reference made absolute relative to the sequence file's folder (primitives and absolute paths kept)."""
    if resolve_paths and mesh and not mesh.startswith(PRIMITIVE_PREFIX) and not Path(mesh).is_absolute():
        return str((path.parent / mesh).resolve())
    return mesh


def sequence_bytes(seq: Sequence) -> bytes:
    """The ``.npz`` bytes of ``seq`` (for hashing and caching)."""
    buf = io.BytesIO()
    arrays = {f"{s}.{f}": getattr(seq.hands[s], f).numpy() for s in seq.sides for f in HAND_FIELDS}
    np.savez(buf, **arrays)
    return buf.getvalue()
