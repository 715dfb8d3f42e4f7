"""The result of retargeting one hand: root poses, joint angles and the errors they leave."""

from __future__ import annotations

import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from maniptrans.atomic import temp_path


@dataclass
class RetargetResult:
    """One hand retargeted over ``T`` frames.

    Attributes:
        root_pos: ``(T, 3)`` robot root body position (m).
        root_quat: ``(T, 4)`` robot root orientation (wxyz).
        q: ``(T, n_joints)`` joint angles (rad or m), within the joint limits, in the embodiment's joint order.
        keypoint_error: ``(T, 21)`` distance between each robot keypoint and its human keypoint (m); NaN for
            keypoints with no robot body.
        fingertip_error: ``(T, 5)`` distance between robot and human fingertips, thumb..pinky (m); NaN where
            the human fingertip is missing.
        embodiment: embodiment name.
        side: ``"right"`` or ``"left"``.
        joint_names: names of the columns of ``q``.
        solve_time: seconds the optimisation took (when it ran, not when loaded from the cache).
        cache_key: the key the result is cached under ("" when not cached).
        from_cache: whether this object was loaded from the disk cache.
    """

    root_pos: torch.Tensor
    root_quat: torch.Tensor
    q: torch.Tensor
    keypoint_error: torch.Tensor
    fingertip_error: torch.Tensor
    embodiment: str = ""
    side: str = "right"
    joint_names: list[str] = field(default_factory=list)
    solve_time: float = 0.0
    cache_key: str = ""
    from_cache: bool = False

    @property
    def num_frames(self) -> int:
        """Number of frames ``T``."""
        return int(self.q.shape[0])

    @property
    def mean_fingertip_error(self) -> float:
        """Mean over frames and the five fingertips (m); human fingertips that are missing (NaN) are skipped."""
        return float(self.fingertip_error.nanmean())

    @property
    def max_fingertip_error(self) -> float:
        """Largest fingertip error over frames and fingertips (m), NaN skipped."""
        finite = self.fingertip_error[~torch.isnan(self.fingertip_error)]
        return float(finite.max()) if finite.numel() else float("nan")

    @property
    def mean_keypoint_error(self) -> float:
        """Mean over frames and mapped keypoints, wrist included (m)."""
        return float(self.keypoint_error.nanmean())

    def summary(self) -> dict[str, float]:
        """The summary numbers, in metres (and seconds)."""
        return {
            "mean_fingertip_error": self.mean_fingertip_error,
            "max_fingertip_error": self.max_fingertip_error,
            "mean_keypoint_error": self.mean_keypoint_error,
            "frames": self.num_frames,
            "solve_time": self.solve_time,
        }

    # ------------------------------------------------------------------ npz
    _ARRAYS = ("root_pos", "root_quat", "q", "keypoint_error", "fingertip_error")

    def save(self, path: str | Path) -> Path:
        """Write to ``path`` (``.npz``) atomically: a temporary name in the same folder, then a rename."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = temp_path(path)
        arrays = {k: getattr(self, k).detach().cpu().numpy() for k in self._ARRAYS}
        meta = {
            "embodiment": np.array(self.embodiment),
            "side": np.array(self.side),
            "joint_names": np.array(self.joint_names, dtype=str),
            "solve_time": np.array(self.solve_time),
            "cache_key": np.array(self.cache_key),
        }
        try:
            with open(tmp, "wb") as fh:
                np.savez(fh, **arrays, **meta)
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)
        return path

    @classmethod
    def load(cls, path: str | Path) -> RetargetResult:
        """Read a file written by :meth:`save` (marked ``from_cache``).

        Raises:
            ValueError: unreadable file or a missing array; the message names the file.
        """
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: torch.from_numpy(z[k].copy()) for k in cls._ARRAYS}
                return cls(
                    **arrays,
                    embodiment=str(z["embodiment"]),
                    side=str(z["side"]),
                    joint_names=[str(n) for n in z["joint_names"]],
                    solve_time=float(z["solve_time"]),
                    cache_key=str(z["cache_key"]),
                    from_cache=True,
                )
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as e:  # 0-byte, truncated, damaged
            raise ValueError(f"{path}: not a readable retarget result ({type(e).__name__}: {e})") from None


def kinematic_floor(results: dict[str, RetargetResult]) -> dict[str, object]:
    """The errors the retargeting itself leaves, with no physics: about the best a simulated hand can do.

    The robot hand's kinematics (finger lengths, joint limits, a thumb that cannot oppose as the human's does)
    keep even the best joint-space fit off the human keypoints, and that fit already weights the fingertips 5-25
    times the other keypoints (REFERENCE.md section 8); a tracking policy adds its dynamic error on top.

    Args:
        results: per side, that hand's retargeting of one sequence.

    Returns:
        ``E_j_cm`` and ``E_ft_cm`` (cm): means over frames and the keypoints (fingertips) of every hand (REFERENCE.md
        section 9: M = 5 per hand, 10 bimanual), over all frames of the sequence; ``E_ft_cm_per_finger``: per
        fingertip, thumb..pinky, averaged over the hands.
    """
    if not results:
        raise ValueError("kinematic_floor needs at least one hand's retargeting result")
    keypoints = torch.cat([r.keypoint_error for r in results.values()], dim=1)  # (T, 21 H)
    tips = torch.stack([r.fingertip_error for r in results.values()])  # (H, T, 5)
    return {
        "E_j_cm": 100 * float(keypoints.nanmean()),
        "E_ft_cm": 100 * float(tips.nanmean()),
        "E_ft_cm_per_finger": [round(100 * float(x), 3) for x in tips.nanmean(dim=(0, 1))],
    }
