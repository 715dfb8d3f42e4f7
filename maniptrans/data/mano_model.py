"""The MANO hand model: find and read the user's licensed model files, and batched forward kinematics.

MANO is licensed (https://mano.is.tue.mpg.de); nothing here ships it. :func:`find_mano_file` looks for
``MANO_RIGHT``/``MANO_LEFT`` ``.pkl``/``.npz`` in a folder, :func:`read_mano_file` reads any of the three kinds
users have:

- the original pickles, which hold ``chumpy`` objects (``chumpy`` does not import on Python 3.11 / numpy 2):
  a custom :class:`pickle.Unpickler` maps every ``chumpy`` class to a stub and the stubs are evaluated to plain
  numpy arrays (``Ch`` keeps its value in ``x``; ``Select`` is ``a.ravel()[idxs].reshape(preferred_shape)``);
- cleaned pickles (e.g. written by smplx's ``clean_ch.py``): numpy arrays and a scipy sparse ``J_regressor``;
- ``.npz`` files with the same keys.

:class:`ManoModel` wraps ``smplx.MANO`` (built from the arrays, no file path needed) and returns the 21 keypoints
in the project's OpenPose order (REFERENCE.md section 1: the 16 MANO joints plus the tip vertices thumb 745,
index 317, middle 444, ring 556, pinky 673) and the wrist's world orientation (the ``global_orient`` rotation,
which LBS applies about joint 0).

The second half of the module holds small helpers shared by the MANO-based dataset loaders (GRAB, ARCTIC,
OakInk-V2): key/shape/NaN validation with messages naming the file and key, the world "up" rotation, the table
height rule and sequence-name filtering.
"""

from __future__ import annotations

import contextlib
import fnmatch
import io
import logging
import os
import pickle
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import torch

from maniptrans.data.preprocess import make_hand, make_object
from maniptrans.data.schema import Sequence, make_sequence
from maniptrans.geometry import matrix_to_quat, quat_to_matrix, quat_to_rotvec, rotvec_to_quat

log = logging.getLogger(__name__)

MANO_URL = "https://mano.is.tue.mpg.de"
#: environment variable consulted when no model folder is configured
MANO_DIR_ENV = "MANIPTRANS_MANO_DIR"
#: MANO 16 joints + 5 tips (thumb, index, middle, ring, pinky) -> the project's OpenPose order
MANO_TO_OPENPOSE: tuple[int, ...] = (0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20)
#: MANO tip vertices (manopth convention), thumb..pinky
TIP_VERTICES: tuple[int, ...] = (745, 317, 444, 556, 673)
NUM_VERTICES = 778
NUM_JOINTS = 16
NUM_BETAS = 10

KIND_CHUMPY = "original pickle (chumpy objects read as numpy arrays)"
KIND_PICKLE = "cleaned pickle"
KIND_NPZ = "cleaned npz"

#: sub-folders of the model folder that are searched too (the MANO download unpacks to mano_v1_2/models)
SEARCH_SUBDIRS: tuple[str, ...] = ("", "models", "mano", "mano/models", "mano_v1_2/models")

#: required model keys and their shapes (None: any size)
MODEL_SHAPES: dict[str, tuple[int | None, ...]] = {
    "v_template": (NUM_VERTICES, 3),
    "shapedirs": (NUM_VERTICES, 3, None),
    "posedirs": (NUM_VERTICES, 3, 135),
    "J_regressor": (NUM_JOINTS, NUM_VERTICES),
    "weights": (NUM_VERTICES, NUM_JOINTS),
    "kintree_table": (2, NUM_JOINTS),
    "f": (None, 3),
    "hands_components": (45, 45),
    "hands_mean": (45,),
}


# --------------------------------------------------------------------------------------------- model files
def mano_stem(side: str) -> str:
    """``MANO_RIGHT`` or ``MANO_LEFT``.

    Raises:
        ValueError: ``side`` is not ``right``/``left``.
    """
    if side not in ("right", "left"):
        raise ValueError(f"side must be 'right' or 'left', got {side!r}")
    return f"MANO_{side.upper()}"


