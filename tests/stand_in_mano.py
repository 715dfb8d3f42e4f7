"""A structurally valid stand-in for the licensed MANO model, for tests (no real MANO data here).

The right hand is a made-up 16-joint skeleton in MANO's canonical frame (fingers along -x, thumb towards +z, palm
facing -y). Each joint owns a cluster of vertices centred exactly on it, and ``J_regressor`` averages that
cluster, so the regressed rest joints equal the skeleton. Tip vertices (745, 317, 444, 556, 673) sit beyond the
distal joints and follow them rigidly (one-hot skinning weights). Shape component 0 scales the hand about the
wrist by 5 %; the other components and the pose correctives are small random fields. The left hand is the
mirror image (x -> -x). ``fk16`` is an independent (scipy) forward kinematics of the 16 joints to check against.
"""

from __future__ import annotations

import contextlib
import pickle
import sys
import types
from pathlib import Path

import numpy as np
import scipy.sparse
from scipy.spatial.transform import Rotation

PARENTS = np.array([-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14])
TIPS = {"thumb": (745, 15), "index": (317, 3), "middle": (444, 6), "ring": (556, 12), "pinky": (673, 9)}
MANO_TO_OPENPOSE = [0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20]


def _skeleton() -> tuple[np.ndarray, np.ndarray]:
    """``(16, 3)`` rest joints and ``(5, 3)`` tip points (thumb..pinky) of the right hand (m)."""
    J = np.zeros((16, 3))
    J[0] = [0.090, 0.005, 0.005]
    tips = np.zeros((5, 3))
    # (first joint, MCP position, three segment vectors: MCP->PIP, PIP->DIP, DIP->tip)
    fingers = {
        "index": (1, [0.005, 0.000, 0.027], [[-0.030, 0.0, 0.002], [-0.022, 0.0, 0.001], [-0.020, 0.0, 0.0]]),
        "middle": (4, [0.000, 0.004, 0.003], [[-0.032, 0.0, 0.0], [-0.024, 0.0, 0.0], [-0.022, 0.0, 0.0]]),
        "pinky": (7, [0.025, -0.003, -0.037], [[-0.018, 0.0, -0.004], [-0.016, 0.0, -0.002], [-0.018, 0.0, 0.0]]),
        "ring": (10, [0.012, 0.002, -0.020], [[-0.028, 0.0, -0.003], [-0.022, 0.0, -0.001], [-0.020, 0.0, 0.0]]),
        "thumb": (
            13,
            [0.070, -0.010, 0.032],
            [[-0.02, -0.002, 0.023], [-0.022, -0.004, 0.015], [-0.02, -0.004, 0.012]],
        ),
    }
    order = ["thumb", "index", "middle", "ring", "pinky"]
    for name, (j, mcp, segs) in fingers.items():
        J[j] = mcp
        J[j + 1] = J[j] + segs[0]
        J[j + 2] = J[j + 1] + segs[1]
        tips[order.index(name)] = J[j + 2] + segs[2]
    return J, tips


def make_stand_in(side: str = "right", seed: int = 0) -> dict[str, np.ndarray]:
    """The model dict with MANO's keys and shapes (``J_regressor`` as a scipy CSC matrix, like MANO's)."""
    rng = np.random.default_rng(seed)
    J, tips = _skeleton()
    V = 778
    owner = np.arange(V) % 16
    tip_ids = {v: j for v, j in TIPS.values()}
    for v, j in tip_ids.items():
        owner[v] = j
    v_template = np.zeros((V, 3))
    J_reg = np.zeros((16, V))
    for j in range(16):
        members = [v for v in np.flatnonzero(owner == j) if v not in tip_ids]
        off = rng.normal(scale=0.006, size=(len(members), 3))
        off -= off.mean(0)  # the cluster's mean is exactly the joint
        v_template[members] = J[j] + off
        J_reg[j, members] = 1.0 / len(members)
    for k, (v, _) in enumerate(TIPS.values()):  # TIPS is ordered thumb..pinky like ``tips``
        v_template[v] = tips[k]
    weights = np.zeros((V, 16))
    weights[np.arange(V), owner] = 1.0
    shapedirs = rng.normal(scale=1e-3, size=(V, 3, 10))
    shapedirs[:, :, 0] = 0.05 * (v_template - J[0])
    posedirs = rng.normal(scale=1e-4, size=(V, 3, 135))
    hands_components = np.linalg.qr(rng.normal(size=(45, 45)))[0]
    hands_mean = rng.normal(scale=0.2, size=45)
    faces = (np.arange(1538)[:, None] + np.array([0, 1, 2])[None]) % V
    kintree = np.stack([np.where(PARENTS < 0, 4294967295, PARENTS), np.arange(16)]).astype(np.int64)
    model = {
        "v_template": v_template,
        "shapedirs": shapedirs,
        "posedirs": posedirs,
        "J_regressor": J_reg,
        "weights": weights,
        "kintree_table": kintree,
        "f": faces.astype(np.uint32),
        "hands_components": hands_components,
        "hands_mean": hands_mean,
        "J": J.copy(),
        "bs_style": "lbs",
        "bs_type": "lrotmin",
    }
    if side == "left":
        flip = np.array([-1.0, 1.0, 1.0])
        model["v_template"] = v_template * flip
        model["J"] = J * flip
        model["shapedirs"] = shapedirs * flip[None, :, None]
        model["posedirs"] = posedirs * flip[None, :, None]
        aa_flip = np.tile([1.0, -1.0, -1.0], 15)  # a reflected rotation vector: (a, b, c) -> (a, -b, -c)
        model["hands_components"] = hands_components * aa_flip[None]
        model["hands_mean"] = hands_mean * aa_flip
        model["f"] = model["f"][:, ::-1].copy()
    model["J_regressor"] = scipy.sparse.csc_matrix(model["J_regressor"])
    return model


