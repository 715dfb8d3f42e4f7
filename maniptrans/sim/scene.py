"""Compose the simulation scene with ``mujoco.MjSpec``: hands on floating wrists, a table, rigid objects.

Each hand is attached under the prefix ``"<side>/"`` with a free joint at its root, six world-frame
force/torque motors on that joint (site transmission against a world reference site, REFERENCE.md section 3)
and one position actuator per finger joint. Objects are free bodies whose collision geoms are their convex
parts. Collision filtering uses contype/conaffinity bits: hand-object, object-table and object-object always
collide, hand-table per config, hand self-collision per embodiment, hand-hand never.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from maniptrans.config import SimConfig
from maniptrans.data.articulated import ArticulatedObject
from maniptrans.data.objects import RigidObject
from maniptrans.embodiments import Embodiment, Hand

# collision bits
TABLE_BIT, OBJECT_BIT, RIGHT_BIT, LEFT_BIT = 1, 2, 4, 8
HAND_BITS = {"right": RIGHT_BIT, "left": LEFT_BIT}
WORLD_SITE = "world_reference"

#: Default human-wrist poses (MANO frame -> world) for a palm-down hand whose fingers point along +x.
DEFAULT_WRIST_ROT = {
    "right": np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]),
    "left": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),
}
DEFAULT_WRIST_POS = {"right": np.array([-0.13, -0.06, 0.13]), "left": np.array([-0.13, 0.06, 0.13])}


@dataclass
class HandIndex:
    """Where one hand lives in the compiled scene (all indices into the scene model's arrays)."""

    side: str
    hand: Hand
    prefix: str
    root_body: int
    qpos_root: slice  # 7 values: position (3) + quaternion wxyz (4)
    dof_root: slice  # 6 values: linear (3, world frame) + angular (3, local frame)
    qpos_joints: np.ndarray  # (n_joints,)
    dof_joints: np.ndarray  # (n_joints,)
    wrist_actuators: np.ndarray  # (6,): force xyz, torque xyz (world frame)
    joint_actuators: np.ndarray  # (n_joints,)
    bodies: np.ndarray  # (n_bodies,) every body of the hand
    contact_bodies: np.ndarray  # (5,) body ids of the declared contact bodies
    point_sites: np.ndarray  # (P,) site ids of the keypoint map's body points (MuJoCo computes their positions)
    tip_sites: np.ndarray  # (5,) site ids of the fingertip points (thumb..pinky)
    contact_sensors: np.ndarray  # (5, n_objects) sensordata addresses of [found, fx, fy, fz] per (body, object)
    hand_contact_sensors: np.ndarray  # (n_objects,) the same for the whole hand (every body, palm included)


@dataclass
class ObjectIndex:
    """Where one object lives in the compiled scene (an articulated object: its base, and its part's joint)."""

    name: str
    obj: RigidObject | ArticulatedObject
    body: int
    qpos: slice  # 7
    dof: slice  # 6
    part_body: int | None = None  # articulated: the part's body ...
    joint_qpos: int | None = None  # ... its joint's qpos address ...
    joint_dof: int | None = None  # ... and dof address

    @property
    def articulated(self) -> bool:
        """A base and a part on one joint."""
        return self.part_body is not None


@dataclass
class Scene:
    """A compiled scene and the indices of its parts."""

    spec: mujoco.MjSpec
    model: mujoco.MjModel
    hands: dict[str, HandIndex]
    objects: dict[str, ObjectIndex] = field(default_factory=dict)

    def default_qpos(self) -> np.ndarray:
        """``(nq,)`` the model's reference configuration (hands at their default poses, objects placed)."""
        return self.model.qpos0.copy()


def _root_pose(hand: Hand, side: str) -> tuple[np.ndarray, np.ndarray]:
    import torch

    from maniptrans.geometry import matrix_to_quat

    wq = matrix_to_quat(torch.as_tensor(DEFAULT_WRIST_ROT[side], dtype=torch.float32))[None]
    pos, quat = hand.root_pose_from_wrist(torch.as_tensor(DEFAULT_WRIST_POS[side], dtype=torch.float32)[None], wq)
    return pos[0].double().numpy(), quat[0].double().numpy()


def _add_hand(spec: mujoco.MjSpec, hand: Hand, side: str, emb: Embodiment, sim: SimConfig) -> None:
    prefix = f"{side}/"
    hand_spec = hand.spec()
    root = hand_spec.body(hand.root_body)
    pos, quat = _root_pose(hand, side)
    frame = spec.worldbody.add_frame(pos=pos, quat=quat)
    body = frame.attach_body(root, prefix, "")
    body.add_freejoint(name=f"{prefix}root")
    body.add_site(name=f"{prefix}root_site")
    _add_point_sites(spec, hand, prefix)
    style_hand(body, side, emb, sim)
    for k, axis in enumerate("xyz"):
        for kind, gear in (("force", sim.wrist.force_gear), ("torque", sim.wrist.torque_gear)):
            g6 = [0.0] * 6
            g6[k + (0 if kind == "force" else 3)] = gear
            act = spec.add_actuator(
                name=f"{prefix}wrist_{kind}_{axis}",
                trntype=mujoco.mjtTrn.mjTRN_SITE,
                target=f"{prefix}root_site",
                refsite=WORLD_SITE,
                gear=g6,
            )
            act.ctrllimited, act.ctrlrange = True, [-sim.wrist_ctrl_limit, sim.wrist_ctrl_limit]
    for jn in hand.joint_names:
        act = spec.add_actuator(name=f"{prefix}{jn}", trntype=mujoco.mjtTrn.mjTRN_JOINT, target=f"{prefix}{jn}")
        act.set_to_position(kp=1.0, kv=0.1, inheritrange=True)


def style_hand(body: mujoco.MjsBody, side: str, emb: Embodiment, sim: SimConfig) -> None:
    """Give an attached hand's subtree the scene's collision bits, friction, contact softness, colour, gravity
    compensation and joint armature/damping (shared by the training scene and the deployment replay)."""
    bit = HAND_BITS[side]
    affinity = OBJECT_BIT | (TABLE_BIT if sim.hand_table_contact else 0) | (bit if emb.cfg.self_collision else 0)
    for b in [body, *body.find_all(mujoco.mjtObj.mjOBJ_BODY)]:
        b.gravcomp = 0.0 if sim.hand_gravity else 1.0
    for g in body.find_all(mujoco.mjtObj.mjOBJ_GEOM):
        if g.contype == 0 and g.conaffinity == 0:  # a visual geom (vendor URDFs with meshes): leave it
            continue
        g.contype, g.conaffinity = bit, affinity
        g.friction = [sim.friction.hand, sim.friction.hand_torsional, g.friction[2]]
        g.condim = sim.condim
        set_contact_softness(g, sim)
        g.group = 2  # rendered by default (groups 0-2)
        g.rgba = [0.85, 0.75, 0.62, 1.0] if side == "right" else [0.62, 0.72, 0.85, 1.0]
    for j in body.find_all(mujoco.mjtObj.mjOBJ_JOINT):
        if j.type != mujoco.mjtJoint.mjJNT_FREE:
            j.armature = emb.cfg.pd.armature
            j.damping = [emb.cfg.pd.joint_damping, 0.0, 0.0]  # MuJoCo 4: (linear, polynomial terms)


def _point_site_names(hand: Hand, prefix: str) -> tuple[list[str], list[str]]:
    P = len(hand.keypoint_points[0])
    return [f"{prefix}point{i}" for i in range(P)], [f"{prefix}tip{i}" for i in range(5)]


def _add_point_sites(spec: mujoco.MjSpec, hand: Hand, prefix: str) -> None:
    """One site per tracked body point and fingertip point, so that MuJoCo's kinematics gives their world
    positions (``site_xpos``); invisible (group 5), no effect on the physics."""
    names = hand.tree.link_names
    _, links, offsets = hand.keypoint_points
    tip_links, tip_offsets = hand.fingertip_points
    point_names, tip_names = _point_site_names(hand, prefix)
    points = [*zip(point_names, links, offsets, strict=True), *zip(tip_names, tip_links, tip_offsets, strict=True)]
    for name, link, off in points:
        spec.body(prefix + names[int(link)]).add_site(name=name, pos=off.double().tolist(), size=[0.002] * 3, group=5)


def add_object(spec: mujoco.MjSpec, obj: RigidObject, pos, quat, sim: SimConfig) -> None:
    """A free body for ``obj`` at ``pos`` / ``quat`` (wxyz): one mesh geom per convex part, its mass spread by
    volume, the object friction and contact softness of ``sim``."""
    body = spec.worldbody.add_body(name=obj.name, pos=list(pos), quat=list(quat))
    body.add_freejoint(name=f"{obj.name}/root")
    _add_hulls(spec, body, obj, sim)


def add_articulated_object(
    spec: mujoco.MjSpec, obj, pos, quat, sim: SimConfig, damping: float = 0.0, frictionloss: float = 0.0
) -> None:
    """An :class:`~maniptrans.data.articulated.ArticulatedObject`: a free base body ``<name>`` at ``pos`` /
    ``quat`` and its part ``<name>/part`` on a hinge or slide joint ``<name>/joint`` (axis, limits, ``damping``
    and dry ``frictionloss`` in N m or N), each with its own convex parts and mass."""
    body = spec.worldbody.add_body(name=obj.name, pos=list(pos), quat=list(quat))
    body.add_freejoint(name=f"{obj.name}/root")
    _add_hulls(spec, body, obj.base, sim)
    part = body.add_body(name=obj.part.name, pos=[float(v) for v in obj.anchor])
    unit = 180.0 / math.pi if spec.compiler.degree and obj.joint == "hinge" else 1.0
    part.add_joint(
        name=f"{obj.name}/joint",
        type=mujoco.mjtJoint.mjJNT_HINGE if obj.joint == "hinge" else mujoco.mjtJoint.mjJNT_SLIDE,
        axis=[float(v) for v in obj.axis],
        range=[obj.range[0] * unit, obj.range[1] * unit],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        damping=[damping, 0.0, 0.0],
        frictionloss=frictionloss,
    )
    _add_hulls(spec, part, obj.part, sim)


def _add_hulls(spec: mujoco.MjSpec, body: mujoco.MjsBody, obj: RigidObject, sim: SimConfig) -> None:
    volume = sum(abs(h.volume) for h in obj.hulls)
    for i, hull in enumerate(obj.hulls):
        mesh_name = f"{obj.name}/hull{i}"
        spec.add_mesh(
            name=mesh_name,
            uservert=np.asarray(hull.vertices, dtype=np.float32).ravel(),
            userface=np.asarray(hull.faces, dtype=np.int32).ravel(),
            maxhullvert=sim.max_hull_vertices,
        )
        geom = body.add_geom(
            name=mesh_name,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=mesh_name,
            density=obj.mass / volume,
            contype=OBJECT_BIT,
            conaffinity=OBJECT_BIT | RIGHT_BIT | LEFT_BIT | TABLE_BIT,
            friction=[sim.friction.object, 0.005, 0.0001],
            rgba=[0.35, 0.6, 0.35, 1.0],
            group=1,
        )
        set_contact_softness(geom, sim)


def set_contact_softness(geom, sim: SimConfig) -> None:
    """``sim.contact_solref``/``contact_solimp`` on a hand or object geom (both sides of a contact get them, so
    MuJoCo's mixing keeps the values)."""
    if sim.contact_solref is not None:
        geom.solref = [float(v) for v in sim.contact_solref]
    if sim.contact_solimp is not None:
        geom.solimp = [float(v) for v in sim.contact_solimp]


def set_options(spec: mujoco.MjSpec, sim: SimConfig) -> None:
    """The physics options of ``sim`` (time step, integrator, friction cone, solver) on ``spec``."""
    spec.option.timestep = sim.timestep
    spec.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{sim.integrator.upper()}")
    spec.option.cone = getattr(mujoco.mjtCone, f"mjCONE_{sim.cone.upper()}")
    spec.option.iterations = sim.iterations
    spec.option.impratio = sim.impratio
    spec.option.noslip_iterations = sim.noslip_iterations
    spec.compiler.balanceinertia = True


def add_table(spec: mujoco.MjSpec, sim: SimConfig) -> None:
    """The table: a box of ``sim.table_size`` whose top is z = 0, with the table friction and priority."""
    tx, ty, tz = sim.table_size
    spec.worldbody.add_geom(
        name="table",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[tx / 2, ty / 2, tz / 2],
        pos=[0, 0, -tz / 2],
        contype=TABLE_BIT,
        conaffinity=OBJECT_BIT | RIGHT_BIT | LEFT_BIT,
        priority=1,
        friction=[sim.friction.table, 0.005, 0.0001],
        rgba=[0.55, 0.45, 0.35, 1],
    )


def build_scene(
    embodiment: Embodiment,
    sides: Sequence[str] = ("right",),
    objects: Sequence[RigidObject | ArticulatedObject] = (),
    sim: SimConfig | None = None,
    object_poses: Sequence[tuple[Sequence[float], Sequence[float]]] | None = None,
) -> Scene:
    """Build and compile a scene.

    Args:
        embodiment: the hand plugin.
        sides: ``("right",)``, ``("left",)`` or ``("right", "left")``.
        objects: zero to two rigid or articulated objects (an articulated object's joint gets
            ``sim.articulation``'s damping and friction).
        sim: physics settings (defaults of :class:`SimConfig` when None).
        object_poses: ``[(pos (3,), quat wxyz (4,)), ...]`` per object; default: on the table at the origin.

    Returns:
        The compiled :class:`Scene`; PD gains are set per joint (see :class:`maniptrans.config.PDConfig`).

    """
    sim = sim or SimConfig()
    if len(objects) > 2:
        raise ValueError(f"a scene holds at most two objects, got {len(objects)}")
    spec = mujoco.MjSpec()
    spec.modelname = f"{embodiment.name}_{'_'.join(sides)}"
    set_options(spec, sim)
    spec.worldbody.add_site(name=WORLD_SITE)
    spec.worldbody.add_light(name="top", pos=[0, 0, 1.5], dir=[0, 0, -1])
    spec.worldbody.add_camera(name="overview", pos=[0.55, -0.55, 0.5], xyaxes=[0.707, 0.707, 0, -0.35, 0.35, 0.87])
    add_table(spec, sim)
    for side in sides:
        _add_hand(spec, embodiment.hand(side), side, embodiment, sim)
    object_names = [o.name for o in objects]
    articulated = {o.name for o in objects if isinstance(o, ArticulatedObject)}
    for side in sides:
        _add_contact_sensors(spec, embodiment.hand(side), side, embodiment, object_names, articulated)
    for i, obj in enumerate(objects):
        mesh = obj.base.mesh if obj.name in articulated else obj.mesh
        if object_poses is not None:
            pos, quat = object_poses[i]
        else:
            pos, quat = (0.0, 0.0, float(-mesh.bounds[0, 2]) + 1e-3), (1.0, 0.0, 0.0, 0.0)
        if obj.name in articulated:
            a = sim.articulation
            add_articulated_object(spec, obj, pos, quat, sim, damping=a.damping, frictionloss=a.frictionloss)
        else:
            add_object(spec, obj, pos, quat, sim)
    model = spec.compile()
    scene = Scene(spec, model, {}, {})
    for side in sides:
        scene.hands[side] = _index_hand(model, embodiment, side, object_names)
    for obj in objects:
        jnt = model.joint(f"{obj.name}/root")
        index = ObjectIndex(
            obj.name,
            obj,
            model.body(obj.name).id,
            slice(jnt.qposadr[0], jnt.qposadr[0] + 7),
            slice(jnt.dofadr[0], jnt.dofadr[0] + 6),
        )
        if obj.name in articulated:
            part = model.joint(f"{obj.name}/joint")
            index.part_body = model.body(obj.part.name).id
            index.joint_qpos, index.joint_dof = int(part.qposadr[0]), int(part.dofadr[0])
        scene.objects[obj.name] = index
    _set_gains(scene, embodiment, sim)
    return scene


def _contact_sensor_name(side: str, i: int | str, obj: str) -> str:
    return f"{side}/contact{i}/{obj}"


def _add_contact_sensors(
    spec: mujoco.MjSpec, hand: Hand, side: str, emb: Embodiment, objects: list[str], articulated: set[str] = frozenset()
) -> None:
    """One MuJoCo contact sensor per (contact body, object): found count + net force (``reduce=netforce``); and one per
    object for the whole hand (its root body's subtree). An articulated object is its base's subtree: base and part
    (a finger on a lid touches the object)."""
    for i, body in enumerate(emb.cfg.contact_bodies):
        for obj in objects:
            sensor = spec.add_sensor(name=_contact_sensor_name(side, i, obj), type=mujoco.mjtSensor.mjSENS_CONTACT)
            sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_BODY, f"{side}/{hand.name(body)}"
            sensor.reftype, sensor.refname = _object_ref(obj, articulated), obj
            sensor.intprm = [3, 3, 1]  # data = found | force, reduce = netforce, num = 1
    for obj in objects:  # the whole hand: the subtree of its root body
        sensor = spec.add_sensor(name=_contact_sensor_name(side, "_hand", obj), type=mujoco.mjtSensor.mjSENS_CONTACT)
        sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_XBODY, f"{side}/{hand.root_body}"
        sensor.reftype, sensor.refname = _object_ref(obj, articulated), obj
        sensor.intprm = [3, 3, 1]


def _object_ref(obj: str, articulated: set[str]):
    """A contact sensor's side for object ``obj``: its body, or the subtree of an articulated object's base."""
    return mujoco.mjtObj.mjOBJ_XBODY if obj in articulated else mujoco.mjtObj.mjOBJ_BODY


def _index_hand(model: mujoco.MjModel, emb: Embodiment, side: str, objects: list[str]) -> HandIndex:
    hand = emb.hand(side)
    prefix = f"{side}/"
    root = model.joint(f"{prefix}root")
    joints = [model.joint(prefix + n) for n in hand.joint_names]
    root_body = model.body(prefix + hand.root_body).id
    bodies = [b for b in range(model.nbody) if model.body_rootid[b] == root_body]
    point_names, tip_names = _point_site_names(hand, prefix)
    return HandIndex(
        side=side,
        hand=hand,
        prefix=prefix,
        root_body=root_body,
        qpos_root=slice(root.qposadr[0], root.qposadr[0] + 7),
        dof_root=slice(root.dofadr[0], root.dofadr[0] + 6),
        qpos_joints=np.array([j.qposadr[0] for j in joints]),
        dof_joints=np.array([j.dofadr[0] for j in joints]),
        wrist_actuators=np.array(
            [model.actuator(f"{prefix}wrist_{k}_{a}").id for k in ("force", "torque") for a in "xyz"]
        ),
        joint_actuators=np.array([model.actuator(prefix + n).id for n in hand.joint_names]),
        bodies=np.array(bodies),
        contact_bodies=np.array([model.body(prefix + hand.name(b)).id for b in emb.cfg.contact_bodies]),
        contact_sensors=np.array(
            [
                [model.sensor(_contact_sensor_name(side, i, o)).adr[0] for o in objects]
                for i in range(len(emb.cfg.contact_bodies))
            ],
            dtype=np.int64,
        ).reshape(len(emb.cfg.contact_bodies), len(objects)),
        hand_contact_sensors=np.array(
            [model.sensor(_contact_sensor_name(side, "_hand", o)).adr[0] for o in objects], dtype=np.int64
        ),
        point_sites=np.array([model.site(n).id for n in point_names], dtype=np.int64),
        tip_sites=np.array([model.site(n).id for n in tip_names], dtype=np.int64),
    )


def _first_set(*values: float | None) -> float | None:
    return next((v for v in values if v is not None), None)


def _set_gains(scene: Scene, emb: Embodiment, sim: SimConfig) -> None:
    """Set finger PD gains and wrist damping.

    Finger gains are explicit, or critically damped at ``pd.frequency`` from each joint's effective inertia
    at the mid pose; wrist damping is ``wrist.*_damping`` (1/s) times the hand's mass or rotational inertia; the
    wrist gears are the fixed ``sim.wrist.*_gear`` unless ``sim.wrist`` or the hand's own ``wrist`` gives
    accelerations (``sim.wrist`` first).
    """
    m = scene.model
    d = mujoco.MjData(m)
    for h in scene.hands.values():
        lo, hi = m.jnt_range[[m.dof_jntid[i] for i in h.dof_joints]].T
        d.qpos[h.qpos_joints] = (lo + hi) / 2
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    pd = emb.cfg.pd
    for h in scene.hands.values():
        inertia = np.diag(M)[h.dof_joints]
        kp = (
            np.full_like(inertia, pd.stiffness)
            if pd.stiffness is not None
            else inertia * (2 * math.pi * pd.frequency) ** 2
        )
        kd = (
            np.full_like(inertia, pd.damping)
            if pd.damping is not None
            else 2 * pd.damping_ratio * np.sqrt(kp * inertia)
        )
        m.actuator_gainprm[h.joint_actuators, 0] = kp
        m.actuator_biasprm[h.joint_actuators, 1] = -kp
        m.actuator_biasprm[h.joint_actuators, 2] = -kd
        mass = m.body_subtreemass[h.root_body]
        rot_inertia = np.diag(M)[h.dof_root][3:]
        force_accel = _first_set(sim.wrist.force_accel, emb.cfg.wrist.force_accel)
        torque_accel = _first_set(sim.wrist.torque_accel, emb.cfg.wrist.torque_accel)
        if force_accel is not None:
            m.actuator_gear[h.wrist_actuators[:3], :3] = np.eye(3) * force_accel * mass
        if torque_accel is not None:
            m.actuator_gear[h.wrist_actuators[3:], 3:6] = np.eye(3) * torque_accel * rot_inertia.mean()
        m.dof_damping[h.dof_root.start : h.dof_root.start + 3] = sim.wrist.linear_damping * mass
        m.dof_damping[h.dof_root.start + 3 : h.dof_root.stop] = sim.wrist.angular_damping * rot_inertia
