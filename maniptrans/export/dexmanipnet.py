"""DexManipNet export: rollouts of one sequence to ``rollouts.hdf5`` + ``seq_info.json``, and back.

Layout (REFERENCE.md section 10; ``datasets/README.md`` documents every key)::

    <root>/manifest.json                         complete sequence folders (``manifest.py``)
    <root>/sequences/<id>_<tag>/rollouts.hdf5    rollouts/{successful,failed}/rollout_<i>
    <root>/sequences/<id>_<tag>/seq_info.json    type, dexhand, primitive, interaction_mode, objects, ...

``<tag>`` is ``rh`` (right hand alone), ``lh`` (left hand alone) or ``bih`` (both hands). Each rollout group
holds the official per-hand arrays (``q_rh``, ``dq_rh``, ``state_rh``, ``joint_state_rh``, ``tip_force_rh``,
``state_manip_obj_rh``; ``_lh`` likewise), ``reward`` and ``actions``, plus the project's own arrays that make
the file an exact copy of the :class:`~maniptrans.eval.rollout.Rollout` (keypoints, fingertips and their
references, human keypoints, each object's state and reference). ``state_manip_obj_<tag>`` is the state of the
object the hand manipulates: object 0 for a single hand; for two hands, object 0 for both when there is one
object, and object 0 for the right hand and object 1 for the left when there are two.

An articulated object ``k`` (a base and a part on one hinge or slide, issue #16) adds ``object<k>_articulation``
``(T,)``, the simulated joint value of its part (rad for a hinge, m for a slide; low-pass filtered like the object
state when the export is), and ``object<k>_ref_articulation`` ``(T,)``, its reference (never filtered); its joint
type, part mesh and joint description are the group attributes ``object_joint_types``, ``object_part_mesh_paths``
and ``object_joints`` (``""`` for a rigid object) and the ``joint_type``/``part_mesh_path``/``joint`` fields of its
``seq_info.json`` entry. A file of rigid objects only has none of these.

Files are written under a temporary name in their folder and renamed into place; the manifest lists a folder
only once both files are in place (see ``manifest.py``).
"""

from __future__ import annotations

import dataclasses
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import h5py
import numpy as np

from maniptrans.eval.rollout import SIDE_TAGS, HandRollout, ObjectRollout, Rollout
from maniptrans.export.filtering import (
    check_alpha,
    invert_low_pass,
    invert_low_pass_states,
    low_pass,
    low_pass_states,
)
from maniptrans.export.manifest import (
    FORMAT,
    FORMAT_VERSION,
    atomic_write_json,
    completed,
    mark_complete,
    mark_incomplete,
    read_json,
    temp_path,
)

ROLLOUTS_FILE = "rollouts.hdf5"
INFO_FILE = "seq_info.json"
SEQUENCES = "sequences"
BIMANUAL_TAG = "bih"
GROUPS = ("successful", "failed")
SIDES_BY_TAG = {tag: side for side, tag in SIDE_TAGS.items()}

#: Per-hand arrays: suffix-less key -> (HandRollout field, trailing shape as text, low-pass filtered).
HAND_ARRAYS: dict[str, tuple[str, str, bool]] = {
    "q": ("q", "(T, n)", True),
    "dq": ("dq", "(T, n)", True),
    "state": ("state", "(T, 13)", True),
    "joint_state": ("joint_state", "(T, B, 13)", True),
    "tip_force": ("tip_force", "(T, 5, 3)", False),
    "keypoints": ("keypoints", "(T, P, 3)", True),
    "ref_keypoints": ("ref_keypoints", "(T, P, 3)", False),
    "tips": ("tips", "(T, 5, 3)", True),
    "ref_tips": ("ref_tips", "(T, 5, 3)", False),
    "human_keypoints": ("human_keypoints", "(T, 21, 3)", False),
}
#: Per-object arrays ``object<k>_<key>``: key -> (ObjectRollout field, shape, filtered).
OBJECT_ARRAYS: dict[str, tuple[str, str, bool]] = {
    "state": ("state", "(T, 13)", True),
    "ref_pos": ("ref_pos", "(T, 3)", False),
    "ref_quat": ("ref_quat", "(T, 4)", False),
}
#: Per articulated object ``object<k>_<key>``: key -> (ObjectRollout field, shape, filtered).
ARTICULATION_ARRAYS: dict[str, tuple[str, str, bool]] = {
    "articulation": ("articulation", "(T,)", True),
    "ref_articulation": ("ref_articulation", "(T,)", False),
}
_STATE_FIELDS = {"state", "joint_state"}  # (.., 13) states: quaternion-aware filtering


