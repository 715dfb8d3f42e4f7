"""Open-loop replay of the exported commands: arms plus coupled hands plus the object, in MuJoCo.

The scene is the training scene's physics (:mod:`maniptrans.sim.scene`: options, table, object hulls, the hands'
contact settings) with every hand mounted on its arm's flange instead of a floating wrist. The real hand's
coupling becomes joint equality constraints (``q_j = multiplier * q_drive + offset``), and one position actuator
per drive carries the stiffness of the joints it moves (the sum of the training scene's gains, weighted by the
squared ratios), so that the coupled hand is as stiff as the simulated one. Arm joints are joint-impedance
servos (gravity compensated, with velocity and inertia-times-acceleration feed-forward, as on the real
controllers) of a modest bandwidth (default 5 Hz: about the shoulder stiffness of Franka's joint impedance
controller, 600 N m/rad): the policy was trained on a compliant, force-driven wrist, and a stiffer arm that
tracks the same path tighter carries the object worse (measured in the closing note of this stage). Arm
references between controller ticks come from a cubic spline through them; hand drives hold each command until
the next tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from maniptrans.config import SimConfig
from maniptrans.data.objects import RigidObject
from maniptrans.deploy.arm import ArmConfig, add_arm, arm_joint_names
from maniptrans.deploy.arm_ik import ArmTrajectory
from maniptrans.deploy.coupling import Coupling
from maniptrans.embodiments import Embodiment
from maniptrans.eval.metrics import quat_angle_deg
from maniptrans.sim.scene import Scene, add_object, add_table, set_options, style_hand


@dataclass
class ReplayScene:
    """The compiled replay model and where things are in it."""

    model: mujoco.MjModel
    arm_qpos: dict[str, np.ndarray]  # side -> (n,) qpos addresses of the arm joints
    arm_pos_act: dict[str, np.ndarray]  # side -> (n,) position actuators
    arm_vel_act: dict[str, np.ndarray]  # side -> (n,) velocity actuators
    hand_qpos: dict[str, np.ndarray]  # side -> (n_joints,) qpos addresses of the hand joints
    drive_act: dict[str, np.ndarray]  # side -> (A,) drive actuators
    hand_root: dict[str, int]  # side -> body id
    object_qpos: list[slice] = field(default_factory=list)
    object_body: list[int] = field(default_factory=list)


def build_replay_scene(
    emb: Embodiment,
    arms: dict[str, tuple[ArmConfig, object]],
    couplings: dict[str, Coupling],
    objects: list[RigidObject],
    object_poses: list[tuple[np.ndarray, np.ndarray]],
    sim: SimConfig,
    training_scene: Scene,
    arm_frequency: float = 8.0,
) -> ReplayScene:
    """Compose and compile the replay scene (see the module docstring).

    Args:
        emb: the hand.
        arms: side -> (arm, :class:`~maniptrans.deploy.arm_ik.Placement`).
        couplings: side -> the real hand's coupling.
        objects: the rollout's objects.
        object_poses: their first poses ``(pos (3,), quat (4,))``.
        sim: the physics settings of the training scene.
        training_scene: the floating-hand training scene of these hands (:func:`maniptrans.sim.scene.build_scene`),
            whose finger gains the drives take.
        arm_frequency: the arm joints' servo bandwidth (Hz; critically damped from each joint's inertia).
    """
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    set_options(spec, sim)
    spec.worldbody.add_light(name="top", pos=[0, 0, 2.0], dir=[0, 0, -1])
    add_table(spec, sim)
    for side, (arm, pl) in arms.items():
        flange = add_arm(spec, arm, f"{side}/arm/", pl.base_pos, pl.base_quat, collide=False)
        hand = emb.hand(side)
        frame = flange.add_frame(pos=list(pl.mount_pos), quat=list(pl.mount_quat))
        body = frame.attach_body(hand.spec().body(hand.root_body), f"{side}/", "")
        style_hand(body, side, emb, sim)
        cpl = couplings[side]
        for j, name in enumerate(cpl.joint_names):
            col = int(np.flatnonzero(cpl.matrix[j])[0])
            driver = cpl.joint_names[cpl.driver_joints[col]]
            if name != driver:
                spec.add_equality(
                    type=mujoco.mjtEq.mjEQ_JOINT,
                    objtype=mujoco.mjtObj.mjOBJ_JOINT,
                    name1=f"{side}/{name}",
                    name2=f"{side}/{driver}",
                    data=[cpl.offset[j], cpl.matrix[j, col]] + [0.0] * 10,
                )
        for k, name in enumerate(cpl.actuator_names):
            act = spec.add_actuator(
                name=f"{side}/drive/{name}",
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                target=f"{side}/{cpl.joint_names[cpl.driver_joints[k]]}",
            )
            act.set_to_position(kp=1.0, kv=0.1)
            act.ctrllimited, act.ctrlrange = True, list(cpl.limits[k])
        for jn in arm_joint_names(arm, f"{side}/arm/"):
            spec.add_actuator(name=f"{jn}/pos", trntype=mujoco.mjtTrn.mjTRN_JOINT, target=jn).set_to_position(kp=1.0)
            spec.add_actuator(name=f"{jn}/vel", trntype=mujoco.mjtTrn.mjTRN_JOINT, target=jn).set_to_velocity(kv=1.0)
    for obj, (pos, quat) in zip(objects, object_poses, strict=True):
        add_object(spec, obj, np.asarray(pos).tolist(), np.asarray(quat).tolist(), sim)
    model = spec.compile()
    scene = ReplayScene(model, {}, {}, {}, {}, {}, {})
    for side, (arm, _) in arms.items():
        jn = arm_joint_names(arm, f"{side}/arm/")
        scene.arm_qpos[side] = np.array([model.joint(j).qposadr[0] for j in jn])
        scene.arm_pos_act[side] = np.array([model.actuator(f"{j}/pos").id for j in jn])
        scene.arm_vel_act[side] = np.array([model.actuator(f"{j}/vel").id for j in jn])
        cpl = couplings[side]
        scene.hand_qpos[side] = np.array([model.joint(f"{side}/{j}").qposadr[0] for j in cpl.joint_names])
        scene.drive_act[side] = np.array([model.actuator(f"{side}/drive/{a}").id for a in cpl.actuator_names])
        scene.hand_root[side] = model.body(f"{side}/{emb.hand(side).root_body}").id
    for obj in objects:
        jnt = model.joint(f"{obj.name}/root")
        scene.object_qpos.append(slice(jnt.qposadr[0], jnt.qposadr[0] + 7))
        scene.object_body.append(model.body(obj.name).id)
    _set_gains(scene, training_scene, list(arms), couplings, arm_frequency)
    return scene


def _set_gains(scene: ReplayScene, train: Scene, sides, couplings: dict[str, Coupling], frequency: float) -> None:
    """Drive gains from the training scene's joint gains; arm servos critically damped at ``frequency`` Hz."""
    m = scene.model
    for side in sides:
        h = train.hands[side]
        kp_j = train.model.actuator_gainprm[h.joint_actuators, 0]
        kd_j = -train.model.actuator_biasprm[h.joint_actuators, 2]
        C = couplings[side].matrix
        kp, kd = (C**2).T @ kp_j, (C**2).T @ kd_j
        a = scene.drive_act[side]
        m.actuator_gainprm[a, 0], m.actuator_biasprm[a, 1], m.actuator_biasprm[a, 2] = kp, -kp, -kd
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    w = 2 * math.pi * frequency
    for side in sides:
        dofs = [m.jnt_dofadr[m.actuator_trnid[a, 0]] for a in scene.arm_pos_act[side]]
        inertia = np.diag(M)[dofs]
        kp, kv = inertia * w**2, 2 * inertia * w
        m.actuator_gainprm[scene.arm_pos_act[side], 0] = kp
        m.actuator_biasprm[scene.arm_pos_act[side], 1] = -kp
        m.actuator_gainprm[scene.arm_vel_act[side], 0] = kv
        m.actuator_biasprm[scene.arm_vel_act[side], 2] = -kv