def find_mano_file(side: str, model_dir: str | Path | None = None) -> Path:
    """Locate ``MANO_RIGHT``/``MANO_LEFT`` (``.pkl`` or ``.npz``) for ``side``.

    Args:
        side: ``right`` or ``left``.
        model_dir: the folder holding the files (also searched: ``models/``, ``mano/``, ``mano_v1_2/models/``),
            or the file itself; ``None`` uses ``$MANIPTRANS_MANO_DIR``.

    Raises:
        FileNotFoundError: naming the file, every folder searched and where to get MANO.
    """
    stem = mano_stem(side)
    if model_dir is None:
        model_dir = os.environ.get(MANO_DIR_ENV)
    if model_dir is None:
        raise FileNotFoundError(
            f"{stem}.pkl: no MANO model folder configured (set data.mano_model_dir or ${MANO_DIR_ENV}); "
            f"MANO is licensed: register and download it from {MANO_URL} (mano_v1_2/models/{stem}.pkl)"
        )
    base = Path(model_dir).expanduser()
    if base.is_file():
        if base.stem.upper() == stem:
            return base
        base = base.parent
    searched = []
    for sub in SEARCH_SUBDIRS:
        folder = base / sub if sub else base
        searched.append(str(folder))
        for ext in (".pkl", ".npz"):
            for name in (stem + ext, stem.lower() + ext):
                if (folder / name).is_file():
                    return folder / name
    raise FileNotFoundError(
        f"{stem}.pkl (or {stem}.npz) not found; searched: {', '.join(searched)}. MANO is licensed: register and "
        f"download it from {MANO_URL} (mano_v1_2/models/{stem}.pkl) and point data.mano_model_dir at that folder"
    )


class _ChumpyStub:
    """Stands in for any ``chumpy`` class while unpickling and keeps the pickled state."""

    chumpy_class = "chumpy"

    def __init__(self, *args, **kwargs):
        self.__dict__.update(kwargs)
        if args:
            self.__dict__.setdefault("x", args[0])

    def __setstate__(self, state):
        if isinstance(state, tuple):  # (dict state, slot state)
            for part in state:
                if isinstance(part, dict):
                    self.__dict__.update(part)
        elif isinstance(state, dict):
            self.__dict__.update(state)
        else:
            self.__dict__["x"] = state


_STUBS: dict[str, type] = {}


class _ChumpyFreeUnpickler(pickle.Unpickler):
    """Unpickler that needs neither chumpy nor old numpy/scipy module paths."""

    found_chumpy = False

    def find_class(self, module: str, name: str):
        if module == "chumpy" or module.startswith("chumpy."):
            self.found_chumpy = True
            key = f"{module}.{name}"
            if key not in _STUBS:
                _STUBS[key] = type(name, (_ChumpyStub,), {"chumpy_class": key})
            return _STUBS[key]
        if module.startswith("scipy.sparse.") and not module.startswith("scipy.sparse._"):
            import scipy.sparse  # old pickles name scipy.sparse.csc etc. (private modules since scipy 1.8)

            if hasattr(scipy.sparse, name):
                return getattr(scipy.sparse, name)
        if module.startswith("numpy.core") and hasattr(np, "_core"):  # numpy 2 renamed numpy.core
            module = "numpy._core" + module[len("numpy.core") :]
        return super().find_class(module, name)