class DatasetError(ValueError):
    """A DexManipNet file is missing a key, has a wrong shape, or is not a file of this format."""


class StoredRollout(NamedTuple):
    """A rollout read back with its success flag (unpacks as ``rollout, success``)."""

    rollout: Rollout
    success: bool


# ------------------------------------------------------------------------------------------------ naming
def sequence_tag(sides: Iterable[str]) -> str:
    """``"rh"``, ``"lh"`` or ``"bih"`` for the hands ``sides``.

    Raises:
        ValueError: ``sides`` is empty or names an unknown side.
    """
    sides = list(sides)
    unknown = [s for s in sides if s not in SIDE_TAGS]
    if unknown or not sides or len(set(sides)) != len(sides):
        raise ValueError(f"sides must be 'right' and/or 'left' (each once), got {sides}")
    return BIMANUAL_TAG if len(sides) == 2 else SIDE_TAGS[sides[0]]


def safe_id(sequence_id: str) -> str:
    """``sequence_id`` with characters outside ``[A-Za-z0-9._+-]`` as ``-`` (a folder name on any file system)."""
    return re.sub(r"[^A-Za-z0-9._+-]", "-", sequence_id)


def sequence_dir_name(sequence_id: str, sides: Iterable[str]) -> str:
    """The sequence folder name ``<id>_<tag>``; characters outside ``[A-Za-z0-9._+-]`` in the id become ``-``.

    The tag is the part after the last underscore (ids may contain underscores themselves).
    """
    if not sequence_id:
        raise ValueError("sequence id must not be empty")
    return f"{safe_id(sequence_id)}_{sequence_tag(sides)}"


def interaction_mode(num_hands: int, num_objects: int) -> str:
    """``hand_only``, ``single_hand``, ``bimanual_shared`` (one object) or ``bimanual_separate`` (two)."""
    if num_objects == 0:
        return "hand_only"
    if num_hands == 1:
        return "single_hand"
    return "bimanual_shared" if num_objects == 1 else "bimanual_separate"


def manipulated_object(tag: str, num_hands: int, num_objects: int) -> int | None:
    """Index of the object whose state is published as ``state_manip_obj_<tag>`` (None without objects)."""
    if num_objects == 0:
        return None
    if num_hands == 2 and num_objects >= 2 and tag == SIDE_TAGS["left"]:
        return 1
    return 0


def primitive_from_description(description: str) -> str:
    """The leading ``<word>:`` tag of a description (``"single: right hand grasps ..."`` -> ``"single"``), or ``""``."""
    m = re.match(r"\s*([A-Za-z0-9_+-]+):", description or "")
    return m.group(1) if m else ""


# ------------------------------------------------------------------------------------------------ filter
def filtered_keys(num_objects: int, tags: Iterable[str], articulated: Iterable[int] = ()) -> list[str]:
    """The rollout-group keys the low-pass filter changes (``articulated``: indices of the articulated objects)."""
    keys = [f"{k}_{t}" for t in tags for k, (_, _, f) in HAND_ARRAYS.items() if f]
    keys += [f"state_manip_obj_{t}" for t in tags] if num_objects else []
    keys += [f"object{i}_{k}" for i in range(num_objects) for k, (_, _, f) in OBJECT_ARRAYS.items() if f]
    keys += [f"object{i}_{k}" for i in articulated for k, (_, _, f) in ARTICULATION_ARRAYS.items() if f]
    return keys


def filter_rollout(rollout: Rollout, alpha: float) -> Rollout:
    """The rollout as published with the low-pass filter (:mod:`maniptrans.export.filtering`).

    Filtered: the simulated joint angles and velocities, root/body/object states (quaternions renormalised), the
    simulated keypoints and fingertips, and an articulated object's simulated joint value (like its state). Kept as
    they are: contact forces, actions, rewards, flags and every reference array. The input is not modified.
    """
    alpha = check_alpha(alpha)
    return _map_filtered(
        rollout, lambda name, x: low_pass_states(x, alpha) if name in _STATE_FIELDS else low_pass(x, alpha)
    )


