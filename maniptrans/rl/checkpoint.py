"""Checkpoints: policy, critic, normalisers, optimiser, PPO state and config, written atomically."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import torch

from maniptrans.atomic import temp_path

PATTERN = re.compile(r"ckpt_(\d+)\.pt$")


def save_checkpoint(path: str | Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` with ``torch.save`` to a temporary name, then rename (never half-written)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path)
    torch.save(payload, tmp)
    tmp.replace(path)
    return path


def load_checkpoint(path: str | Path) -> dict[str, Any]:
    """Read a checkpoint (CPU tensors).

    Raises:
        FileNotFoundError: the file does not exist.
        ValueError: it is not a maniptrans checkpoint (the message names the file).
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"checkpoint {path} does not exist")
    payload = torch.load(path, map_location="cpu", weights_only=False)
    if not isinstance(payload, dict) or payload.get("format") != "maniptrans-checkpoint":
        raise ValueError(f"{path}: not a maniptrans checkpoint")
    return payload


def latest_checkpoint(directory: str | Path) -> Path | None:
    """The checkpoint with the highest iteration in ``directory``, or None."""
    directory = Path(directory)
    if not directory.is_dir():
        return None
    found = [(int(m.group(1)), p) for p in directory.iterdir() if (m := PATTERN.search(p.name))]
    return max(found)[1] if found else None