def _evaluate_chumpy(obj: Any, where: str) -> Any:
    """Replace chumpy stubs by the numpy arrays they hold (recursively)."""
    if isinstance(obj, _ChumpyStub):
        state = obj.__dict__
        if {"a", "idxs"} <= state.keys():  # chumpy.reordering.Select: a.ravel()[idxs] reshaped
            a = np.asarray(_evaluate_chumpy(state["a"], where))
            out = a.ravel()[np.asarray(_evaluate_chumpy(state["idxs"], where), dtype=np.int64).ravel()]
            shape = state.get("preferred_shape")
            return out.reshape(tuple(shape)) if shape is not None else out
        for key in ("x", "r", "_r"):
            if key in state:
                return np.asarray(_evaluate_chumpy(state[key], where))
        raise ValueError(
            f"{where}: chumpy object of class {obj.chumpy_class} holds no array (state keys {sorted(state)})"
        )
    if isinstance(obj, dict):
        return {k: _evaluate_chumpy(v, where) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(_evaluate_chumpy(v, where) for v in obj)
    return obj


def read_mano_file(path: str | Path) -> tuple[dict[str, Any], str]:
    """Read a MANO model file into a dict of numpy arrays.

    Args:
        path: an original (chumpy) pickle, a cleaned pickle or an ``.npz``.

    Returns:
        ``(arrays, kind)``: the model dict (``J_regressor`` dense) and one of :data:`KIND_CHUMPY`,
        :data:`KIND_PICKLE`, :data:`KIND_NPZ`.

    Raises:
        ValueError: the file cannot be read as a MANO model (the message names it).
    """
    path = Path(path)
    try:
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=True) as z:
                raw = {k: (z[k].item() if z[k].dtype == object and z[k].shape == () else z[k]) for k in z.files}
            kind = KIND_NPZ
        else:
            with open(path, "rb") as f:
                unpickler = _ChumpyFreeUnpickler(f, encoding="latin1")
                raw = unpickler.load()
            kind = KIND_CHUMPY if unpickler.found_chumpy else KIND_PICKLE
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError, TypeError, ValueError) as e:
        raise ValueError(f"{path}: cannot be read as a MANO model file: {e}") from None
    if not isinstance(raw, dict):
        raise ValueError(f"{path}: a MANO model file holds a dict, got {type(raw).__name__}")
    out = {}
    for key, value in raw.items():
        value = _evaluate_chumpy(value, f"{path} key '{key}'")
        if hasattr(value, "toarray"):  # scipy sparse (J_regressor)
            value = value.toarray()
        out[key] = value
    return out, kind


def validate_mano_arrays(arrays: dict[str, Any], path: str | Path) -> dict[str, np.ndarray]:
    """Check the keys and shapes smplx needs; returns float/int numpy arrays.

    Raises:
        ValueError: a missing key, a wrong shape or non-finite values (the message names the file and key).
    """
    out: dict[str, np.ndarray] = {}
    for key, shape in MODEL_SHAPES.items():
        if key not in arrays:
            raise ValueError(f"{path}: missing key '{key}' (a MANO model needs {', '.join(MODEL_SHAPES)})")
        dtype = np.int64 if key in ("f", "kintree_table") else np.float64
        try:
            a = np.asarray(arrays[key], dtype=dtype)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{path}: key '{key}' is not numeric: {e}") from None
        if a.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, a.shape, strict=False)):
            want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
            raise ValueError(f"{path}: key '{key}' has shape {a.shape}, expected {want}")
        if dtype == np.float64 and not np.isfinite(a).all():
            raise ValueError(f"{path}: key '{key}' holds NaN or infinite values")
        out[key] = a
    if out["shapedirs"].shape[2] < NUM_BETAS:
        raise ValueError(f"{path}: key 'shapedirs' has {out['shapedirs'].shape[2]} shape components, need >= 10")
    return out


@lru_cache(maxsize=8)
def _load_arrays_cached(path: str, mtime: float) -> tuple[dict[str, np.ndarray], str]:
    raw, kind = read_mano_file(path)
    return validate_mano_arrays(raw, path), kind


def load_mano_arrays(side: str, model_dir: str | Path | None = None) -> tuple[dict[str, np.ndarray], Path, str]:
    """Find, read and validate the MANO model of ``side`` (cached per file).

    Returns:
        ``(arrays, path, kind)``; logs which file and kind was found.
    """
    path = find_mano_file(side, model_dir)
    arrays, kind = _load_arrays_cached(str(path), path.stat().st_mtime)
    log.info("MANO %s model: %s (%s)", side, path, kind)
    return arrays, path, kind


# --------------------------------------------------------------------------------------------- forward kinematics
@dataclass
class ManoOutput:
    """Posed MANO hand.

    Attributes:
        joints: ``(T, 21, 3)`` keypoints in the project's OpenPose order (m).
        wrist_quat: ``(T, 4)`` wrist (joint 0) world orientation, wxyz (the ``global_orient`` rotation).
        joints16: ``(T, 16, 3)`` MANO native joints (m).
        vertices: ``(T, 778, 3)`` mesh vertices (m), when requested.
    """

    joints: torch.Tensor
    wrist_quat: torch.Tensor
    joints16: torch.Tensor
    vertices: torch.Tensor | None = None