def _map_filtered(rollout: Rollout, f) -> Rollout:
    """A copy of ``rollout`` with ``f(field, array)`` applied to every array the export filters."""
    hands = {
        side: dataclasses.replace(h, **{fld: f(fld, getattr(h, fld)) for fld, _, filt in HAND_ARRAYS.values() if filt})
        for side, h in rollout.hands.items()
    }
    objects = [
        dataclasses.replace(
            o,
            **{fld: f(fld, getattr(o, fld)) for fld, _, filt in OBJECT_ARRAYS.values() if filt},
            **{fld: f(fld, getattr(o, fld)) for fld, _, filt in ARTICULATION_ARRAYS.values() if filt and o.articulated},
        )
        for o in rollout.objects
    ]
    return dataclasses.replace(rollout, hands=hands, objects=objects)


# ------------------------------------------------------------------------------------------------ writing
def _strings(values: Iterable[str]) -> np.ndarray:
    return np.array([str(v) for v in values], dtype=h5py.string_dtype())


def _check_rollout(r: Rollout, i: int, sides: list[str]) -> None:
    """Shapes of one rollout against its own names and frame count (raises naming rollout ``i`` and key)."""
    if list(r.hands) != sides:
        raise ValueError(f"rollout {i}: hands {list(r.hands)} differ from rollout 0's {sides} (one folder per sides)")
    T = r.num_frames

    def need(key: str, x: Any, shape: tuple) -> None:
        a = np.asarray(x)
        ok = a.ndim == len(shape) and all(s is None or s == d for s, d in zip(shape, a.shape, strict=True))
        if not ok:
            want = "(" + ", ".join("*" if s is None else str(s) for s in shape) + ")"
            raise ValueError(f"rollout {i}: '{key}' has shape {a.shape}, expected {want}")

    for h in r.hands.values():
        n, B = len(h.joint_names), len(h.body_names)
        P = np.asarray(h.keypoints).shape[1] if np.asarray(h.keypoints).ndim == 3 else None
        shapes = {
            "q": (T, n),
            "dq": (T, n),
            "state": (T, 13),
            "joint_state": (T, B, 13),
            "tip_force": (T, 5, 3),
            "keypoints": (T, P, 3),
            "ref_keypoints": (T, P, 3),
            "tips": (T, 5, 3),
            "ref_tips": (T, 5, 3),
            "human_keypoints": (T, 21, 3),
        }
        for key, shape in shapes.items():
            need(f"{key}_{h.tag}", getattr(h, key), shape)
    for k, o in enumerate(r.objects):
        for key, shape in {"state": (T, 13), "ref_pos": (T, 3), "ref_quat": (T, 4)}.items():
            need(f"object{k}_{key}", getattr(o, key), shape)
        if o.articulated:
            if o.ref_articulation is None:
                raise ValueError(f"rollout {i}: object {k} ('{o.name}') has a joint value but no reference")
            if o.joint_type not in ("hinge", "slide"):
                raise ValueError(
                    f"rollout {i}: object {k} ('{o.name}') has joint_type {o.joint_type!r}, expected 'hinge' or 'slide'"
                )
            for key in ARTICULATION_ARRAYS:
                need(f"object{k}_{key}", getattr(o, key), (T,))
    if r.actions is not None:
        need("actions", r.actions, (T, None))
    if r.reward is not None:
        need("reward", r.reward, (T,))


