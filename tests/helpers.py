"""Test helpers: MuJoCo forward kinematics of named body points for a batch of joint configurations."""

from __future__ import annotations

import mujoco
import numpy as np


def mujoco_points(model: mujoco.MjModel, joint_names, q: np.ndarray, bodies, offsets) -> np.ndarray:
    """``(B, P, 3)`` positions of ``bodies`` + local ``offsets``, joints set to ``q`` ``(B, n)`` by name."""
    data = mujoco.MjData(model)
    qadr = [model.joint(n).qposadr[0] for n in joint_names]
    bids = [model.body(b).id for b in bodies]
    offsets = np.asarray(offsets, dtype=float)
    out = np.zeros((len(q), len(bodies), 3))
    for i, qi in enumerate(q):
        data.qpos[:] = model.qpos0
        data.qpos[qadr] = qi
        mujoco.mj_kinematics(model, data)
        R = data.xmat[bids].reshape(-1, 3, 3)
        out[i] = data.xpos[bids] + np.einsum("pij,pj->pi", R, offsets)
    return out


def random_in_limits(limits: np.ndarray, n: int, seed: int = 0) -> np.ndarray:
    """``(n, n_joints)`` uniform samples within ``limits`` ``(n_joints, 2)``."""
    rng = np.random.default_rng(seed)
    return rng.uniform(limits[:, 0], limits[:, 1], size=(n, len(limits)))
