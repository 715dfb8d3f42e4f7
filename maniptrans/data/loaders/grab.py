"""GRAB loader (grab.is.tue.mpg.de, official layout), native 120 Hz, both hands and the object.

Layout: ``<path>/.../s<k>/<object>_<intent>_<n>.npz`` (``np.load(allow_pickle=True)``), each with ``framerate``,
``n_frames``, ``n_comps``, ``obj_name``, ``motion_intent``, ``body``, ``rhand``/``lhand`` (``params``:
``global_orient (T, 3)``, ``hand_pose (T, n_comps)`` PCA, ``transl (T, 3)``, ``fullpose (T, 45)``; ``vtemp``: the
subject's MANO template ``.ply``), ``object`` (``params``: ``transl``, ``global_orient`` axis-angle;
``object_mesh``) and ``table`` (``params``, ``table_mesh``). Mesh and template paths in the files are relative to
the GRAB root (e.g. ``tools/object_meshes/contact_meshes/mug.ply``); they are looked up under
``data.object_mesh_dir``, ``data.path`` and the folders above the sequence file.

Conventions applied here:

- Hands: MANO with ``flat_hand_mean=True`` and ``n_comps`` PCA coefficients (``hand_pose``; ``fullpose`` when
  ``hand_pose`` is absent), the subject template as ``v_template``, zero betas (GRAB's own setup). Keypoints in the
  OpenPose order; the wrist orientation is the ``global_orient`` rotation.
- Object (and table) rotations are applied row-vector style (``v_world = v @ R + t``, GRAB's ``ObjectModel``), so
  the object-to-world rotation is ``R^T`` with ``R = rodrigues(global_orient)``.
- World: GRAB is z-up (MoSh/Vicon). The up axis is confirmed from the SMPL-X body (``body.params.global_orient``:
  the body's +y is up) and rotated to +z if it differs; ``data.up_axis`` (when the config has it) overrides.
- Table at z = 0: the top of the table mesh (its highest vertex at frame 0) is moved to z = 0. Without the table
  mesh, the lowest point of the object mesh over the sequence is used instead (with a warning).
- Units: metres (GRAB's own).
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import torch
import trimesh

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
    resolve_file,
    rotate_world,
    rotvec_matrix,
    unwrap,
    up_axis_from_body,
    up_rotation,
)
from maniptrans.data.objects import load_mesh
from maniptrans.data.schema import Sequence

log = logging.getLogger(__name__)

FPS_DEFAULT = 120.0
DEFAULT_UP = "z"
SUBJECT_DIR = re.compile(r"^s\d+$")
HAND_KEYS = {"right": "rhand", "left": "lhand"}


def find_grab_files(path: str | Path, patterns: list[str] | None = None) -> list[Path]:
    """GRAB sequence files under ``path`` (a ``.npz`` or a folder searched for ``s<k>/*.npz``), sorted.

    Raises:
        FileNotFoundError: ``path`` does not exist or holds no (matching) sequence.
    """
    return find_sequence_files(
        path,
        patterns,
        "GRAB",
        "s<k>/<object>_<intent>_<n>.npz",
        lambda root: sorted(p for p in root.rglob("*.npz") if SUBJECT_DIR.match(p.parent.name)),
        lambda f: [grab_name(f)],
    )


def grab_name(npz: Path) -> str:
    """Sequence id ``s<k>/<object>_<intent>_<n>``."""
    return f"{npz.parent.name}/{npz.stem}"


def _search_bases(npz: Path, extra: list[str | Path | None]) -> list[Path]:
    bases = [Path(e).expanduser() for e in extra if e]
    bases += list(npz.parents)[:5]
    return [b for b in dict.fromkeys(bases) if b.is_dir()]


def _require_file(ref: str, bases: list[Path], file: Path, key: str) -> Path:
    found = resolve_file(ref, bases)
    if found is None:
        raise FileNotFoundError(
            f"{file}: '{key}' = {ref!r} not found under {', '.join(map(str, bases))} "
            "(set data.object_mesh_dir to the folder holding GRAB's tools/ or the meshes)"
        )
    return found


def _rodrigues_rows(params, file: Path, where: str, T: int) -> tuple[np.ndarray, np.ndarray]:
    """Object-to-world ``(T, 3, 3)`` rotations (row-vector convention transposed) and ``(T, 3)`` translations."""
    go = as_array(get_key(params, "global_orient", file, where), file, where + "global_orient", (T, 3))
    tr = as_array(get_key(params, "transl", file, where), file, where + "transl", (T, 3))
    return rotvec_matrix(go).transpose(0, 2, 1), tr


def load_grab_sequence(
    npz: str | Path,
    mano_model_dir: str | Path | None = None,
    object_mesh_dir: str | Path | None = None,
    root: str | Path | None = None,
    up_axis: str | None = None,
    _models: dict | None = None,
) -> Sequence:
    """Load one GRAB sequence file.

    Args:
        npz: the sequence file.
        mano_model_dir: folder with ``MANO_RIGHT``/``MANO_LEFT`` (original or cleaned).
        object_mesh_dir: extra folder to look for object/table meshes and subject templates.
        root: the GRAB root (``data.path``), also searched.
        up_axis: the dataset's up axis (``z``, ``-y``, ...); ``None``: from the body, else z.
        _models: cache of MANO layers shared between sequences.

    Returns:
        The sequence at the file's ``framerate``: hands ``right``/``left`` (those present), the object.

    Raises:
        ValueError: a missing key, a wrong shape or NaNs (naming the file and key).
        FileNotFoundError: the object mesh or the MANO model is missing.
    """
    npz = Path(npz)
    models = {} if _models is None else _models
    try:
        with np.load(npz, allow_pickle=True) as z:
            d = {k: unwrap(z[k]) for k in z.files}
    except (OSError, ValueError) as e:
        raise ValueError(f"{npz}: cannot be read as a GRAB .npz: {e}") from None
    fps = float(as_array(d.get("framerate", FPS_DEFAULT), npz, "framerate"))
    n_comps = int(as_array(get_key(d, "n_comps", npz), npz, "n_comps"))
    obj = get_key(d, "object", npz)
    obj_params = get_key(obj, "params", npz, "object.")
    T = as_array(get_key(obj_params, "transl", npz, "object.params."), npz, "object.params.transl", (None, 3)).shape[0]
    if "n_frames" in d and int(as_array(d["n_frames"], npz, "n_frames")) != T:
        raise ValueError(f"{npz}: key 'n_frames' = {int(d['n_frames'])} but 'object.params.transl' has {T} frames")
    bases = _search_bases(npz, [object_mesh_dir, root])

    hands: list[RawHand] = []
    for side, key in HAND_KEYS.items():
        if key not in d:
            continue
        where = f"{key}.params."
        params = get_key(get_key(d, key, npz), "params", npz, f"{key}.")
        go = as_array(get_key(params, "global_orient", npz, where), npz, where + "global_orient", (T, 3))
        tr = as_array(get_key(params, "transl", npz, where), npz, where + "transl", (T, 3))
        if "hand_pose" in unwrap(params) or "fullpose" not in unwrap(params):
            pose = as_array(get_key(params, "hand_pose", npz, where), npz, where + "hand_pose", (T, n_comps))
            use_pca = n_comps < 45
        else:
            pose = as_array(get_key(params, "fullpose", npz, where), npz, where + "fullpose", (T, 45))
            use_pca = False
        vtemp_ref = unwrap(d[key]).get("vtemp") if isinstance(unwrap(d[key]), dict) else None
        vtemp_path = resolve_file(str(vtemp_ref), bases) if vtemp_ref is not None else None
        if vtemp_path is None:
            log.warning("%s: subject hand template %r not found; using the MANO template", npz, vtemp_ref)
        cache_key = (side, str(vtemp_path), use_pca, n_comps)
        if cache_key not in models:
            vt = None
            if vtemp_path is not None:
                vt = np.asarray(trimesh.load(vtemp_path, process=False, force="mesh").vertices)
                vt = as_array(vt, vtemp_path, "vertices", (778, 3))
            models[cache_key] = ManoModel(
                side,
                mano_model_dir,
                use_pca=use_pca,
                num_pca_comps=n_comps if use_pca else 45,
                flat_hand_mean=True,
                v_template=vt,
            )
        out = models[cache_key](torch.from_numpy(go), torch.from_numpy(pose), None, torch.from_numpy(tr))
        hands.append(RawHand(side, out.joints.numpy(), rotvec_matrix(go)))
    if not hands:
        raise ValueError(f"{npz}: missing key 'rhand' (no hand in the file: neither 'rhand' nor 'lhand')")

    obj_rot, obj_pos = _rodrigues_rows(obj_params, npz, "object.params.", T)
    mesh_ref = str(get_key(obj, "object_mesh", npz, "object."))
    mesh_path = _require_file(mesh_ref, bases, npz, "object.object_mesh")
    name = str(d.get("obj_name", Path(mesh_ref).stem))
    objects = [RawObject(name, obj_pos, obj_rot, str(mesh_path))]

    if up_axis is None:
        up_axis = DEFAULT_UP
        body = unwrap(d.get("body"))
        if isinstance(body, dict) and isinstance(unwrap(body.get("params")), dict):
            bp = unwrap(body["params"])
            if "global_orient" in bp:
                go_b = as_array(bp["global_orient"], npz, "body.params.global_orient", (None, 3))
                up_axis = up_axis_from_body(rotvec_matrix(go_b)) or DEFAULT_UP
    W = up_rotation(up_axis)
    rotate_world(W, hands, objects)

    table_z = None
    table = unwrap(d.get("table"))
    if isinstance(table, dict) and "table_mesh" in table:
        table_path = resolve_file(str(table["table_mesh"]), bases)
        if table_path is not None:
            t_rot, t_pos = _rodrigues_rows(get_key(table, "params", npz, "table."), npz, "table.params.", T)
            tv = np.asarray(load_mesh(table_path).vertices)
            table_z = float(((W @ (t_rot[0] @ tv.T + t_pos[0][:, None]))[2]).max())
        else:
            log.warning("%s: table mesh %r not found; the lowest object point is the table", npz, table["table_mesh"])
    if table_z is None:
        table_z = lowest_point(np.asarray(load_mesh(mesh_path).vertices), objects[0].rot, objects[0].pos)

    intent = str(d.get("motion_intent", ""))
    return build_sequence(
        hands,
        objects,
        fps,
        table_z,
        name=grab_name(npz),
        source=f"grab:{npz}",
        description=f"{name} {intent}".strip(),
    )


def load_grab(cfg) -> list[Sequence]:
    """Load GRAB sequences (``GrabDataConfig``: ``path``, ``sequences``, ``mano_model_dir``, ``object_mesh_dir``).

    Returns:
        One :class:`Sequence` per selected file, at GRAB's native rate (no preprocessing).
    """
    path = config_value(cfg, "path")
    if not path:
        raise ValueError("data.path must point at the GRAB folder (holding s<k>/*.npz) or a sequence file")
    models: dict = {}
    return [
        load_grab_sequence(
            f,
            mano_model_dir=config_value(cfg, "mano_model_dir"),
            object_mesh_dir=config_value(cfg, "object_mesh_dir"),
            root=path if Path(path).is_dir() else None,
            up_axis=config_value(cfg, "up_axis"),
            _models=models,
        )
        for f in find_grab_files(path, config_value(cfg, "sequences"))
    ]