def _write_group(g: h5py.Group, r: Rollout, index: int, success: bool, alpha: float | None) -> None:
    tags = [h.tag for h in r.hands.values()]
    g.attrs.update(
        {
            "index": index,
            "success": bool(success),
            "sequence": r.sequence,
            "embodiment": r.embodiment,
            "method": r.method,
            "fps": float(r.fps),
            "start_frame": int(r.start_frame),
            "seq_len": int(r.seq_len),
            "terminated": bool(r.terminated),
            "description": r.description,
            "sides": _strings(r.hands),
            "object_names": _strings(o.name for o in r.objects),
            "object_mesh_paths": _strings(o.mesh_path for o in r.objects),
            "filtered": alpha is not None,
            "filter_alpha": float("nan") if alpha is None else float(alpha),
        }
    )
    for h in r.hands.values():
        g.attrs[f"joint_names_{h.tag}"] = _strings(h.joint_names)
        g.attrs[f"body_names_{h.tag}"] = _strings(h.body_names)
        for key, (fld, _, _) in HAND_ARRAYS.items():
            g.create_dataset(f"{key}_{h.tag}", data=np.asarray(getattr(h, fld)))
        obj = manipulated_object(h.tag, len(tags), len(r.objects))
        if obj is not None:
            g.create_dataset(f"state_manip_obj_{h.tag}", data=np.asarray(r.objects[obj].state))
            g.attrs[f"manip_obj_{h.tag}"] = obj
    for k, o in enumerate(r.objects):
        for key, (fld, _, _) in OBJECT_ARRAYS.items():
            g.create_dataset(f"object{k}_{key}", data=np.asarray(getattr(o, fld)))
        for key, (fld, _, _) in ARTICULATION_ARRAYS.items() if o.articulated else ():
            g.create_dataset(f"object{k}_{key}", data=np.asarray(getattr(o, fld)))
    if any(o.articulated for o in r.objects):  # rigid-only files have no articulation attributes
        g.attrs["object_joint_types"] = _strings(o.joint_type for o in r.objects)
        g.attrs["object_part_mesh_paths"] = _strings(o.part_mesh_path for o in r.objects)
        g.attrs["object_joints"] = _strings(o.joint for o in r.objects)
    if r.reward is not None:
        g.create_dataset("reward", data=np.asarray(r.reward))
    if r.actions is not None:
        g.create_dataset("actions", data=np.asarray(r.actions))


def _fsync(path: Path) -> None:
    with open(path, "rb+") as f:
        os.fsync(f.fileno())


def _object_info(o: ObjectRollout) -> dict[str, Any]:
    """An object's ``seq_info.json`` entry: name and mesh, and for an articulated object its joint type, part mesh
    and joint description."""
    info: dict[str, Any] = {"name": o.name, "mesh_path": o.mesh_path}
    if o.articulated:
        info.update({"joint_type": o.joint_type, "part_mesh_path": o.part_mesh_path, "joint": o.joint})
    return info


def _articulated(r: Rollout) -> list[int]:
    """Indices of the rollout's articulated objects."""
    return [k for k, o in enumerate(r.objects) if o.articulated]


def sequence_info(
    sequence_id: str, rollouts: Sequence[Rollout], success_flags: Sequence[bool], filter_alpha: float | None
) -> dict[str, Any]:
    """The ``seq_info.json`` content for rollouts of one sequence (see ``datasets/README.md``)."""
    r = rollouts[0]
    sides = list(r.hands)
    tags = [SIDE_TAGS[s] for s in sides]
    primitive = primitive_from_description(r.description)
    info: dict[str, Any] = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "name": sequence_id,
        "sequence_dir": sequence_dir_name(sequence_id, sides),
        "type": sequence_tag(sides),
        "dexhand": r.embodiment,
        "sides": sides,
        "primitive": primitive,
        **{f"primitive_{t}": primitive for t in tags},
        "interaction_mode": interaction_mode(len(sides), len(r.objects)),
        "objects": [_object_info(o) for o in r.objects],
    }
    for t in tags:
        k = manipulated_object(t, len(sides), len(r.objects))
        info[f"oid_{t}"] = None if k is None else r.objects[k].name
        info[f"obj_{t}_path"] = None if k is None else r.objects[k].mesh_path
    info.update(
        {
            "start_frame": int(r.start_frame),
            "seq_len": int(r.seq_len),
            "frames": max(x.num_frames for x in rollouts),
            "fps": float(r.fps),
            "description": r.description,
            "method": r.method,
            "num_successful": int(sum(bool(s) for s in success_flags)),
            "num_failed": int(sum(not bool(s) for s in success_flags)),
            "filter_alpha": filter_alpha,
            "filtered_keys": filtered_keys(len(r.objects), tags, _articulated(r)) if filter_alpha is not None else [],
        }
    )
    return info


