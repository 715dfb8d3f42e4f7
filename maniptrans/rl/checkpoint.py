"""Checkpoints: policy, critic, normalisers, optimiser, PPO state and config, written atomically."""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any

import torch

from maniptrans.atomic import temp_path

_log = logging.getLogger(__name__)
#: the best periodically evaluated policy of a run (``stage.keep_best``); not among :func:`checkpoints`
BEST_CHECKPOINT = "best.pt"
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


def checkpoints(directory: str | Path) -> list[Path]:
    """The checkpoints in ``directory``, oldest iteration first (empty when there is none)."""
    directory = Path(directory)
    if not directory.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in directory.iterdir() if (m := PATTERN.search(p.name))]
    return [p for _, p in sorted(found)]


def latest_checkpoint(directory: str | Path) -> Path | None:
    """The checkpoint with the highest iteration in ``directory``, or None."""
    found = checkpoints(directory)
    return found[-1] if found else None


def readable_checkpoint(directory: str | Path) -> tuple[Path, dict[str, Any]] | None:
    """The newest checkpoint in ``directory`` that loads, with its payload; a damaged newer one (a kill during a
    write that bypassed the atomic rename, a full disk) is skipped with a warning."""
    for path in reversed(checkpoints(directory)):
        try:
            return path, load_checkpoint(path)
        except Exception as e:  # torch raises several kinds on a truncated zip
            _log.warning(
                "checkpoint %s is unreadable (%s: %s); falling back to the previous one", path, type(e).__name__, e
            )
    return None