def quat_pose_to_axis_angle(quats: torch.Tensor) -> torch.Tensor:
    """Axis-angle ``(..., 3)`` from (not necessarily unit) wxyz quaternions ``(..., 4)`` (manotorch ``quat``)."""
    q = torch.as_tensor(quats, dtype=torch.float64)
    return quat_to_rotvec(q / q.norm(dim=-1, keepdim=True).clamp_min(1e-12))


class ManoModel:
    """One side of MANO as an ``smplx.MANO`` layer, returning the 21 OpenPose-order keypoints.

    Args:
        side: ``right`` or ``left``.
        model_dir: folder of the model files (see :func:`find_mano_file`).
        use_pca: hand pose given as PCA coefficients (GRAB: 24 components).
        num_pca_comps: number of PCA coefficients when ``use_pca``.
        flat_hand_mean: ``True``: pose 0 is the flat hand (GRAB, OakInk-V2/manotorch ``flat_hand_mean=True``);
            ``False``: the pose is relative to MANO's ``hands_mean`` (ARCTIC).
        v_template: ``(778, 3)`` subject-specific template replacing the model's (GRAB ``vtemp``), metres.
        dtype: floating point type of the computation.
    """

    def __init__(
        self,
        side: str,
        model_dir: str | Path | None = None,
        *,
        use_pca: bool = False,
        num_pca_comps: int = 45,
        flat_hand_mean: bool = True,
        v_template: np.ndarray | None = None,
        dtype: torch.dtype = torch.float64,
    ):
        import smplx
        from smplx.utils import Struct

        arrays, self.path, self.kind = load_mano_arrays(side, model_dir)
        if v_template is not None:
            v_template = np.asarray(v_template, dtype=np.float64)
            if v_template.shape != (NUM_VERTICES, 3):
                raise ValueError(f"v_template must have shape (778, 3), got {v_template.shape}")
        if use_pca and not 1 <= num_pca_comps <= 45:
            raise ValueError(f"num_pca_comps must be in [1, 45], got {num_pca_comps}")
        self.side = side
        self.use_pca = bool(use_pca) and num_pca_comps < 45
        self.num_pca_comps = int(num_pca_comps) if self.use_pca else 45
        self.flat_hand_mean = flat_hand_mean
        self.dtype = dtype
        with contextlib.redirect_stdout(io.StringIO()):  # smplx prints a warning about 10 shape components
            self.layer = smplx.MANO(
                model_path=str(self.path),
                is_rhand=side == "right",
                data_struct=Struct(**arrays),
                use_pca=self.use_pca,
                num_pca_comps=self.num_pca_comps,
                flat_hand_mean=flat_hand_mean,
                v_template=v_template,
                num_betas=NUM_BETAS,
                create_global_orient=False,
                create_hand_pose=False,
                create_betas=False,
                create_transl=False,
                dtype=dtype,
            )
        self.layer.requires_grad_(False)
        self._tips = torch.tensor(TIP_VERTICES, dtype=torch.long)
        self._order = torch.tensor(MANO_TO_OPENPOSE, dtype=torch.long)

    @property
    def pose_dim(self) -> int:
        """Length of one frame's hand pose: PCA coefficients or 45 axis-angle values."""
        return self.num_pca_comps if self.use_pca else 45

    def rest_joints(self, betas: torch.Tensor | None = None) -> torch.Tensor:
        """``(16, 3)`` MANO joints of the (shaped) template at zero pose, ``J_regressor @ v_shaped`` (m)."""
        v = self.layer.v_template
        if betas is not None:
            b = torch.as_tensor(betas, dtype=self.dtype).reshape(-1)[:NUM_BETAS]
            v = v + torch.einsum("l,vcl->vc", b, self.layer.shapedirs)
        return self.layer.J_regressor @ v

    def forward(
        self,
        global_orient: torch.Tensor,
        hand_pose: torch.Tensor,
        betas: torch.Tensor | None = None,
        transl: torch.Tensor | None = None,
        *,
        center_wrist: bool = False,
        return_vertices: bool = False,
        chunk: int = 1024,
    ) -> ManoOutput:
        """Batched MANO forward kinematics.

        Args:
            global_orient: ``(T, 3)`` wrist rotation, axis-angle (rad).
            hand_pose: ``(T, pose_dim)`` finger pose (axis-angle, or PCA coefficients when ``use_pca``).
            betas: ``(10,)`` or ``(T, 10)`` shape; default zeros (extra components are ignored).
            transl: ``(T, 3)`` translation (m); default zeros.
            center_wrist: subtract the posed joint 0 before adding ``transl`` (manotorch ``center_idx=0``,
                OakInk-V2), so that the wrist keypoint equals ``transl``.
            return_vertices: also return the ``(T, 778, 3)`` mesh.
            chunk: frames per smplx call (memory bound).

        Returns:
            :class:`ManoOutput`; keypoint 0 is MANO joint 0 (``J_regressor`` row 0 of the shaped template, rotated
            about itself, plus ``transl``).
        """
        go = torch.as_tensor(global_orient, dtype=self.dtype)
        hp = torch.as_tensor(hand_pose, dtype=self.dtype)
        T = go.shape[0]
        if go.shape != (T, 3):
            raise ValueError(f"global_orient must have shape (T, 3), got {tuple(go.shape)}")
        if hp.shape != (T, self.pose_dim):
            raise ValueError(f"hand_pose must have shape ({T}, {self.pose_dim}), got {tuple(hp.shape)}")
        if betas is None:
            b = torch.zeros(T, NUM_BETAS, dtype=self.dtype)
        else:
            b = torch.as_tensor(betas, dtype=self.dtype)
            b = b.reshape(1, -1).expand(T, -1) if b.dim() == 1 else b
            if b.shape[0] != T or b.shape[1] < NUM_BETAS:
                raise ValueError(f"betas must have shape (10,) or ({T}, 10), got {tuple(b.shape)}")
            b = b[:, :NUM_BETAS]
        tr = torch.zeros(T, 3, dtype=self.dtype) if transl is None else torch.as_tensor(transl, dtype=self.dtype)
        if tr.shape != (T, 3):
            raise ValueError(f"transl must have shape ({T}, 3), got {tuple(tr.shape)}")
        joints, tips, verts = [], [], []
        with torch.no_grad():
            for s in range(0, T, chunk):
                out = self.layer(
                    betas=b[s : s + chunk].contiguous(),
                    global_orient=go[s : s + chunk],
                    hand_pose=hp[s : s + chunk],
                    transl=torch.zeros_like(tr[s : s + chunk]),
                )
                j16 = out.joints[:, :NUM_JOINTS]
                shift = tr[s : s + chunk, None] - (j16[:, :1] if center_wrist else 0.0)
                joints.append(j16 + shift)
                tips.append(out.vertices[:, self._tips] + shift)
                if return_vertices:
                    verts.append(out.vertices + shift)
        j16 = torch.cat(joints) if joints else torch.zeros(0, NUM_JOINTS, 3, dtype=self.dtype)
        tip = torch.cat(tips) if tips else torch.zeros(0, len(TIP_VERTICES), 3, dtype=self.dtype)
        vertices = None
        if return_vertices:
            vertices = torch.cat(verts) if verts else torch.zeros(0, NUM_VERTICES, 3, dtype=self.dtype)
        j21 = torch.cat([j16, tip], dim=1)[:, self._order]
        return ManoOutput(joints=j21, wrist_quat=rotvec_to_quat(go), joints16=j16, vertices=vertices)

    __call__ = forward


