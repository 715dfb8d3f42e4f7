"""Arm joint trajectories that carry the hand base along a rollout's wrist path: differential IK with mink.

One model holds every arm (:mod:`maniptrans.deploy.arm`), a ``<side>/mount`` site at each flange (the hand's root
frame under the mount transform) and the table. At each controller tick the QP of :func:`mink.solve_ik` moves
the joints towards the hand-root targets under the joints' position limits, their velocity limits (so the
output never moves a joint faster than the datasheet allows) and collision-avoidance limits between the arms,
and between each arm's links (beyond the first two, which stand on the table) and the table. The first target
is reached from the ``home`` posture before the clock starts.
"""

from __future__ import annotations

from dataclasses import dataclass

import mink
import mujoco
import numpy as np
import torch

from maniptrans.deploy.arm import ArmConfig, add_arm, arm_joint_names, arm_limits
from maniptrans.eval.metrics import quat_angle_deg
from maniptrans.geometry import quat_slerp

TABLE = "table"


@dataclass
class Placement:
    """Where an arm stands and how the hand is mounted on it.

    Attributes:
        base_pos: ``(3,)`` arm base position (m, world).
        base_quat: ``(4,)`` wxyz.
        mount_pos: ``(3,)`` the hand root in the flange frame (m).
        mount_quat: ``(4,)`` wxyz, the hand root's orientation in the flange frame.
    """

    base_pos: np.ndarray
    base_quat: np.ndarray
    mount_pos: np.ndarray
    mount_quat: np.ndarray


@dataclass
class ArmTrajectory:
    """One arm's joint trajectory at the controller rate.

    Attributes:
        side: the hand it carries.
        joint_names: the ``n`` arm joints.
        times: ``(K,)`` s from the rollout's first frame.
        q: ``(K, n)`` joint angles (rad), within the position limits.
        dq: ``(K, n)`` joint velocities (rad/s, finite differences), within the velocity limits.
        pos_error: ``(K,)`` hand-root position error (m) of the IK solution against its target.
        rot_error: ``(K,)`` hand-root orientation error (deg).
        reachable: ``(K,)`` bool, both errors within the tolerances.
        placement: the arm's base and mount.
    """

    side: str
    joint_names: list[str]
    times: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    pos_error: np.ndarray
    rot_error: np.ndarray
    reachable: np.ndarray
    placement: Placement


def _add_table(spec: mujoco.MjSpec, size=(2.0, 2.0, 0.05)) -> None:
    """The table for collision checks: a box whose top is z = 0 (the sequences' convention)."""
    spec.worldbody.add_geom(
        name=TABLE, type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in size], pos=[0, 0, -size[2] / 2]
    )


