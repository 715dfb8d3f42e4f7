"""Loader ``keypoints``: 21-keypoint hand tracks (OpenPose/MediaPipe or MANO order) from .npy/.pkl/.npz files.

Tracks carry no wrist orientation: it is estimated from the palm keypoints
(:func:`maniptrans.data.preprocess.wrist_frame_from_keypoints`). Tracks without global motion (wrist at the origin
in every frame, as MediaPipe world landmarks) are lifted ``wrist_height`` above the table.
"""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import torch

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders.files import select_files
from maniptrans.data.plausibility import hand_length_problem
from maniptrans.data.preprocess import make_hand, wrist_frame_from_keypoints
from maniptrans.data.schema import Sequence, make_sequence

#: MANO order (16 joints + tips thumb, index, middle, ring, pinky) -> OpenPose order (REFERENCE.md section 1)
MANO_TO_OPENPOSE = [0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20]
ORDERS = {"openpose": None, "mediapipe": None, "mano": MANO_TO_OPENPOSE}


def read_track(path: Path, key: str | None = None) -> np.ndarray:
    """The ``(T, 21, 3)`` array stored in a .npy, .npz or .pkl file.

    Raises:
        ValueError: unreadable file, missing key, or not a ``(T, 21, 3)`` array; the message names the file.
    """
    try:
        if path.suffix == ".npy":
            arr = np.load(path, allow_pickle=False)
        elif path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                arr = _pick(dict(z), key, path)
        elif path.suffix == ".pkl":
            with open(path, "rb") as fh:
                obj = pickle.load(fh)
            arr = _pick(obj, key, path) if isinstance(obj, dict) else obj
            arr = np.stack([np.asarray(a, dtype=np.float64) for a in arr]) if isinstance(arr, list | tuple) else arr
        else:
            raise ValueError(f"unsupported file type {path.suffix!r} (expected .npy, .npz or .pkl)")
    except (OSError, pickle.UnpicklingError, EOFError) as e:
        raise ValueError(f"{path}: cannot be read ({e})") from None
    except ValueError as e:
        if str(e).startswith(str(path)):
            raise
        raise ValueError(f"{path}: {e}") from None
    arr = np.asarray(arr, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[1:] != (21, 3):
        raise ValueError(f"{path}: expected a (T, 21, 3) keypoint array, got shape {arr.shape}")
    if arr.shape[0] < 2:
        raise ValueError(f"{path}: the keypoint track has {arr.shape[0]} frames; expected at least 2")
    if not np.isfinite(arr).all():
        bad = np.unique(np.nonzero(~np.isfinite(arr))[0])
        raise ValueError(f"{path}: NaN or inf keypoints in {len(bad)} frames (first: {bad[:5].tolist()})")
    return arr


def _pick(d: dict, key: str | None, path: Path):
    if key is not None:
        if key not in d:
            raise ValueError(f"{path}: missing key {key!r} (keys: {sorted(d)})")
        return d[key]
    arrays = {k: v for k, v in d.items() if np.asarray(v).ndim == 3} if d else {}
    if "joints" in d:
        return d["joints"]
    if len(arrays) == 1:
        return next(iter(arrays.values()))
    raise ValueError(f"{path}: several arrays ({sorted(d)}); set data.key to the keypoint array")


def track_to_sequence(arr: np.ndarray, cfg: KeypointsDataConfig, name: str, source: str) -> Sequence:
    """A one-hand :class:`Sequence` from a ``(T, 21, 3)`` track (reordered, scaled, wrist orientation estimated)."""
    if cfg.order not in ORDERS:
        raise ValueError(f"{source}: unknown keypoint order {cfg.order!r} (data.order); expected {sorted(ORDERS)}")
    if cfg.side not in ("right", "left"):
        raise ValueError(f"{source}: data.side must be 'right' or 'left', got {cfg.side!r}")
    order = ORDERS[cfg.order]
    joints = torch.as_tensor(arr if order is None else arr[:, order], dtype=torch.float32) * cfg.scale
    if problem := hand_length_problem(joints.numpy(), "data.scale", cfg.scale):
        raise ValueError(f"{source.removeprefix('keypoints:')}: {problem}")
    if joints[:, 0].abs().max() < 1e-6:  # no global motion: lift the wrist above the table
        joints = joints + torch.tensor([0.0, 0.0, cfg.wrist_height])
    quat = wrist_frame_from_keypoints(joints, cfg.side)
    hand = make_hand(joints, quat, cfg.fps, cfg.side, cfg.preprocess.velocity_window)
    return make_sequence(
        {cfg.side: hand},
        name=name,
        fps=cfg.fps,
        source=source,
        description=f"{cfg.side} hand keypoint track ({cfg.order} order)",
    )


def load_keypoints(cfg: KeypointsDataConfig) -> list[Sequence]:
    """Load every track file under ``cfg.path`` (filtered by ``cfg.sequences``)."""
    files = select_files(cfg.path, cfg.sequences, ("*.npy", "*.npz", "*.pkl"), "data.path")
    return [track_to_sequence(read_track(f, cfg.key), cfg, f.stem, f"keypoints:{f}") for f in files]
