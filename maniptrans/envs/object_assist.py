"""A virtual object controller for residual training: a PD wrench that pulls each object towards its reference.

Early in residual training no grasp holds the object yet, so the object termination ends nearly every episode at the
lift and the policy never sees the frames after it. The assist carries the object along its reference while the
hands learn to take the load over: its wrench is scaled by the curriculum term ``object_assist`` (e.g. 1 -> 0), acts
in training only, and is gone by the end of the curriculum, so evaluation and the exported rollouts never see it.
This is a departure from ManipTrans (whose curriculum scales gravity and friction only); DexMachina's virtual object
controllers are the same idea. A task switches it on with two entries (``conf/task/residual_assist.yaml``)::

    object_assist: {_target_: maniptrans.envs.object_assist.pd_wrench, _partial_: true, stiffness: 225, ...}
    curriculum:
      object_assist: {_target_: maniptrans.envs.curriculum.linear_ramp, _partial_: true, start: 1, final: 0, ...}
"""

from __future__ import annotations

import torch

from maniptrans.envs.state import SimState
from maniptrans.geometry import quat_conj, quat_mul, quat_to_rotvec

#: the curriculum term that scales the assist (no assist when the task has none)
OBJECT_ASSIST = "object_assist"


def pd_wrench(
    state: SimState,
    ref: dict[str, torch.Tensor],
    inertia: torch.Tensor,
    gravity: torch.Tensor,
    *,
    stiffness: float,
    damping: float,
    rot_stiffness: float,
    rot_damping: float,
    gravity_compensation: bool = True,
) -> torch.Tensor:
    """The full-strength assist wrench on each object, per unit of mass (inertia): a PD law on the pose error.

    ``force = m (kp (p_ref - p) + kd (v_ref - v) + g)`` and ``torque = I (kp_r r + kd_r (w_ref - w))`` where ``r`` is
    the rotation vector of ``q_ref q^-1``. With ``kd = 2 sqrt(kp)`` the object follows like a critically damped
    oscillator of natural frequency ``sqrt(kp)`` (rad/s), whatever its mass.

    Args:
        state: the simulation now: ``obj_pos`` ``(N, K, 3)`` (m), ``obj_quat`` ``(N, K, 4)``, ``obj_lin_vel``
            ``(N, K, 3)`` (m/s), ``obj_ang_vel`` ``(N, K, 3)`` (rad/s, world), ``obj_mass`` ``(K,)`` (kg).
        ref: the reference after this step, with the same four fields ``(N, K, ...)``.
        inertia: ``(K,)`` each object's mean principal moment of inertia (kg m^2).
        gravity: ``(N,)`` the gravity each env simulates now (m/s^2, pointing down).
        stiffness: ``kp`` (1/s^2).
        damping: ``kd`` (1/s).
        rot_stiffness: ``kp_r`` (1/s^2).
        rot_damping: ``kd_r`` (1/s).
        gravity_compensation: add the object's weight to the force.

    Returns:
        ``(N, K, 6)`` force (N) then torque (N m), world frame, at each object's centre of mass.
    """
    acc = stiffness * (ref["obj_pos"] - state.obj_pos) + damping * (ref["obj_lin_vel"] - state.obj_lin_vel)
    if gravity_compensation:
        acc = acc + torch.stack([torch.zeros_like(gravity), torch.zeros_like(gravity), gravity], -1)[:, None]
    rot_err = quat_to_rotvec(quat_mul(ref["obj_quat"], quat_conj(state.obj_quat)))
    ang_acc = rot_stiffness * rot_err + rot_damping * (ref["obj_ang_vel"] - state.obj_ang_vel)
    return torch.cat([acc * state.obj_mass[:, None], ang_acc * inertia[:, None]], -1)