def floating_contact_wrench(
    scene: Scene, rollout, setpoints: dict[str, np.ndarray], sim: SimConfig, alpha: float
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Re-simulate the floating-hand rollout from its actions and record the contact wrench on each hand.

    ``scene``, the training scene of the rollout's hands and objects (:func:`maniptrans.sim.scene.build_scene`), is
    started from the rollout's first state and driven as the env drives it: wrist motors by the moving average
    (``alpha``) of the wrist actions, finger actuators by ``setpoints``, ``sim.substeps`` physics steps per frame.

    Returns:
        ``(wrench, object_pos)``: side -> ``(steps, 6)`` per physics step, the constraint force on the hand's root
        (world frame: force (N) at the root origin, torque (N m)), i.e. what the objects and the table push it
        with; and ``(T, O, 3)`` the re-simulated object positions (how closely this reproduces the rollout).
    """
    sides = list(rollout.hands)
    m, d = scene.model, mujoco.MjData(scene.model)
    for s in sides:
        h, st = scene.hands[s], rollout.hands[s].state[0]
        d.qpos[h.qpos_root] = st[:7]
        d.qpos[h.qpos_joints] = rollout.hands[s].q[0]
        d.qvel[h.dof_root] = np.concatenate([st[7:10], _to_local(st[3:7], st[10:13])])
        d.qvel[h.dof_joints] = rollout.hands[s].dq[0]
    for o in rollout.objects:
        idx = scene.objects[o.name]
        d.qpos[idx.qpos] = o.state[0, :7]
        d.qvel[idx.dof] = np.concatenate([o.state[0, 7:10], _to_local(o.state[0, 3:7], o.state[0, 10:13])])
    mujoco.mj_forward(m, d)
    T = len(rollout.actions)
    wrench = {s: np.zeros(((T - 1) * sim.substeps, 6)) for s in sides}
    obj_pos = np.zeros((T, len(rollout.objects), 3))
    obj_pos[0] = [o.state[0, :3] for o in rollout.objects]
    wrist = {s: np.zeros(6) for s in sides}
    col, cols = 0, {}
    for s in sides:
        cols[s] = col
        col += 6 + rollout.hands[s].q.shape[1]
    lim = sim.wrist_ctrl_limit
    n = 0
    for t in range(1, T):
        for s in sides:
            h = scene.hands[s]
            a = np.clip(rollout.actions[t, cols[s] : cols[s] + 6].astype(np.float64), -lim, lim)
            wrist[s] = wrist[s] + alpha * (a - wrist[s])
            d.ctrl[h.wrist_actuators] = wrist[s]
            d.ctrl[h.joint_actuators] = setpoints[s][t]
        for _ in range(sim.substeps):
            mujoco.mj_step(m, d)
            for s in sides:
                h = scene.hands[s]
                f = d.qfrc_constraint[h.dof_root]
                rot = d.xmat[h.root_body].reshape(3, 3)
                wrench[s][n] = np.concatenate([f[:3], rot @ f[3:]])
            n += 1
        obj_pos[t] = [d.xpos[scene.objects[o.name].body] for o in rollout.objects]
    return wrench, obj_pos


def _to_local(quat: np.ndarray, w_world: np.ndarray) -> np.ndarray:
    """A world-frame angular velocity in the body frame of ``quat`` (MuJoCo's free-joint convention)."""
    local, inverse = np.zeros(3), np.zeros(4)
    mujoco.mju_negQuat(inverse, np.asarray(quat, dtype=np.float64))
    mujoco.mju_rotVecQuat(local, np.asarray(w_world, dtype=np.float64), inverse)
    return local


@dataclass
class ReplayResult:
    """What the replay did, at the rollout's frame times.

    Attributes:
        times: ``(F,)`` s.
        object_pos: ``(F, O, 3)`` m.
        object_quat: ``(F, O, 4)`` wxyz.
        hand_pos: side -> ``(F, 3)`` the hand root (m).
        hand_quat: side -> ``(F, 4)``.
        diverged_at: the first frame whose physics went bad (NaN or MuJoCo's bad-state warnings), or None.
        images: rendered frames (when asked for).
    """

    times: np.ndarray
    object_pos: np.ndarray
    object_quat: np.ndarray
    hand_pos: dict[str, np.ndarray]
    hand_quat: dict[str, np.ndarray]
    diverged_at: int | None
    images: list[np.ndarray]


def replay(
    scene: ReplayScene,
    arm_traj: dict[str, ArmTrajectory],
    drive_times: np.ndarray,
    drive_angles: dict[str, np.ndarray],
    hand_joints0: dict[str, np.ndarray],
    frames: int,
    fps: float,
    object_velocities: list[np.ndarray] | None = None,
    render: tuple[int, int] | None = None,
    camera_target: np.ndarray | None = None,
    contact_wrench: dict[str, np.ndarray] | None = None,
) -> ReplayResult:
    """Run the replay open loop and record the object and hand poses at every rollout frame.

    The arm's joint references between ticks come from a cubic spline through the ticks (as a robot's trajectory
    interpolator makes them), with its velocity and, through the arm's joint-space inertia, its acceleration as
    feed-forward; the arms start on the trajectory at its initial velocity.

    Args:
        scene: from :func:`build_replay_scene` (objects at their first poses).
        arm_traj: side -> the arm's joint trajectory (its ``times`` are the controller ticks).
        drive_times: ``(K,)`` controller ticks (s) of the hand commands.
        drive_angles: side -> ``(K, A)`` drive angles (rad) at those ticks.
        hand_joints0: side -> ``(n_joints,)`` the hand's first joint angles.
        frames: how many rollout frames to record.
        fps: the rollout's frame rate.
        object_velocities: per object ``(6,)`` its first linear (world) and angular (world) velocity, or None.
        render: ``(height, width)`` to render every frame, or None.
        camera_target: ``(3,)`` where the camera looks (default: the first object).
        contact_wrench: side -> ``(steps, 6)`` the floating hand's contact wrench per physics step
            (:func:`floating_contact_wrench`): the arm joints get its opposite as feed-forward torque
            (``J^T``), so that the arm pushes on the object as the trained wrist did.
    """
    from scipy.interpolate import CubicSpline

    m = scene.model
    d = mujoco.MjData(m)
    sides = list(arm_traj)
    splines = {s: CubicSpline(arm_traj[s].times, arm_traj[s].q, axis=0) for s in sides}
    dofs = {s: np.array([m.jnt_dofadr[m.actuator_trnid[a, 0]] for a in scene.arm_pos_act[s]]) for s in sides}
    for side in sides:
        d.qpos[scene.arm_qpos[side]] = splines[side](0.0)
        d.qvel[dofs[side]] = splines[side](0.0, 1)
        d.qpos[scene.hand_qpos[side]] = hand_joints0[side]
    for k, v in enumerate(object_velocities or []):
        adr = m.jnt_dofadr[m.body_jntadr[scene.object_body[k]]]
        quat = d.qpos[scene.object_qpos[k]][3:7]
        d.qvel[adr : adr + 6] = np.concatenate([v[:3], _to_local(quat, v[3:6])])
    mujoco.mj_forward(m, d)
    renderer = mujoco.Renderer(m, *render) if render else None
    cam = mujoco.MjvCamera()
    target = camera_target if camera_target is not None else (d.xpos[scene.object_body[0]] if scene.object_body else 0)
    cam.lookat[:] = target
    cam.distance, cam.azimuth, cam.elevation = 0.9, 150.0, -25.0
    n_obj = len(scene.object_body)
    out_pos, out_quat = np.zeros((frames, n_obj, 3)), np.zeros((frames, n_obj, 4))
    hand_pos = {s: np.zeros((frames, 3)) for s in sides}
    hand_quat = {s: np.zeros((frames, 4)) for s in sides}
    images, diverged = [], None
    M = np.zeros((m.nv, m.nv))
    jac_p, jac_r = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    t_end = arm_traj[sides[0]].times[-1]
    t, step = 0.0, 0
    for f in range(frames):
        t_frame = f / fps
        while t < t_frame - 1e-9 and diverged is None:
            tc = min(t, t_end)
            j = int(np.clip(np.searchsorted(drive_times, t, side="right") - 1, 0, len(drive_times) - 1))
            mujoco.mj_fullM(m, d, M)
            for side in sides:
                d.ctrl[scene.arm_pos_act[side]] = splines[side](tc)
                d.ctrl[scene.arm_vel_act[side]] = splines[side](tc, 1)
                acc = splines[side](tc, 2) if t < t_end else np.zeros(len(dofs[side]))
                d.qfrc_applied[dofs[side]] = M[np.ix_(dofs[side], dofs[side])] @ acc
                if contact_wrench is not None and step < len(contact_wrench[side]):
                    b = scene.hand_root[side]
                    mujoco.mj_jac(m, d, jac_p, jac_r, d.xpos[b], b)
                    w = contact_wrench[side][step]
                    d.qfrc_applied[dofs[side]] -= (jac_p.T @ w[:3] + jac_r.T @ w[3:])[dofs[side]]
                d.ctrl[scene.drive_act[side]] = drive_angles[side][j]
            mujoco.mj_step(m, d)
            t += m.opt.timestep
            step += 1
            if not np.isfinite(d.qpos).all() or d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0:
                diverged = f
        for k, b in enumerate(scene.object_body):
            out_pos[f, k], out_quat[f, k] = d.xpos[b], d.xquat[b]
        for s in sides:
            hand_pos[s][f], hand_quat[s][f] = d.xpos[scene.hand_root[s]], d.xquat[scene.hand_root[s]]
        if renderer is not None:
            renderer.update_scene(d, cam)
            images.append(renderer.render().copy())
    if renderer is not None:
        renderer.close()
    return ReplayResult(np.arange(frames) / fps, out_pos, out_quat, hand_pos, hand_quat, diverged, images)


def object_errors(
    pos: np.ndarray, quat: np.ndarray, ref_pos: np.ndarray, ref_quat: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame object errors ``(F,)``: position (cm, worst object) and rotation (deg, worst object)."""
    e_t = np.linalg.norm(pos - ref_pos, axis=-1).max(-1) * 100.0
    e_r = quat_angle_deg(quat, ref_quat).max(-1)
    return e_t, e_r
