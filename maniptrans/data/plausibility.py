"""Size checks that catch wrong units before they train "successfully" at 100 m errors."""

from __future__ import annotations

import numpy as np

#: plausible wrist-to-middle-MCP length of a human hand (m): unlike the fingertip, the knuckle does not move with
#: the grasp, so a curled hand passes
HAND_LENGTH_RANGE = (0.05, 0.15)


def hand_length_problem(joints: np.ndarray, unit_key: str, unit: float) -> str | None:
    """Why ``(T, 21, 3)`` keypoints (m, OpenPose order, NaN frames ignored) are not a human hand, or None.

    Args:
        joints: keypoints after the loader's unit conversion.
        unit_key: the config key holding the conversion (named in the message), e.g. ``data.unit_scale``.
        unit: its value.
    """
    lengths = np.linalg.norm(np.asarray(joints)[:, 9] - np.asarray(joints)[:, 0], axis=-1)
    lengths = lengths[np.isfinite(lengths) & (lengths > 0)]
    if not len(lengths):
        return None
    length = float(np.median(lengths))
    lo, hi = HAND_LENGTH_RANGE
    if lo <= length <= hi:
        return None
    guess = f" (millimetres? set {unit_key}=0.001)" if length > 10 else ""
    return (
        f"the wrist-to-middle-knuckle (MCP) length is {length:.4g} m after {unit_key}={unit}; expected a human "
        f"hand, {lo}-{hi} m{guess}"
    )
