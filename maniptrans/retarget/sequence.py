"""Retarget whole sequences (one or two hands), with the disk cache."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import torch

from maniptrans.data.schema import HandTrajectory, Sequence
from maniptrans.embodiments import Embodiment, Hand, load_embodiment
from maniptrans.retarget.cache import cache_key, cache_path
from maniptrans.retarget.clearance import ObjectClearance, object_clearance
from maniptrans.retarget.ik import retarget_keypoints
from maniptrans.retarget.result import RetargetResult
from maniptrans.retarget.settings import RetargetSettings

_log = logging.getLogger(__name__)


def retarget_hand(
    hand: Hand,
    traj: HandTrajectory,
    settings: RetargetSettings | None = None,
    *,
    embodiment: str = "",
    sequence: str = "sequence",
    cache: bool = True,
    cache_root: str | Path | None = None,
    device: str | torch.device = "cpu",
    clearance: ObjectClearance | None = None,
) -> RetargetResult:
    """Retarget one hand trajectory, reading and writing the disk cache.

    Args:
        hand: the robot hand of the trajectory's side.
        traj: the human hand (``joints (T, 21, 3)``, ``wrist_pos (T, 3)``, ``wrist_quat (T, 4)``).
        settings: optimiser settings (defaults when None).
        embodiment: embodiment name (for the result and the cache file name).
        sequence: sequence name (for the cache file name only; the key hashes the arrays).
        cache: look up and store the result under ``cache_root``.
        cache_root: cache folder (default ``cache_dir() / "retarget"``).
        device: where the optimisation runs (not part of the cache key).
        clearance: the object clearance term (part of the cache key); None fits the keypoints only.

    Returns:
        The result; ``from_cache`` tells whether it was loaded.

    """
    settings = settings or RetargetSettings()
    joints, wrist_pos, wrist_quat = traj.joints, traj.wrist_pos, traj.wrist_quat
    if not cache:
        return retarget_keypoints(hand, joints, wrist_pos, wrist_quat, settings, embodiment, device, clearance)
    key = cache_key(hand, joints, wrist_pos, wrist_quat, settings, clearance.digest() if clearance else b"")
    path = cache_path(key, sequence, embodiment or hand.cfg.name, hand.side, cache_root)
    if path.exists():
        try:
            result = RetargetResult.load(path)
            if result.cache_key == key:
                _log.debug("retarget cache hit: %s", path)
                return result
        except ValueError as e:
            _log.warning("ignoring unreadable retarget cache file (recomputing it): %s", e)
    result = retarget_keypoints(hand, joints, wrist_pos, wrist_quat, settings, embodiment, device, clearance)
    _check_finite(result, sequence, hand.side)
    result.cache_key = key
    result.save(path)
    _log.debug("retarget cache write: %s", path)
    return result


def _check_finite(result: RetargetResult, sequence: str, side: str) -> None:
    """Refuse (and never cache) a result with NaN or inf, naming the sequence, the side and the first frames."""
    bad = ~(
        torch.isfinite(result.q).all(-1)
        & torch.isfinite(result.root_pos).all(-1)
        & torch.isfinite(result.root_quat).all(-1)
    )
    if bad.any():
        frames = bad.nonzero().flatten().tolist()
        raise ValueError(
            f"retargeting sequence '{sequence}' ({side} hand) gave NaN/inf robot states in {len(frames)} of "
            f"{bad.numel()} frames (first: {frames[:5]}); check that sequence's keypoints and wrist orientation"
        )


def retarget_sequence(
    seq: Sequence,
    embodiment: Embodiment | str,
    settings: RetargetSettings | None = None,
    *,
    sides: list[str] | None = None,
    cache: bool = True,
    cache_root: str | Path | None = None,
    device: str | torch.device = "cpu",
) -> dict[str, RetargetResult]:
    """Retarget every hand of a sequence to an embodiment.

    Args:
        seq: the human sequence (one or two hands).
        embodiment: an :class:`~maniptrans.embodiments.Embodiment` or a registered name.
        settings: optimiser settings (None: the defaults with the embodiment's ``retarget`` entries, e.g. its
            object clearance).
        sides: the hands to retarget (default: all of the sequence's).
        cache: use the disk cache (see :func:`retarget_hand`).
        cache_root: cache folder (default ``cache_dir() / "retarget"``).
        device: where the optimisation runs.

    Returns:
        ``{side: RetargetResult}``, right first.

    Raises:
        KeyError: a requested side is not in the sequence.

    """
    emb = load_embodiment(embodiment) if isinstance(embodiment, str) else embodiment
    sides = seq.sides if sides is None else list(sides)
    missing = [s for s in sides if s not in seq.sides]
    if missing:
        raise KeyError(f"sequence '{seq.name}' has no {missing} hand (it has {seq.sides})")
    if settings is None:
        settings = embodiment_settings(emb)
    return {
        side: retarget_hand(
            emb.hand(side),
            seq.hands[side],
            settings,
            embodiment=emb.name,
            sequence=seq.name,
            cache=cache,
            cache_root=cache_root,
            device=device,
            clearance=object_clearance(emb.hand(side), seq, settings),
        )
        for side in sides
    }


def embodiment_settings(emb: Embodiment) -> RetargetSettings:
    """The default settings with the embodiment's own ``retarget`` entries (its YAML's ``retarget:`` block)."""
    return settings_from_block(emb.cfg.get("retarget"))


def settings_from_block(block: Mapping[str, Any] | None) -> RetargetSettings:
    """The default settings with the entries of a ``retarget:`` block (an embodiment config's; null entries keep
    the default), e.g. the block a checkpoint's run was trained with."""
    return RetargetSettings(**{k: v for k, v in dict(block or {}).items() if v is not None})
