"""ARCTIC loader (arctic.is.tue.mpg.de, official ``raw_seqs`` layout): two hands and one articulated object.

Layout: ``raw_seqs/s<k>/<object>_<action>_<nn>.mano.npy`` (a dict ``{"right"|"left": {rot (T, 3), pose (T, 45),
trans (T, 3), shape (10,) or (T, 10), fitting_err}}``), ``.object.npy`` (``(T, 7)``: articulation angle (rad),
axis-angle rotation, translation in **mm**) and optionally ``.smplx.npy``; object templates in
``meta/object_vtemplates/<object>/{mesh.obj, parts.json, top.obj, bottom.obj}`` (**mm**). The templates are found
under ``data.object_mesh_dir`` (the ``object_vtemplates`` folder, ``meta/`` or the ARCTIC root) or next to
``raw_seqs``.

Conventions applied here:

- Hands: MANO with ``flat_hand_mean=False`` (ARCTIC's pose is relative to ``hands_mean``), no PCA, the per-hand
  betas; keypoints in the OpenPose order, wrist orientation = the ``rot`` (global orient) rotation.
- Object: ``x_world = R(rot) x + trans / 1000``; the articulation angle is kept as is (ARCTIC rotates the top part
  by it about the object's -z axis). The template is in mm: a copy scaled to metres (``mesh.obj``, and
  ``top.obj``/``bottom.obj`` when present) is written to ``<cache>/arctic_m/<object>-<hash>/`` and referenced.
  With both parts the object is articulated: ``bottom.obj`` is the base, ``top.obj`` the part on a hinge about
  the object's -z axis through its origin (range +-pi), driven by the angle; without them, ``mesh.obj`` is rigid.
- Rate: ARCTIC stores no rate in ``raw_seqs``; ``data.fps`` (30) is used.
- World: ARCTIC is z-up (MoSh++/Vicon, like GRAB); the up axis is confirmed from the SMPL-X body of
  ``.smplx.npy`` (its +y is up) when the file is there, and rotated to +z if it differs.
- Table at z = 0: ARCTIC has no table model; the lowest point of the (articulated) object over the sequence,
  i.e. the surface the object rests on, is moved to z = 0.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import re
from pathlib import Path

import numpy as np
import torch
import trimesh

from maniptrans.atomic import temp_path
from maniptrans.data.articulated import joint_json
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
    rotate_world,
    rotvec_matrix,
    unwrap,
    up_axis_from_body,
    up_rotation,
)
from maniptrans.data.objects import cache_dir
from maniptrans.data.schema import Sequence

log = logging.getLogger(__name__)

FPS_DEFAULT = 30.0
DEFAULT_UP = "z"
MM = 1e-3
SUBJECT_DIR = re.compile(r"^s\d+$")
ARTICULATION_AXIS = np.array([0.0, 0.0, -1.0])  # ARCTIC's top-part hinge axis in the object frame


def arctic_name(mano_npy: Path) -> str:
    """Sequence id ``s<k>/<object>_<action>_<nn>``."""
    return f"{mano_npy.parent.name}/{mano_npy.name[: -len('.mano.npy')]}"


def find_arctic_files(path: str | Path, patterns: list[str] | None = None) -> list[Path]:
    """``*.mano.npy`` files under ``path`` (a file, ``raw_seqs`` or the ARCTIC root), sorted.

    Raises:
        FileNotFoundError: ``path`` does not exist or holds no (matching) sequence.
    """
    return find_sequence_files(
        path,
        patterns,
        "ARCTIC",
        "raw_seqs/s<k>/<object>_<action>_<nn>.mano.npy",
        lambda root: sorted(p for p in root.rglob("*.mano.npy") if SUBJECT_DIR.match(p.parent.name)),
        lambda f: [arctic_name(f)],
    )


def find_object_template(obj: str, mano_npy: Path, object_mesh_dir: str | Path | None) -> Path:
    """The folder ``object_vtemplates/<obj>`` holding ``mesh.obj``.

    Raises:
        FileNotFoundError: naming the object and every folder searched.
    """
    bases = [Path(object_mesh_dir).expanduser()] if object_mesh_dir else []
    bases += list(mano_npy.parents)[:5]
    searched = []
    for base in bases:
        for sub in ("", "object_vtemplates", "meta/object_vtemplates", "data/meta/object_vtemplates"):
            folder = base / sub / obj if sub else base / obj
            searched.append(str(folder))
            if (folder / "mesh.obj").is_file():
                return folder
    raise FileNotFoundError(
        f"{mano_npy}: ARCTIC object template '{obj}/mesh.obj' not found; searched {', '.join(searched)} "
        "(set data.object_mesh_dir to meta/object_vtemplates)"
    )


def metre_copy(template: Path) -> Path:
    """Write ``mesh.obj`` (and ``top.obj``/``bottom.obj``) of an ARCTIC template scaled mm -> m; cached.

    Returns:
        The metre-scaled ``mesh.obj``.
    """
    src = template / "mesh.obj"
    digest = hashlib.sha1(src.read_bytes()).hexdigest()[:10]
    out_dir = cache_dir() / "arctic_m" / f"{template.name}-{digest}"
    out = out_dir / "mesh.obj"
    if out.is_file():
        return out
    out_dir.mkdir(parents=True, exist_ok=True)
    for name in ("mesh.obj", "top.obj", "bottom.obj"):
        if (template / name).is_file():
            mesh = trimesh.load(template / name, process=False, force="mesh")
            mesh.vertices = np.asarray(mesh.vertices) * MM
            tmp = temp_path(out_dir / name, keep_suffix=True)
            mesh.export(tmp)
            tmp.replace(out_dir / name)
    return out


def _articulated_lowest(template: Path, rot: np.ndarray, pos: np.ndarray, angle: np.ndarray) -> float:
    """Lowest world z (m) of the object with its top part rotated by ``angle`` about the hinge."""
    v = np.asarray(trimesh.load(template / "mesh.obj", process=False, force="mesh").vertices) * MM
    top = np.zeros(len(v), dtype=bool)
    parts_file = template / "parts.json"
    if parts_file.is_file():
        parts = np.asarray(json.loads(parts_file.read_text())).reshape(-1)
        if len(parts) == len(v):
            top = parts.astype(bool)
    z = np.inf
    if (~top).any():
        z = min(z, lowest_point(v[~top], rot, pos))
    if top.any():
        hinge = rotvec_matrix(angle[:, None] * ARTICULATION_AXIS)
        z = min(z, lowest_point(v[top], rot @ hinge, pos))
    return float(z)


def load_arctic_sequence(
    mano_npy: str | Path,
    fps: float = FPS_DEFAULT,
    mano_model_dir: str | Path | None = None,
    object_mesh_dir: str | Path | None = None,
    up_axis: str | None = None,
    _models: dict | None = None,
) -> Sequence:
    """Load one ARCTIC sequence (``<seq>.mano.npy`` with its ``<seq>.object.npy``).

    Args:
        mano_npy: the ``.mano.npy`` file.
        fps: the sequence rate (ARCTIC files carry none).
        mano_model_dir: folder with ``MANO_RIGHT``/``MANO_LEFT``.
        object_mesh_dir: where ``object_vtemplates`` lives, when not next to ``raw_seqs``.
        up_axis: the dataset's up axis; ``None``: from the SMPL-X body when present, else z.
        _models: cache of MANO layers shared between sequences.

    Raises:
        ValueError: a missing key, a wrong shape or NaNs (naming the file and key).
        FileNotFoundError: the object file or template, or the MANO model, is missing.
    """
    mano_npy = Path(mano_npy)
    models = {} if _models is None else _models
    stem = mano_npy.name[: -len(".mano.npy")] if mano_npy.name.endswith(".mano.npy") else mano_npy.stem
    try:
        mano = unwrap(np.load(mano_npy, allow_pickle=True))
    except (OSError, ValueError) as e:
        raise ValueError(f"{mano_npy}: cannot be read as an ARCTIC .mano.npy: {e}") from None
    obj_npy = mano_npy.with_name(f"{stem}.object.npy")
    if not obj_npy.is_file():
        raise FileNotFoundError(f"{mano_npy}: the object file {obj_npy.name} is missing next to it")
    obj = as_array(np.load(obj_npy, allow_pickle=True), obj_npy, "object", (None, 7))
    T = obj.shape[0]

    hands: list[RawHand] = []
    for side in ("right", "left"):
        h = get_key(mano, side, mano_npy)
        rot = as_array(get_key(h, "rot", mano_npy, f"{side}."), mano_npy, f"{side}.rot", (T, 3))
        pose = as_array(get_key(h, "pose", mano_npy, f"{side}."), mano_npy, f"{side}.pose", (T, 45))
        trans = as_array(get_key(h, "trans", mano_npy, f"{side}."), mano_npy, f"{side}.trans", (T, 3))
        shape = as_array(get_key(h, "shape", mano_npy, f"{side}."), mano_npy, f"{side}.shape")
        if shape.shape not in ((10,), (T, 10)):
            raise ValueError(f"{mano_npy}: key '{side}.shape' has shape {shape.shape}, expected (10,) or ({T}, 10)")
        if side not in models:
            models[side] = ManoModel(side, mano_model_dir, use_pca=False, flat_hand_mean=False)
        out = models[side](*(torch.from_numpy(a) for a in (rot, pose, shape, trans)))
        hands.append(RawHand(side, out.joints.numpy(), rotvec_matrix(rot)))

    obj_name = stem.split("_")[0]
    template = find_object_template(obj_name, mano_npy, object_mesh_dir)
    whole = metre_copy(template)
    parts = {f: whole.with_name(f) for f in ("bottom.obj", "top.obj")}
    articulated = all(p.is_file() for p in parts.values())
    objects = [
        RawObject(
            obj_name,
            pos=obj[:, 4:7] * MM,
            rot=rotvec_matrix(obj[:, 1:4]),
            # with both parts: the base (bottom) and the top on ARCTIC's hinge; else one rigid body at each angle
            mesh_path=str(parts["bottom.obj"] if articulated else whole),
            articulation=obj[:, 0].copy(),
            part_mesh_path=str(parts["top.obj"]) if articulated else "",
            joint=joint_json("hinge", ARTICULATION_AXIS, (0.0, 0.0, 0.0), (-math.pi, math.pi)) if articulated else "",
        )
    ]

    if up_axis is None:
        up_axis = DEFAULT_UP
        smplx_npy = mano_npy.with_name(f"{stem}.smplx.npy")
        if smplx_npy.is_file():
            body = unwrap(np.load(smplx_npy, allow_pickle=True))
            if isinstance(body, dict) and "global_orient" in body:
                go = as_array(body["global_orient"], smplx_npy, "global_orient", (None, 3))
                up_axis = up_axis_from_body(rotvec_matrix(go)) or DEFAULT_UP
    rotate_world(up_rotation(up_axis), hands, objects)
    o = objects[0]
    table_z = _articulated_lowest(template, o.rot, o.pos, o.articulation)

    action = stem.split("_")[1] if "_" in stem else ""
    return build_sequence(
        hands,
        objects,
        fps,
        table_z,
        name=arctic_name(mano_npy) if mano_npy.name.endswith(".mano.npy") else stem,
        source=f"arctic:{mano_npy}",
        description=f"{obj_name} {action}".strip(),
    )


def load_arctic(cfg) -> list[Sequence]:
    """Load ARCTIC sequences (``ArcticDataConfig``: ``path``, ``sequences``, ``fps``, ``mano_model_dir``, ...).

    Returns:
        One :class:`Sequence` per selected ``.mano.npy``, at ``data.fps`` (no preprocessing).
    """
    path = config_value(cfg, "path")
    if not path:
        raise ValueError("data.path must point at ARCTIC's raw_seqs folder (or the ARCTIC root, or one .mano.npy)")
    fps = float(config_value(cfg, "fps", FPS_DEFAULT))
    models: dict = {}
    return [
        load_arctic_sequence(
            f,
            fps=fps,
            mano_model_dir=config_value(cfg, "mano_model_dir"),
            object_mesh_dir=config_value(cfg, "object_mesh_dir"),
            up_axis=config_value(cfg, "up_axis"),
            _models=models,
        )
        for f in find_arctic_files(path, config_value(cfg, "sequences"))
    ]