def write_rollouts(
    root: str | Path,
    sequence_id: str,
    rollouts: Sequence[Rollout],
    success_flags: Sequence[bool],
    filter_alpha: float | None = None,
    extra_info: Mapping[str, Any] | None = None,
) -> Path:
    """Write the rollouts of one sequence as ``<root>/sequences/<id>_<tag>/``, atomically, and list it complete.

    The folder's manifest entry is removed first, ``rollouts.hdf5`` and ``seq_info.json`` are each written to a
    temporary name unique to the writer and renamed into place, then the entry is added back; temporary files of
    a killed earlier run in the folder are removed. Successful rollouts go to
    ``rollouts/successful/rollout_<i>``, failed ones to ``rollouts/failed/rollout_<i>``, ``i`` counting within each
    group in input order.

    Args:
        root: dataset root.
        sequence_id: the sequence's id (folder name without the side tag).
        rollouts: one or more rollouts of the sequence, all with the same hands.
        success_flags: one per rollout.
        filter_alpha: publish the low-pass filtered rollouts (:func:`filter_rollout`) with this ``alpha``;
            None keeps the arrays exactly as given.
        extra_info: more ``seq_info.json`` fields (e.g. ``source``), added to or overriding the defaults.

    Returns:
        The sequence folder.

    Raises:
        ValueError: no rollouts, flags and rollouts differ in number, hands differ, or an array has a wrong
            shape (the message names the rollout and the key).
    """
    rollouts, flags = list(rollouts), [bool(s) for s in success_flags]
    if not rollouts:
        raise ValueError(f"sequence '{sequence_id}': no rollouts to write")
    if len(flags) != len(rollouts):
        raise ValueError(f"sequence '{sequence_id}': {len(rollouts)} rollouts but {len(flags)} success flags")
    sides = list(rollouts[0].hands)
    for i, r in enumerate(rollouts):
        _check_rollout(r, i, sides)
    alpha = None if filter_alpha is None else check_alpha(filter_alpha)
    published = rollouts if alpha is None else [filter_rollout(r, alpha) for r in rollouts]

    root = Path(root)
    name = sequence_dir_name(sequence_id, sides)
    folder = root / SEQUENCES / name
    folder.mkdir(parents=True, exist_ok=True)
    mark_incomplete(root, name)

    path = folder / ROLLOUTS_FILE
    tmp = temp_path(path)
    with h5py.File(tmp, "w") as f:
        f.attrs.update(
            {
                "format": FORMAT,
                "format_version": FORMAT_VERSION,
                "sequence": sequence_id,
                "sequence_dir": name,
                "embodiment": rollouts[0].embodiment,
                "sides": _strings(sides),
                "filtered": alpha is not None,
                "filter_alpha": float("nan") if alpha is None else alpha,
            }
        )
        groups = {g: f.require_group(f"rollouts/{g}") for g in GROUPS}
        counts = dict.fromkeys(GROUPS, 0)
        for i, (r, ok) in enumerate(zip(published, flags, strict=True)):
            g = "successful" if ok else "failed"
            _write_group(groups[g].create_group(f"rollout_{counts[g]}"), r, i, ok, alpha)
            counts[g] += 1
    _fsync(tmp)
    os.replace(tmp, path)

    info = sequence_info(sequence_id, rollouts, flags, alpha)
    info.update(extra_info or {})
    atomic_write_json(folder / INFO_FILE, info)
    entry = {
        "sequence": sequence_id,
        "dexhand": info["dexhand"],
        "method": info["method"],
        "successful": counts["successful"],
        "failed": counts["failed"],
        "frames": info["frames"],
        "filter_alpha": alpha,
    }
    mark_complete(root, name, entry)
    return folder


# ------------------------------------------------------------------------------------------------ reading
def _strs(attrs: h5py.AttributeManager, key: str, where: str) -> list[str]:
    if key not in attrs:
        raise DatasetError(f"{where}: attribute '{key}' missing")
    return [v.decode() if isinstance(v, bytes) else str(v) for v in np.atleast_1d(attrs[key])]


def _attr(attrs: h5py.AttributeManager, key: str, where: str) -> Any:
    if key not in attrs:
        raise DatasetError(f"{where}: attribute '{key}' missing")
    v = attrs[key]
    return v.decode() if isinstance(v, bytes) else v