# --------------------------------------------------------------------------------------------- loader helpers
def unwrap(value: Any) -> Any:
    """The object inside a 0-d array (``np.savez`` of dicts or strings, ``np.save`` of a dict), else ``value``."""
    if isinstance(value, np.ndarray) and value.shape == ():
        return value.item()
    return value


def get_key(container: Any, key: str, file: str | Path, where: str = "") -> Any:
    """``container[key]`` (0-d object arrays unwrapped).

    Raises:
        ValueError: the key is missing (the message names the file and the dotted key path).
    """
    container = unwrap(container)
    try:
        return unwrap(container[key])
    except (KeyError, IndexError, TypeError, ValueError):
        raise ValueError(f"{file}: missing key '{where}{key}'") from None


def as_array(
    value: Any, file: str | Path, key: str, shape: tuple[int | None, ...] | None = None, dtype=np.float64
) -> np.ndarray:
    """A finite numpy array of ``shape`` (``None`` entries: any size) from ``value`` (numpy, torch, list).

    Raises:
        ValueError: not numeric, wrong shape, or NaN/inf values (the message names the file and key).
    """
    value = unwrap(value)
    if isinstance(value, torch.Tensor):
        value = value.detach().cpu().numpy()
    try:
        a = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{file}: key '{key}' is not numeric: {e}") from None
    if shape is not None and (
        a.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, a.shape, strict=False))
    ):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{file}: key '{key}' has shape {a.shape}, expected {want}")
    if np.issubdtype(a.dtype, np.floating) and not np.isfinite(a).all():
        raise ValueError(f"{file}: key '{key}' holds NaN or infinite values")
    return a