def rest_joints(model: dict) -> np.ndarray:
    """``(16, 3)`` rest joints ``J_regressor @ v_template``."""
    return np.asarray(model["J_regressor"] @ model["v_template"])


def fk16(rest: np.ndarray, rotvecs: np.ndarray, transl: np.ndarray | None = None) -> np.ndarray:
    """``(T, 16, 3)`` posed joints from rest joints ``(16, 3)`` and per-joint axis-angle ``(T, 16, 3)``.

    Joint 0 rotates about itself (LBS convention); ``transl`` ``(T, 3)`` is added.
    """
    T = rotvecs.shape[0]
    G = [None] * 16
    P = np.zeros((T, 16, 3))
    for j in range(16):
        R = Rotation.from_rotvec(rotvecs[:, j]).as_matrix()
        p = PARENTS[j]
        if p < 0:
            G[j], P[:, j] = R, rest[0]
        else:
            G[j] = G[p] @ R
            P[:, j] = P[:, p] + np.einsum("tij,j->ti", G[p], rest[j] - rest[p])
    return P + (0.0 if transl is None else transl[:, None])


def write_clean_pickle(folder: Path, side: str = "right", model: dict | None = None) -> Path:
    """``MANO_<SIDE>.pkl`` with numpy arrays (smplx ``clean_ch`` style)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"MANO_{side.upper()}.pkl"
    with open(path, "wb") as f:
        pickle.dump(model if model is not None else make_stand_in(side), f, protocol=2)
    return path


def write_npz(folder: Path, side: str = "right") -> Path:
    """``MANO_<SIDE>.npz`` (dense ``J_regressor``)."""
    folder.mkdir(parents=True, exist_ok=True)
    model = make_stand_in(side)
    model["J_regressor"] = model["J_regressor"].toarray()
    path = folder / f"MANO_{side.upper()}.npz"
    np.savez(path, **model)
    return path


@contextlib.contextmanager
def fake_chumpy():
    """Install a tiny fake ``chumpy`` package (``chumpy.ch.Ch``, ``chumpy.reordering.Select``) in sys.modules."""
    pkg, ch, reordering = (types.ModuleType(n) for n in ("chumpy", "chumpy.ch", "chumpy.reordering"))

    class Ch:  # the value lives in ``x``, like chumpy's
        def __init__(self, x):
            self.x = np.asarray(x)
            self._cache = {"drs": {}}
            self._depends_on_deps = {}

    class Select:  # value = a.ravel()[idxs].reshape(preferred_shape)
        def __init__(self, a, idxs, preferred_shape):
            self.a, self.idxs, self.preferred_shape = a, idxs, preferred_shape
            self._cache = {}

    for cls, mod in ((Ch, ch), (Select, reordering)):
        cls.__module__, cls.__qualname__ = mod.__name__, cls.__name__
        setattr(mod, cls.__name__, cls)
    pkg.ch, pkg.reordering = ch, reordering
    saved = {n: sys.modules.get(n) for n in ("chumpy", "chumpy.ch", "chumpy.reordering")}
    sys.modules.update({"chumpy": pkg, "chumpy.ch": ch, "chumpy.reordering": reordering})
    try:
        yield types.SimpleNamespace(Ch=Ch, Select=Select)
    finally:
        for n, m in saved.items():
            if m is None:
                sys.modules.pop(n, None)
            else:
                sys.modules[n] = m


def write_chumpy_pickle(folder: Path, side: str = "right") -> Path:
    """An 'original' ``MANO_<SIDE>.pkl``: chumpy ``Ch`` arrays and a ``Select`` shapedirs, protocol 2.

    Like the real file, ``shapedirs`` is a ``Select`` that picks 10 of 20 stored shape components.
    """
    folder.mkdir(parents=True, exist_ok=True)
    model = make_stand_in(side)
    with fake_chumpy() as chumpy:
        sd = model["shapedirs"]
        full = np.concatenate([sd, np.full_like(sd, 7.0)], axis=2)  # (778, 3, 20): 10 real + 10 decoys
        idxs = np.arange(full.size).reshape(full.shape)[:, :, :10].ravel()
        model["shapedirs"] = chumpy.Select(chumpy.Ch(full), idxs, (778, 3, 10))
        for key in ("v_template", "weights", "J", "hands_components", "hands_mean", "posedirs"):
            model[key] = chumpy.Ch(model[key])
        path = folder / f"MANO_{side.upper()}.pkl"
        with open(path, "wb") as f:
            pickle.dump(model, f, protocol=2)
    return path