def _array(g: h5py.Group, key: str, shape: str, where: str) -> np.ndarray:
    if key not in g:
        raise DatasetError(f"{where}: dataset '{key}' missing (expected {shape})")
    d = g[key]
    if not isinstance(d, h5py.Dataset):
        raise DatasetError(f"{where}: '{key}' is a group, expected a dataset {shape}")
    return d[()]


def _read_group(g: h5py.Group, where: str) -> Rollout:
    sides = _strs(g.attrs, "sides", where)
    hands = {}
    for side in sides:
        tag = SIDE_TAGS[side]
        arrays = {fld: _array(g, f"{key}_{tag}", shape, where) for key, (fld, shape, _) in HAND_ARRAYS.items()}
        hands[side] = HandRollout(
            side=side,
            joint_names=_strs(g.attrs, f"joint_names_{tag}", where),
            body_names=_strs(g.attrs, f"body_names_{tag}", where),
            **arrays,
        )
    names = _strs(g.attrs, "object_names", where)
    meshes = _strs(g.attrs, "object_mesh_paths", where)
    articulated = "object_joint_types" in g.attrs
    joint_types = _strs(g.attrs, "object_joint_types", where) if articulated else [""] * len(names)
    part_meshes = _strs(g.attrs, "object_part_mesh_paths", where) if articulated else [""] * len(names)
    joints = _strs(g.attrs, "object_joints", where) if articulated else [""] * len(names)
    objects = []
    for k, name in enumerate(names):
        o = ObjectRollout(
            name=name,
            mesh_path=meshes[k],
            **{fld: _array(g, f"object{k}_{key}", shape, where) for key, (fld, shape, _) in OBJECT_ARRAYS.items()},
        )
        if joint_types[k]:
            for key, (fld, shape, _) in ARTICULATION_ARRAYS.items():
                setattr(o, fld, _array(g, f"object{k}_{key}", shape, where))
            o.joint_type, o.part_mesh_path, o.joint = joint_types[k], part_meshes[k], joints[k]
        objects.append(o)
    return Rollout(
        sequence=str(_attr(g.attrs, "sequence", where)),
        embodiment=str(_attr(g.attrs, "embodiment", where)),
        method=str(_attr(g.attrs, "method", where)),
        fps=float(_attr(g.attrs, "fps", where)),
        start_frame=int(_attr(g.attrs, "start_frame", where)),
        seq_len=int(_attr(g.attrs, "seq_len", where)),
        terminated=bool(_attr(g.attrs, "terminated", where)),
        hands=hands,
        objects=objects,
        actions=g["actions"][()] if "actions" in g else None,
        reward=g["reward"][()] if "reward" in g else None,
        description=str(_attr(g.attrs, "description", where)),
    )


def read_file(path: str | Path, which: str = "successful") -> list[StoredRollout]:
    """The rollouts of one ``rollouts.hdf5``, in the order they were written.

    Args:
        path: the file.
        which: ``"successful"``, ``"failed"`` or ``"all"``.

    Raises:
        FileNotFoundError: the file does not exist.
        DatasetError: it is not an HDF5 file of this format, or a group, dataset or attribute is missing (the
            message names the file and the group or key).
    """
    if which not in (*GROUPS, "all"):
        raise ValueError(f"which must be 'successful', 'failed' or 'all', got {which!r}")
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: file not found (expected {ROLLOUTS_FILE}, groups rollouts/successful|failed)")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise DatasetError(f"{path}: not a readable HDF5 file ({e}); expected {ROLLOUTS_FILE}") from e
    out: list[tuple[int, StoredRollout]] = []
    with f:
        if f.attrs.get("format") != FORMAT:
            raise DatasetError(f"{path}: attribute 'format' is {f.attrs.get('format')!r}, expected {FORMAT!r}")
        for group in GROUPS if which == "all" else (which,):
            key = f"rollouts/{group}"
            if key not in f:
                raise DatasetError(f"{path}: group '{key}' missing")
            for name in f[key]:
                where = f"{path}: group '{key}/{name}'"
                if not re.fullmatch(r"rollout_\d+", name) or not isinstance(f[key][name], h5py.Group):
                    raise DatasetError(f"{where}: unexpected entry (expected groups rollout_<i>)")
                g = f[key][name]
                stored = StoredRollout(_read_group(g, where), group == GROUPS[0])
                out.append((int(_attr(g.attrs, "index", where)), stored))
    return [r for _, r in sorted(out, key=lambda x: x[0])]


