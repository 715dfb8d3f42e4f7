"""The first-order low-pass filter applied to published DexManipNet rollouts (REFERENCE.md section 10).

``y_0 = x_0``, ``y_t = alpha * x_t + (1 - alpha) * y_{t-1}`` along the frame axis (axis 0), channel by channel.
Quaternions are not a vector space: :func:`low_pass_states` first makes each quaternion track's sign continuous
in time (``q`` and ``-q`` are the same rotation; a sign flip would average to nonsense), filters the four
components like any other channel, then renormalises them to unit length.
"""

from __future__ import annotations

import numpy as np

#: The paper's smoothing factor.
DEFAULT_ALPHA = 0.4


def check_alpha(alpha: float) -> float:
    """``alpha`` as a float in ``(0, 1]``.

    Raises:
        ValueError: it lies outside ``(0, 1]`` (1 means no smoothing).
    """
    alpha = float(alpha)
    if not 0.0 < alpha <= 1.0:
        raise ValueError(f"filter alpha must lie in (0, 1] (1 = no smoothing), got {alpha}")
    return alpha


def low_pass(x: np.ndarray, alpha: float) -> np.ndarray:
    """First-order low-pass filter along axis 0.

    Args:
        x: ``(T, ...)`` samples (any float dtype; the output keeps it).
        alpha: weight of the new sample, in ``(0, 1]``.

    Returns:
        ``(T, ...)`` filtered samples, ``y_0 = x_0``.
    """
    alpha = check_alpha(alpha)
    x = np.asarray(x)
    y = np.empty_like(x)
    if x.shape[0] == 0:
        return y
    acc = x[0].astype(np.float64)
    y[0] = x[0]
    for t in range(1, x.shape[0]):
        acc = alpha * x[t] + (1.0 - alpha) * acc
        y[t] = acc
    return y


def continuous_quat(quat: np.ndarray) -> np.ndarray:
    """Flip quaternion signs so that consecutive frames have a non-negative dot product.

    Args:
        quat: ``(T, ..., 4)`` quaternions (wxyz), one track per trailing index.

    Returns:
        ``(T, ..., 4)`` the same rotations with a sign continuous in time.
    """
    q = np.array(quat, copy=True)
    for t in range(1, q.shape[0]):
        flip = np.sum(q[t] * q[t - 1], axis=-1) < 0
        q[t][flip] *= -1
    return q


def low_pass_states(state: np.ndarray, alpha: float) -> np.ndarray:
    """Filter ``(T, ..., 13)`` states (position, wxyz quaternion, linear and angular velocity).

    The quaternion (columns 3:7) is made sign-continuous, filtered, and renormalised; the other columns are
    filtered as they are.

    Args:
        state: ``(T, ..., 13)`` root or body states.
        alpha: weight of the new sample, in ``(0, 1]``.

    Returns:
        ``(T, ..., 13)`` filtered states with unit quaternions.
    """
    state = np.asarray(state)
    if state.shape[-1] != 13:
        raise ValueError(f"states must have 13 columns (pos, quat, lin vel, ang vel), got shape {state.shape}")
    out = low_pass(state, alpha)
    quat = low_pass(continuous_quat(state[..., 3:7]), alpha)
    norm = np.linalg.norm(quat.astype(np.float64), axis=-1, keepdims=True)
    out[..., 3:7] = quat / np.maximum(norm, 1e-12)
    return out


def invert_low_pass(y: np.ndarray, alpha: float) -> np.ndarray:
    """The samples :func:`low_pass` filtered: ``x_0 = y_0``, ``x_t = (y_t - (1 - alpha) y_{t-1}) / alpha``.

    Exact up to the stored precision (float32 storage: errors grow by about ``(2 - alpha) / alpha``).
    """
    alpha = check_alpha(alpha)
    y = np.asarray(y, dtype=np.float64)
    x = y.copy()
    x[1:] = (y[1:] - (1.0 - alpha) * y[:-1]) / alpha
    return x


def invert_low_pass_states(state: np.ndarray, alpha: float) -> np.ndarray:
    """The states ``(T, ..., 13)`` :func:`low_pass_states` filtered, with unit quaternions; the quaternions are
    recovered up to the filter's renormalisation (a scale close to 1 per frame)."""
    out = invert_low_pass(state, alpha)
    quat = invert_low_pass(continuous_quat(np.asarray(state)[..., 3:7]), alpha)
    out[..., 3:7] = quat / np.maximum(np.linalg.norm(quat, axis=-1, keepdims=True), 1e-12)
    return out