def rotvec_matrix(r: np.ndarray) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` from axis-angle ``(..., 3)`` (float64 numpy)."""
    return quat_to_matrix(rotvec_to_quat(torch.as_tensor(r, dtype=torch.float64))).numpy()


#: world rotation taking the dataset's up axis to +z; y-up uses Rz(-90 deg) Rx(90 deg) like the official code
UP_ROTATIONS: dict[str, np.ndarray] = {
    "z": np.eye(3),
    "-z": np.diag([1.0, -1.0, -1.0]),
    "y": np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
    "-y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
    "x": np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),
    "-x": np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
}


def up_rotation(axis: str) -> np.ndarray:
    """The ``(3, 3)`` world rotation taking the dataset's ``axis`` (``z``, ``-y``, ...) to +z.

    Raises:
        ValueError: an unknown axis name.
    """
    if axis not in UP_ROTATIONS:
        raise ValueError(f"up axis must be one of {sorted(UP_ROTATIONS)}, got {axis!r}")
    return UP_ROTATIONS[axis]


def up_axis_from_body(body_rot: np.ndarray, min_alignment: float = 0.8) -> str | None:
    """The world axis the SMPL(-X) body's +y (its canonical up) points along, averaged over frames.

    Args:
        body_rot: ``(T, 3, 3)`` body root rotations (``global_orient``).
        min_alignment: the mean up vector must be this close (cosine) to a signed world axis.

    Returns:
        ``"z"``, ``"-y"``, ... or ``None`` when no axis is clear (e.g. a lying subject).
    """
    if len(body_rot) == 0:
        return None
    up = np.asarray(body_rot)[:, :, 1].mean(0)
    n = np.linalg.norm(up)
    if n < 1e-6:
        return None
    up = up / n
    i = int(np.argmax(np.abs(up)))
    if abs(up[i]) < min_alignment:
        return None
    return ("" if up[i] > 0 else "-") + "xyz"[i]


def lowest_point(vertices: np.ndarray, rot: np.ndarray, pos: np.ndarray, chunk: int = 512) -> float:
    """Lowest ``z`` of a rigid point set over a trajectory: ``min_t min_v (R_t v + p_t)_z`` (m).

    Only the convex hull's vertices can be lowest, so the others are skipped.

    Args:
        vertices: ``(N, 3)`` points in the object frame (m).
        rot: ``(T, 3, 3)`` object-to-world rotations.
        pos: ``(T, 3)`` object positions (m).
        chunk: frames per step (memory bound).
    """
    from scipy.spatial import ConvexHull, QhullError

    v = np.asarray(vertices, dtype=np.float64)
    if len(v) > 4:
        try:
            v = v[ConvexHull(v).vertices]
        except (QhullError, ValueError):  # flat or degenerate point sets: use them all
            pass
    rz, pz = np.asarray(rot)[:, 2, :], np.asarray(pos)[:, 2]
    low = np.inf
    for s in range(0, len(rz), chunk):
        low = min(low, float((rz[s : s + chunk] @ v.T + pz[s : s + chunk, None]).min()))
    return low


def sequence_selected(name: str, patterns: list[str] | tuple[str, ...] | None) -> bool:
    """Whether sequence ``name`` (e.g. ``s1/mug_drink_1``) matches any name/glob pattern (none: all).

    A pattern matches the full name or its last component.
    """
    if not patterns:
        return True
    short = name.rsplit("/", 1)[-1]
    return any(fnmatch.fnmatchcase(name, p) or fnmatch.fnmatchcase(short, p) for p in patterns)


def config_value(cfg: Any, name: str, default: Any = None) -> Any:
    """``cfg.name`` for dataclasses, OmegaConf configs and dicts, else ``default``."""
    if isinstance(cfg, dict):
        return cfg.get(name, default)
    try:
        value = getattr(cfg, name)
    except AttributeError:  # OmegaConf's missing-key error derives from AttributeError
        return default
    return default if value is None else value


def resolve_file(ref: str | Path, bases: list[Path], by_name: bool = True) -> Path | None:
    """Find a file the dataset refers to by a (usually relative) path.

    Tries ``ref`` itself, then ``base / ref`` and every trailing part of ``ref`` under each base, then (with
    ``by_name``) ``base / basename``.
    """
    ref = Path(str(ref))
    if ref.is_file():
        return ref
    parts = ref.parts[1:] if ref.is_absolute() else ref.parts
    for base in bases:
        for i in range(len(parts)):
            cand = Path(base, *parts[i:])
            if cand.is_file():
                return cand
    if by_name:
        for base in bases:
            cand = Path(base) / ref.name
            if cand.is_file():
                return cand
    return None


@dataclass
class RawHand:
    """A hand track in the dataset's world frame, before the z-up rotation and the table shift.

    Attributes:
        side: ``right`` or ``left``.
        joints: ``(T, 21, 3)`` keypoints, OpenPose order (m).
        wrist_rot: ``(T, 3, 3)`` wrist (MANO joint 0) world rotation.
    """

    side: str
    joints: np.ndarray
    wrist_rot: np.ndarray


@dataclass
class RawObject:
    """An object track in the dataset's world frame (column-vector convention: ``x_world = rot @ x + pos``).

    Attributes:
        name: object id.
        pos: ``(T, 3)`` m.
        rot: ``(T, 3, 3)`` object-to-world rotations.
        mesh_path: mesh in the object frame (m).
        articulation: ``(T,)`` rad or None.
        part_mesh_path: an articulated object's part mesh (base frame at joint value 0, m), else empty.
        joint: its joint (:func:`maniptrans.data.articulated.joint_json`), else empty.
    """

    name: str
    pos: np.ndarray
    rot: np.ndarray
    mesh_path: str
    articulation: np.ndarray | None = None
    part_mesh_path: str = ""
    joint: str = ""


def rotate_world(W: np.ndarray, hands: list[RawHand], objects: list[RawObject]) -> None:
    """Apply the world rotation ``W`` ``(3, 3)`` (e.g. :data:`UP_ROTATIONS`) to every track, in place."""
    for h in hands:
        h.joints = h.joints @ W.T
        h.wrist_rot = W @ h.wrist_rot
    for o in objects:
        o.pos = o.pos @ W.T
        o.rot = W @ o.rot


def build_sequence(hands: list[RawHand], objects: list[RawObject], fps: float, table_z: float, **meta) -> Sequence:
    """Shift every height by ``-table_z`` (table top to z = 0) and assemble the :class:`Sequence`.

    Args:
        hands: tracks in the final (z-up) world frame.
        objects: tracks in the final (z-up) world frame.
        fps: native frame rate.
        table_z: the table top height in that frame (m).
        **meta: ``name``, ``source``, ``description`` of the sequence.
    """
    shift = np.array([0.0, 0.0, table_z])

    def t(a):
        return torch.as_tensor(np.ascontiguousarray(a), dtype=torch.float64)

    out_hands = {h.side: make_hand(t(h.joints - shift), matrix_to_quat(t(h.wrist_rot)), fps, h.side) for h in hands}
    out_objects = {
        o.name: make_object(
            t(o.pos - shift),
            matrix_to_quat(t(o.rot)),
            fps,
            mesh_path=o.mesh_path,
            name=o.name,
            articulation=None if o.articulation is None else t(o.articulation),
            part_mesh_path=o.part_mesh_path,
            joint=o.joint,
        )
        for o in objects
    }
    return make_sequence(out_hands, out_objects, fps=float(fps), **meta)