def file_filter_alpha(path: str | Path) -> float | None:
    """The low-pass ``alpha`` a ``rollouts.hdf5`` was published with, or None for raw rollouts."""
    with h5py.File(path, "r") as f:
        if not bool(f.attrs.get("filtered", False)):
            return None
        return float(f.attrs["filter_alpha"])


def unfiltered(rollout: Rollout, alpha: float | None) -> Rollout:
    """The raw rollout of one published with :func:`filter_rollout` (``alpha``; None: returned as it is): the
    filter is inverted on every filtered array (positions exactly, quaternions up to the filter's
    renormalisation); ``actions`` and the references were never filtered."""
    if alpha is None:
        return rollout

    def f(name: str, x: np.ndarray) -> np.ndarray:
        inv = invert_low_pass_states(x, alpha) if name in _STATE_FIELDS else invert_low_pass(x, alpha)
        return inv.astype(x.dtype)

    return _map_filtered(rollout, f)


def read_sequence_info(folder: str | Path) -> dict[str, Any]:
    """``seq_info.json`` of a sequence folder."""
    return read_json(Path(folder) / INFO_FILE, "sequence info (type, dexhand, primitive, objects, ...)")


def list_sequences(root: str | Path) -> list[str]:
    """The complete sequence folders of a dataset root, sorted (those the manifest lists).

    Raises:
        FileNotFoundError: ``root`` has no ``manifest.json``.
    """
    root = Path(root)
    if not (root / "manifest.json").is_file():
        raise FileNotFoundError(f"{root / 'manifest.json'}: file not found (expected the export manifest)")
    return sorted(completed(root))


def _resolve(root: Path, sequence_id: str) -> Path:
    folder = root / SEQUENCES / sequence_id
    if folder.is_dir():
        return folder
    names = list_sequences(root)
    match = [n for n in names if n.rsplit("_", 1)[0] == sequence_id]
    if len(match) == 1:
        return root / SEQUENCES / match[0]
    if not match:
        raise FileNotFoundError(f"{root / SEQUENCES}: no sequence folder '{sequence_id}' (complete: {names})")
    raise ValueError(f"{root / SEQUENCES}: '{sequence_id}' is ambiguous ({match}); give the folder name")


def sequence_files(path_or_root: str | Path, sequence_id: str | None = None) -> list[Path]:
    """The ``rollouts.hdf5`` files meant by a file, a sequence folder, or a dataset root (+ optional id)."""
    p = Path(path_or_root)
    if p.is_file() or p.suffix == ".hdf5":
        return [p]
    if sequence_id is None and ((p / ROLLOUTS_FILE).exists() or not (p / SEQUENCES).exists()):
        return [p / ROLLOUTS_FILE]
    if sequence_id is not None:
        return [_resolve(p, sequence_id) / ROLLOUTS_FILE]
    return [p / SEQUENCES / n / ROLLOUTS_FILE for n in list_sequences(p)]


def read_rollouts(
    path_or_root: str | Path, sequence_id: str | None = None, which: str = "successful"
) -> list[StoredRollout]:
    """Rollouts back from a DexManipNet export, each with its success flag.

    Args:
        path_or_root: a ``rollouts.hdf5``, a sequence folder, or a dataset root.
        sequence_id: with a root, one sequence: its folder name (``grasp_lift_box_rh``) or its id when only one
            folder has it; None reads every complete sequence of the root in sorted folder order.
        which: ``"successful"``, ``"failed"`` or ``"all"`` (in written order within each file).

    Returns:
        ``(rollout, success)`` pairs; the arrays are those stored (filtered when the export was).

    Raises:
        FileNotFoundError: a file or folder is missing (the message names it).
        DatasetError: a file is corrupt or lacks a key (the message names the file and the key).
    """
    return [r for path in sequence_files(path_or_root, sequence_id) for r in read_file(path, which)]
