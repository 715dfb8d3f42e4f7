"""Disk cache of retargeting results: one ``.npz`` per (sequence, embodiment, side, settings)."""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from maniptrans.data.objects import cache_dir
from maniptrans.embodiments import Hand
from maniptrans.retarget.settings import RetargetSettings

#: bump when the optimiser changes in a way that changes its results
CACHE_VERSION = "retarget-1"


def _array_bytes(x: torch.Tensor) -> bytes:
    a = np.ascontiguousarray(x.detach().cpu().numpy())
    return f"{a.dtype.str}{a.shape}".encode() + a.tobytes()


def embodiment_fingerprint(hand: Hand) -> bytes:
    """The hand's declaration and model: the resolved embodiment config (YAML), the side and its URDF bytes."""
    cfg = OmegaConf.to_yaml(hand.cfg, resolve=True) if OmegaConf.is_config(hand.cfg) else repr(hand.cfg)
    return b"\0".join([cfg.encode(), hand.side.encode(), hand.urdf_path.read_bytes()])


def cache_key(
    hand: Hand,
    joints: torch.Tensor,
    wrist_pos: torch.Tensor,
    wrist_quat: torch.Tensor,
    settings: RetargetSettings,
    extra: bytes = b"",
) -> str:
    """SHA-256 (hex) of the hand arrays, the embodiment (config + URDF), the settings and ``extra`` (the object
    clearance term's digest, when there is one).

    Args:
        hand: the robot hand.
        joints: ``(T, 21, 3)`` human keypoints (m).
        wrist_pos: ``(T, 3)`` human wrist position (m).
        wrist_quat: ``(T, 4)`` human wrist orientation (wxyz).
        settings: optimiser settings.
        extra: more bytes to hash (empty: none, the key of earlier releases).

    """
    h = hashlib.sha256(CACHE_VERSION.encode())
    for part in (
        _array_bytes(joints),
        _array_bytes(wrist_pos),
        _array_bytes(wrist_quat),
        embodiment_fingerprint(hand),
        json.dumps(settings.to_dict(), sort_keys=True).encode(),
        *([extra] if extra else []),
    ):
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()


def retarget_cache_dir(root: str | Path | None = None) -> Path:
    """The cache folder: ``root`` or ``cache_dir() / "retarget"``."""
    return Path(root) if root is not None else cache_dir() / "retarget"


def cache_path(key: str, sequence: str, embodiment: str, side: str, root: str | Path | None = None) -> Path:
    """File of one cached result: ``<dir>/<sequence>-<embodiment>-<side>-<key[:24]>.npz`` (names made safe)."""
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{sequence}-{embodiment}-{side}")[:120]
    return retarget_cache_dir(root) / f"{safe}-{key[:24]}.npz"
