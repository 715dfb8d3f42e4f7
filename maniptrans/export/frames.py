"""A flat per-frame view of DexManipNet rollouts for policy learning, with LeRobot-style key names (plain numpy).

Frame ``t`` of an episode of ``T`` frames pairs the observation at frame ``t`` with the action that took the
simulation to frame ``t + 1`` and the reward received there, so an episode gives ``T - 1`` frames:

- ``observation.state`` ``(N, D)`` float32: per hand in simulation order, joint angles ``q`` (rad) then the
  13-value root state (position m, wxyz quaternion, linear m/s and angular rad/s velocity); then the 13-value
  state of every object, followed for an articulated object by its part's joint value (rad or m, ``<name>.joint``).
  :attr:`FrameDataset.state_names` names each column.
- ``action`` ``(N, A)`` float32: ``actions[t + 1]`` of the rollout (the policy's output in [-1, 1] units).
- ``next.reward`` ``(N,)`` float32: ``reward[t + 1]``; ``next.done`` ``(N,)`` bool: true on an episode's last frame.
- ``episode_index``, ``frame_index``, ``index`` ``(N,)`` int64; ``timestamp`` ``(N,)`` float32 (s, ``t / fps``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maniptrans.eval.rollout import Rollout
from maniptrans.export.dexmanipnet import read_rollouts

STATE_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz")


def state_names(rollout: Rollout) -> list[str]:
    """Column names of ``observation.state`` for episodes shaped like ``rollout``."""
    names = []
    for side, h in rollout.hands.items():
        names += [f"{side}.q.{j}" for j in h.joint_names]
        names += [f"{side}.root.{c}" for c in STATE_COLUMNS]
    for o in rollout.objects:
        names += [f"{o.name}.{c}" for c in STATE_COLUMNS] + [f"{o.name}.joint"] * o.articulated
    return names


def episode_state(rollout: Rollout) -> np.ndarray:
    """``(T, D)`` float32 observation state of every frame of ``rollout`` (layout of :func:`state_names`)."""
    parts = []
    for h in rollout.hands.values():
        parts += [np.asarray(h.q), np.asarray(h.state)]
    for o in rollout.objects:
        parts.append(np.asarray(o.state))
        if o.articulated:
            parts.append(np.asarray(o.articulation)[:, None])
    return np.concatenate(parts, axis=-1).astype(np.float32)


def frames_from_rollouts(rollouts: list[Rollout]) -> dict[str, np.ndarray]:
    """Concatenate rollouts into per-frame arrays (module docstring).

    Raises:
        ValueError: a rollout has no actions or rewards, or its state/action layout differs from the first's (the
            message names the sequence; read one kind of sequence at a time, e.g. ``sequence_id=...``).
    """
    keys = ("observation.state", "action", "next.reward", "next.done", "episode_index", "frame_index", "timestamp")
    cols: dict[str, list[np.ndarray]] = {k: [] for k in keys}
    names = state_names(rollouts[0]) if rollouts else []
    width = None
    for e, r in enumerate(rollouts):
        if r.actions is None or r.reward is None:
            raise ValueError(f"rollout {e} of '{r.sequence}' has no actions or rewards; it cannot be a training frame")
        if state_names(r) != names or (width is not None and r.actions.shape[1] != width):
            raise ValueError(
                f"rollout {e} of '{r.sequence}' has a different state or action layout than rollout 0 of "
                f"'{rollouts[0].sequence}'; build frames from sequences with the same hands, joints and objects"
            )
        width = r.actions.shape[1]
        n = r.num_frames - 1
        if n < 1:
            continue
        cols["observation.state"].append(episode_state(r)[:n])
        cols["action"].append(np.asarray(r.actions[1:], dtype=np.float32))
        cols["next.reward"].append(np.asarray(r.reward[1:], dtype=np.float32))
        cols["next.done"].append(np.arange(n) == n - 1)
        cols["episode_index"].append(np.full(n, e, dtype=np.int64))
        cols["frame_index"].append(np.arange(n, dtype=np.int64))
        cols["timestamp"].append((np.arange(n) / r.fps).astype(np.float32))
    empty = {
        "observation.state": np.zeros((0, len(names)), np.float32),
        "action": np.zeros((0, width or 0), np.float32),
        "next.reward": np.zeros(0, np.float32),
        "next.done": np.zeros(0, bool),
        "episode_index": np.zeros(0, np.int64),
        "frame_index": np.zeros(0, np.int64),
        "timestamp": np.zeros(0, np.float32),
    }
    out = {k: np.concatenate(v) if v else empty[k] for k, v in cols.items()}
    out["index"] = np.arange(len(out["frame_index"]), dtype=np.int64)
    return out


class FrameDataset:
    """Per-frame arrays of a DexManipNet export, indexable like a map-style dataset.

    Args:
        path_or_root: a ``rollouts.hdf5``, a sequence folder, or a dataset root.
        sequence_id: with a root, one sequence (folder name or id); None: every complete sequence.
        which: ``"successful"`` (default: the published demonstrations), ``"failed"`` or ``"all"``.

    Attributes:
        frames: the arrays of :func:`frames_from_rollouts` (``N`` frames).
        episodes: per episode: ``sequence``, ``success``, ``terminated``, ``method``, ``length`` (frames here).
        state_names: column names of ``observation.state``.
    """

    def __init__(self, path_or_root: str | Path, sequence_id: str | None = None, which: str = "successful"):
        stored = read_rollouts(path_or_root, sequence_id, which)
        rollouts = [s.rollout for s in stored]
        self.frames = frames_from_rollouts(rollouts)
        self.state_names = state_names(rollouts[0]) if rollouts else []
        self.episodes = [
            {
                "sequence": s.rollout.sequence,
                "success": s.success,
                "terminated": s.rollout.terminated,
                "method": s.rollout.method,
                "length": max(s.rollout.num_frames - 1, 0),
            }
            for s in stored
        ]

    def __len__(self) -> int:
        return len(self.frames["index"])

    def __getitem__(self, i: int) -> dict[str, np.ndarray]:
        return {k: v[i] for k, v in self.frames.items()}


def to_frames(path_or_root: str | Path, sequence_id: str | None = None, which: str = "successful") -> dict:
    """``FrameDataset(...).frames``: the per-frame arrays of an export (module docstring)."""
    return FrameDataset(path_or_root, sequence_id, which).frames
