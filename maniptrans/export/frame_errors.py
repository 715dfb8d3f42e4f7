"""Per-frame tracking errors of a :class:`~maniptrans.eval.rollout.Rollout`, for drawing (videos and plots).

The paper's metrics (:mod:`maniptrans.eval.metrics`, REFERENCE.md section 9) are means of these over a rollout's
frames; here each error is kept per frame, in centimetres and degrees, with the same definitions.
"""

from __future__ import annotations

import warnings

import numpy as np

from maniptrans.eval.metrics import ARTICULATION_UNITS, PAPER_CRITERIA, UNITS, articulation_scale, quat_angle_deg
from maniptrans.eval.rollout import Rollout

__all__ = ["SUCCESS_THRESHOLDS", "UNITS", "articulation_unit", "frame_errors", "running_mean"]

#: Success thresholds of REFERENCE.md section 9: E_r (deg), E_t (cm), E_j (cm), E_ft (cm).
SUCCESS_THRESHOLDS: dict[str, float] = {
    "E_r": PAPER_CRITERIA.max_rot_deg,
    "E_t": PAPER_CRITERIA.max_pos_cm,
    "E_j": PAPER_CRITERIA.max_joint_cm,
    "E_ft": PAPER_CRITERIA.max_tip_cm,
}


def _mean_cm(parts: list[np.ndarray]) -> np.ndarray:
    """``[(T, P_k)] distances (m) -> (T,)`` mean over the finite ones, in cm (NaN for a frame with none)."""
    d = np.concatenate(parts, axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN frames
        return 100.0 * np.nanmean(np.where(np.isfinite(d), d, np.nan), axis=1)


def frame_errors(rollout: Rollout) -> dict[str, np.ndarray]:
    """Per-frame errors of one rollout.

    Args:
        rollout: the episode (``T`` frames).

    Returns:
        ``{"E_ft": (T,), "E_j": (T,)}`` in cm: mean over fingertips (5 per hand, all hands) and over keypoint-map
        points (wrist included, all hands; non-finite points left out) of the distance to the reference; with
        objects also ``"E_t": (T,)`` cm and ``"E_r": (T,)`` deg, the mean over objects of the position error and
        of the geodesic rotation angle; with articulated objects also ``"E_a": (T,)``, the mean over them of
        ``|theta - theta_ref|`` in deg (hinge) or cm (slide) (:func:`articulation_unit`).
    """
    hands = list(rollout.hands.values())
    out = {
        "E_ft": _mean_cm([np.linalg.norm(h.tips - h.ref_tips, axis=-1) for h in hands]),
        "E_j": _mean_cm([np.linalg.norm(h.keypoints - h.ref_keypoints, axis=-1) for h in hands]),
    }
    if rollout.objects:
        pos = np.stack([np.linalg.norm(o.state[:, :3] - o.ref_pos, axis=-1) for o in rollout.objects], 1)
        rot = np.stack([quat_angle_deg(o.state[:, 3:7], o.ref_quat) for o in rollout.objects], 1)
        out["E_t"] = 100.0 * pos.mean(1)
        out["E_r"] = rot.mean(1)
    arts = [o for o in rollout.objects if o.articulated]
    if arts:
        d = [articulation_scale(o.joint_type) * np.abs(o.articulation - o.ref_articulation) for o in arts]
        out["E_a"] = np.stack(d, 1).mean(1)
    return out


def articulation_unit(rollout: Rollout) -> str:
    """The unit of the rollout's ``E_a``: ``"deg"`` (hinges only), ``"cm"`` (slides only), ``"deg/cm"`` (both) or
    ``""`` (no articulated object)."""
    units = sorted({ARTICULATION_UNITS[o.joint_type] for o in rollout.objects if o.articulated}, reverse=True)
    return "/".join(units) if units else ""


def running_mean(x: np.ndarray) -> np.ndarray:
    """``(T,) -> (T,)``: the mean of ``x[: i + 1]`` at each ``i`` (the metric "so far"), NaN frames left out."""
    ok = np.isfinite(x)
    count = np.cumsum(ok)
    return np.cumsum(np.where(ok, x, 0.0)) / np.maximum(count, 1) + np.where(count > 0, 0.0, np.nan)