def ik_model(arms: dict[str, tuple[ArmConfig, Placement]]) -> mujoco.MjModel:
    """The IK model: every arm under ``<side>/``, a ``<side>/mount`` site at the hand root, and the table."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    _add_table(spec)
    for side, (arm, pl) in arms.items():
        flange = add_arm(spec, arm, f"{side}/", pl.base_pos, pl.base_quat)
        flange.add_site(name=f"{side}/mount", pos=list(pl.mount_pos), quat=list(pl.mount_quat))
    return spec.compile()


def _collision_pairs(model: mujoco.MjModel, arms: dict[str, tuple[ArmConfig, Placement]]) -> list:
    geoms = {
        side: [
            f"{side}/link{i}_geom"
            for i in range(len(arm.links) + 2)
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{side}/link{i}_geom") >= 0
        ]
        for side, (arm, _) in arms.items()
    }
    pairs = [(g[2:], [TABLE]) for g in geoms.values()]
    sides = list(geoms)
    if len(sides) == 2:
        pairs.append((geoms[sides[0]], geoms[sides[1]]))
    return pairs


def solve_arm_trajectories(
    arms: dict[str, tuple[ArmConfig, Placement]],
    targets: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    rate: float,
    tolerance: tuple[float, float] = (0.005, 2.0),
    substeps: int = 2,
    collision_margin: float = 0.01,
    posture_cost: float = 1e-2,
) -> dict[str, ArmTrajectory]:
    """Joint trajectories of every arm so that its mount site follows its hand-root targets.

    Args:
        arms: side -> (arm, placement).
        targets: side -> ``(times (T,) s, pos (T, 3) m, quat (T, 4) wxyz)`` of the hand root (world frame).
        rate: controller rate (Hz); the targets are interpolated (linear, slerp) at its ticks.
        tolerance: ``(m, deg)`` within which a tick counts as reachable.
        substeps: IK iterations per tick (each of ``1 / (rate * substeps)`` s).
        collision_margin: minimum distance (m) kept between the arms and from the table.
        posture_cost: weight of the pull towards ``home`` (resolves redundancy).

    Returns:
        side -> :class:`ArmTrajectory`.
    """
    model = ik_model(arms)
    sides = list(arms)
    joints = {s: arm_joint_names(arms[s][0], f"{s}/") for s in sides}
    qadr = {s: np.array([model.joint(j).qposadr[0] for j in joints[s]]) for s in sides}
    velocity = {}
    for s in sides:
        velocity.update(dict(zip(joints[s], arm_limits(arms[s][0])[1], strict=True)))
    pairs = _collision_pairs(model, arms)
    dt = 1.0 / (rate * substeps)

    def limits(step: float) -> list:
        # mink 1.3 bounds the QP's displacement by gain * (distance - margin) / dt: a gain scaled by dt makes it
        # the intended gain * (distance - margin), so that one step closes at most half of the remaining gap
        return [
            mink.ConfigurationLimit(model),
            mink.CollisionAvoidanceLimit(
                model,
                pairs,
                gain=0.5 * step,
                minimum_distance_from_collisions=collision_margin,
                collision_detection_distance=collision_margin + 0.05,
            ),
        ]

    start_limits, step_limits = limits(0.02), [*limits(dt), mink.VelocityLimit(model, velocity)]
    home = np.zeros(model.nq)
    for s in sides:
        home[qadr[s]] = arms[s][0].home
    posture = mink.PostureTask(model, cost=posture_cost)
    posture.set_target(home)
    frame_tasks = {s: mink.FrameTask(f"{s}/mount", "site", 1.0, 1.0, lm_damping=1e-3) for s in sides}
    tasks = [*frame_tasks.values(), posture]
    cfg = mink.Configuration(model, home.copy())
    t_end = min(float(targets[s][0][-1]) for s in sides)
    times = np.arange(0.0, t_end + 1e-9, 1.0 / rate)
    goal = {s: _interpolate(*targets[s], times) for s in sides}

    def set_targets(k: int) -> None:
        for s in sides:
            pos, quat = goal[s][0][k], goal[s][1][k]
            frame_tasks[s].set_target(mink.SE3.from_rotation_and_translation(mink.SO3(quat), pos))

    set_targets(0)
    for _ in range(300):  # reach the first target from home, before the clock starts
        v = mink.solve_ik(cfg, tasks, 0.02, "daqp", damping=1e-3, limits=start_limits)
        cfg.integrate_inplace(v, 0.02)
    q = np.zeros((len(times), model.nq))
    errs = np.zeros((len(times), len(sides), 2))
    for k in range(len(times)):
        set_targets(k)
        if k > 0:
            for _ in range(substeps):
                v = mink.solve_ik(cfg, tasks, dt, "daqp", damping=1e-3, limits=step_limits)
                cfg.integrate_inplace(v, dt)
        q[k] = cfg.q
        for i, s in enumerate(sides):
            T = cfg.get_transform_frame_to_world(f"{s}/mount", "site")
            errs[k, i, 0] = np.linalg.norm(T.translation() - goal[s][0][k])
            errs[k, i, 1] = quat_angle_deg(T.rotation().wxyz, goal[s][1][k])
    out = {}
    for i, s in enumerate(sides):
        pos_lim, vel_lim = arm_limits(arms[s][0])
        qs = _enforce_limits(q[:, qadr[s]], pos_lim, vel_lim, 1.0 / rate)
        dq = np.vstack([np.zeros((1, qs.shape[1])), np.diff(qs, axis=0) * rate])
        ok = (errs[:, i, 0] <= tolerance[0]) & (errs[:, i, 1] <= tolerance[1])
        out[s] = ArmTrajectory(s, joints[s], times, qs, dq, errs[:, i, 0], errs[:, i, 1], ok, arms[s][1])
    return out


def _interpolate(t: np.ndarray, pos: np.ndarray, quat: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions (linear) and quaternions (slerp) of a pose track ``(t, pos, quat)`` at times ``at``."""
    at = np.clip(at, t[0], t[-1])
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    w = ((at - t[i]) / np.maximum(t[i + 1] - t[i], 1e-12))[:, None]
    p = (1 - w) * pos[i] + w * pos[i + 1]
    q = quat_slerp(torch.as_tensor(quat[i]), torch.as_tensor(quat[i + 1]), torch.as_tensor(w[:, 0]))
    return p, q.numpy()


def _enforce_limits(q: np.ndarray, pos_lim: np.ndarray, vel_lim: np.ndarray, dt: float) -> np.ndarray:
    """``q (K, n)`` with every step within ``vel_lim * dt`` and every value within ``pos_lim`` (the QP already
    keeps them; this guards against its tolerance)."""
    out = q.copy()
    out[0] = np.clip(out[0], pos_lim[:, 0], pos_lim[:, 1])
    for k in range(1, len(out)):
        step = np.clip(out[k] - out[k - 1], -vel_lim * dt, vel_lim * dt)
        out[k] = np.clip(out[k - 1] + step, pos_lim[:, 0], pos_lim[:, 1])
    return out
