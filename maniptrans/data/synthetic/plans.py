"""Hand-object timelines and the task plans (single-hand pick and place, bimanual lift, two objects, handover)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch

from maniptrans.data.synthetic.grasps import Grasp, GraspSpec, extent_along, solve_grasp
from maniptrans.data.synthetic.hand import mano_keypoints, random_pose, skeleton_points
from maniptrans.data.synthetic.motion import interpolate_keyframes, interpolate_poses, rotvec_matrix
from maniptrans.data.synthetic.primitives import Primitive, rest_pose, sample_primitive
from maniptrans.geometry import matrix_to_quat, quat_apply, quat_conj, quat_mul


# --------------------------------------------------------------------------------------------- hand-object timelines
@dataclass
class ObjectPlan:
    """An object's keyframed motion.

    Attributes:
        name: object name.
        prim: its shape.
        times: keyframe times (s).
        pos: ``(K, 3)`` positions.
        quat: ``(K, 4)`` orientations.
    """

    name: str
    prim: Primitive
    times: list[float]
    pos: list[torch.Tensor]
    quat: list[torch.Tensor]

    def add(self, time: float, pos: torch.Tensor, quat: torch.Tensor) -> None:
        """Append a keyframe."""
        self.times.append(time)
        self.pos.append(pos)
        self.quat.append(quat)

    def at(self, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Poses ``(pos (T, 3), quat (T, 4))`` at times ``t`` ``(T,)``."""
        return interpolate_poses(torch.tensor(self.times), torch.stack(self.pos), torch.stack(self.quat), t)


@dataclass
class HandPlan:
    """One hand's keyframed motion around one grasp.

    Attributes:
        side: ``"right"`` or ``"left"``.
        grasp: the solved grasp.
        obj: the grasped object.
        t_attach: from this time (s) the wrist moves rigidly with the object ...
        t_detach: ... until this time (s).
        hold: ``(start, stop)`` times (s) during which the grasp is closed (fingertips on the surface).
        before: wrist keyframes ``[(time, pos (3,), quat (4,)), ...]`` up to ``t_attach``.
        after_offset: ``[(time, offset (3,)), ...]`` wrist keyframes after ``t_detach``, as world offsets from the
            detach pose.
        joints: joint keyframes ``[(time, q (22,)), ...]``.
    """

    side: str
    grasp: Grasp
    obj: ObjectPlan
    t_attach: float
    t_detach: float
    hold: tuple[float, float]
    before: list[tuple[float, torch.Tensor, torch.Tensor]] = field(default_factory=list)
    after_offset: list[tuple[float, torch.Tensor]] = field(default_factory=list)
    joints: list[tuple[float, torch.Tensor]] = field(default_factory=list)


def _relative(obj_pos, obj_quat, pos, quat) -> tuple[torch.Tensor, torch.Tensor]:
    """Pose ``(pos, quat)`` expressed in the frame ``(obj_pos, obj_quat)``."""
    inv = quat_conj(obj_quat)
    return quat_apply(inv, pos - obj_pos), quat_mul(inv, quat)


def _compose(obj_pos, obj_quat, rel_pos, rel_quat) -> tuple[torch.Tensor, torch.Tensor]:
    """World pose of a pose ``(rel_pos, rel_quat)`` given in the frame ``(obj_pos (..., 3), obj_quat (..., 4))``."""
    return obj_pos + quat_apply(obj_quat, rel_pos.expand_as(obj_pos)), quat_mul(obj_quat, rel_quat.expand_as(obj_quat))


def attached_wrist(plan: HandPlan, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Wrist poses ``(pos (T, 3), quat (T, 4))`` at times ``t`` ``(T,)`` of a hand rigidly holding its object."""
    g = plan.grasp
    o_pos, o_quat = plan.obj.at(torch.tensor([plan.t_attach]))
    rel_pos, rel_quat = _relative(o_pos[0], o_quat[0], g.wrist_pos, g.wrist_quat)
    return _compose(*plan.obj.at(t), rel_pos, rel_quat)


def render_hand(plan: HandPlan, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Joint angles ``(T, 22)``, wrist positions ``(T, 3)`` and orientations ``(T, 4)`` of a hand plan at ``t``."""
    g = plan.grasp
    # before: free keyframes ending at the grasp pose
    times = torch.tensor([k[0] for k in plan.before] + [plan.t_attach])
    key_pos = torch.stack([k[1] for k in plan.before] + [g.wrist_pos])
    key_quat = torch.stack([k[2] for k in plan.before] + [g.wrist_quat])
    pos_b, quat_b = interpolate_poses(times, key_pos, key_quat, t)
    # attached: rigid with the object
    pos_a, quat_a = attached_wrist(plan, t)
    # after: offsets from the detach pose, same orientation
    d_pos, d_quat = attached_wrist(plan, torch.tensor([plan.t_detach]))
    times = torch.tensor([plan.t_detach] + [k[0] for k in plan.after_offset])
    offs = torch.stack([torch.zeros(3)] + [k[1] for k in plan.after_offset])
    pos_c = d_pos + interpolate_keyframes(times, offs, t)
    quat_c = d_quat.expand(len(t), 4)
    before, after = (t < plan.t_attach)[:, None], (t > plan.t_detach)[:, None]
    pos = torch.where(before, pos_b, torch.where(after, pos_c, pos_a))
    quat = torch.where(before, quat_b, torch.where(after, quat_c, quat_a))
    jt = torch.tensor([k[0] for k in plan.joints])
    q = interpolate_keyframes(jt, torch.stack([k[1] for k in plan.joints]), t)
    return q, pos, quat


# --------------------------------------------------------------------------------------------- task plans
@dataclass
class SequenceInfo:
    """What a hand-object sequence contains beyond the :class:`Sequence` (for tests and inspection).

    Attributes:
        task: the task name.
        hold: per side, ``(first, last)`` frame (inclusive) during which its grasp is closed.
        contacts: per side, ``(5,)`` bool: the fingertips that touch the object while holding.
        object_of: per side, the name of the object it grasps.
        receiver: the receiving side of a handover, else None.
        grasps: per side, the solved :class:`Grasp`.
    """

    task: str
    hold: dict[str, tuple[int, int]]
    contacts: dict[str, torch.Tensor]
    object_of: dict[str, str]
    receiver: str | None = None
    grasps: dict[str, Grasp] = field(default_factory=dict)


def _u(gen: torch.Generator, lo: float, hi: float) -> float:
    return lo + (hi - lo) * float(torch.rand(1, generator=gen))


def _yaw_quat(yaw: float) -> torch.Tensor:
    return torch.tensor([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def _rv_quat(rv) -> torch.Tensor:
    return matrix_to_quat(rotvec_matrix(torch.as_tensor(rv, dtype=torch.float32)))


def _best_axis(prim: Primitive, quat: torch.Tensor, world_dir: torch.Tensor, normal: torch.Tensor) -> torch.Tensor:
    """Object-frame unit axis perpendicular to ``normal`` closest to ``world_dir``: a face axis for boxes."""
    local = quat_apply(quat_conj(quat), world_dir)
    local = local - (local @ normal) * normal
    if prim.kind == "box":
        axes = torch.cat([torch.eye(3), -torch.eye(3)])
        axes = axes[(axes @ normal).abs() < 0.5]
        return axes[int((axes @ local).argmax())]
    return torch.nn.functional.normalize(local, dim=0)


def _wrap_spec(
    prim: Primitive, quat: torch.Tensor, normal: torch.Tensor, forward: torch.Tensor, latitude: float = 0.0, **kw
) -> GraspSpec:
    """A wrap grasp from the object-frame face ``normal`` with the fingers towards world ``forward``.

    Contacts lie 35 % of the object's extent along ``normal`` (1.2-3.5 cm) below its extreme, on a sphere at
    ``latitude`` (rad) above its equator; two to four fingers oppose the thumb, depending on the width available.
    """
    axis = _best_axis(prim, quat, forward, normal)
    extent = 2 * extent_along(prim, normal)
    if prim.kind == "sphere":
        depth = prim.size[0] * (1 - math.sin(latitude))
    else:
        depth = min(max(0.35 * extent, 0.012), 0.035, extent - 0.012)
    lateral = torch.linalg.cross(normal, axis)
    centre = normal * (extent / 2 - depth)
    width = extent_along(prim, lateral, centre) + extent_along(prim, -lateral, centre)
    fingers = 2 if width < 0.05 else 3 if width < 0.065 else 4
    if prim.kind == "sphere":  # a ball's curvature leaves room for at most three fingers opposite the thumb
        fingers = 2 if width < 0.06 else 3
    return GraspSpec("wrap", normal, axis, depth=depth, fingers=fingers, **kw)


def _press_spec(
    prim: Primitive, quat: torch.Tensor, world_normal: torch.Tensor, forward: torch.Tensor, mode: str = "press"
) -> GraspSpec:
    """A ``press`` (fingertips) or ``flat`` (palm and finger pads) grasp on the side of a large object facing
    ``world_normal``, fingers towards world ``forward``."""
    local = quat_apply(quat_conj(quat), world_normal)
    if prim.kind == "box":
        axes = torch.cat([torch.eye(3), -torch.eye(3)])
        normal = axes[int((axes @ local).argmax())]
    else:
        normal = torch.nn.functional.normalize(local - local[2] * torch.tensor([0.0, 0.0, 1.0]), dim=0)
    return GraspSpec(mode, normal, _best_axis(prim, quat, forward, normal))


def _approach(
    plan: HandPlan,
    gen: torch.Generator,
    t_start: float,
    t_pre: float,
    home: torch.Tensor,
    back: float = 0.06,
    hover: float = 0.08,
) -> None:
    """Wrist keyframes of the approach: rest at ``home`` until ``t_start``, pass a hover point (``hover`` m above
    and ``back`` m further out than the pre-grasp), reach the pre-grasp (``back`` m behind the palm) at ``t_pre``,
    then move in along the palm normal to the grasp (at ``plan.t_attach``)."""
    g = plan.grasp
    pre = g.wrist_pos + back * g.palm_normal
    above = pre + back * g.palm_normal + torch.tensor([0.0, 0.0, hover])
    quat0 = quat_mul(_rv_quat(0.25 * torch.randn(3, generator=gen)), g.wrist_quat)
    t_hover = t_start + 0.65 * (t_pre - t_start)
    plan.before = [
        (0.0, home, quat0),
        (t_start, home, quat0),
        (t_hover, above, g.wrist_quat),
        (t_pre, pre, g.wrist_quat),
    ]


def _retreat(plan: HandPlan, t_end: float, back: float = 0.07) -> None:
    """Wrist keyframes after release: back off along the palm normal and up."""
    o_pos, o_quat = plan.obj.at(torch.tensor([plan.t_attach, plan.t_detach]))
    n = quat_apply(quat_mul(o_quat[1], quat_conj(o_quat[0])), plan.grasp.palm_normal)
    up = torch.tensor([0.0, 0.0, 1.0])
    t_mid = plan.t_detach + 0.6 * (t_end - plan.t_detach)
    plan.after_offset = [(t_mid, back * n + 0.03 * up), (t_end, back * n + 0.06 * up)]


def _joint_keys(plan: HandPlan, gen: torch.Generator, t_pre: float, t_release_end: float, t_end: float) -> None:
    """Joint keyframes: relaxed, opened at the pre-grasp, closed over ``hold``, opened again, relaxed."""
    g = plan.grasp
    relaxed = random_pose(gen, ("relaxed", "flat"), noise=0.05)
    t_closed, t_release = plan.hold
    plan.joints = [
        (0.0, relaxed),
        (t_pre, g.q_open),
        (plan.t_attach, g.q_open),
        (t_closed, g.q),
        (t_release, g.q),
        (t_release_end, g.q_open),
        (t_release_end + 0.3 * (t_end - t_release_end), g.q_open),
        (t_end, relaxed),
    ]


def _carry_keys(
    obj: ObjectPlan,
    t: dict[str, float],
    lift: float,
    place_xy: tuple[float, float],
    yaw: float,
    tilt: torch.Tensor,
) -> None:
    """Object keyframes of a pick-and-place: rest, lift, move while rotated by ``tilt`` (rotation vector), put
    down at ``place_xy`` turned by ``yaw``, rest."""
    p0, q0 = obj.pos[0], obj.quat[0]
    up = torch.tensor([0.0, 0.0, lift])
    q_place = quat_mul(_yaw_quat(yaw), q0)
    q_move = quat_mul(_rv_quat(tilt), quat_mul(_yaw_quat(yaw / 2), q0))
    p_place = torch.tensor([place_xy[0], place_xy[1], float(p0[2])])
    p_move = (p0 + p_place) / 2 + up * 1.15
    obj.add(t["closed"], p0, q0)
    obj.add(t["lift"], p0 + up, q0)
    obj.add(t["move"], p_move, q_move)
    obj.add(t["above"], p_place + up, q_place)
    obj.add(t["place"], p_place, q_place)
    obj.add(t["end"], p_place, q_place)


#: phase times of the pick-and-place tasks, as fractions of the duration
PICK_PLACE = {
    "pre": 0.15,
    "grasp": 0.24,
    "closed": 0.32,
    "lift": 0.44,
    "move": 0.58,
    "above": 0.70,
    "place": 0.79,
    "released": 0.87,
    "end": 1.0,
}


def _pick_place_plan(
    side: str, obj: ObjectPlan, spec: GraspSpec, gen: torch.Generator, times: dict[str, float], home: torch.Tensor
) -> HandPlan:
    """Solve the grasp of ``obj`` (at its first keyframe) and key one hand's pick-and-place around it."""
    grasp = solve_grasp(side, obj.prim, obj.pos[0], obj.quat[0], spec, gen)
    plan = HandPlan(side, grasp, obj, times["grasp"], times["released"], (times["closed"], times["place"]))
    _approach(plan, gen, 0.0, times["pre"], home)
    _retreat(plan, times["end"])
    _joint_keys(plan, gen, times["pre"], times["released"], times["end"])
    return plan


def _home(side: str, gen: torch.Generator) -> torch.Tensor:
    """A random starting wrist position on ``side``'s half of the workspace (m)."""
    sx = 1.0 if side == "right" else -1.0
    return torch.tensor([sx * _u(gen, 0.18, 0.28), _u(gen, -0.16, -0.08), _u(gen, 0.18, 0.26)])


def _times(fractions: dict[str, float], seconds: float, shift: float = 0.0) -> dict[str, float]:
    return {k: min(max(v + shift * (k != "end"), 0.0), 1.0) * seconds for k, v in fractions.items()}


def single_task(
    gen: torch.Generator, seconds: float, side: str, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """One hand picks a graspable object from the table, lifts, moves and rotates it, places it and lets go."""
    prim = sample_primitive(gen, shape)
    sx = 1.0 if side == "right" else -1.0
    start_xy = (sx * _u(gen, 0.05, 0.15), _u(gen, 0.0, 0.10))
    pos, quat = rest_pose(prim, start_xy, _u(gen, -math.pi, math.pi))
    obj = ObjectPlan("object", prim, [0.0], [pos], [quat])
    spec = _wrap_spec(prim, quat, torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0]))
    times = _times(PICK_PLACE, seconds)
    dxy = (sx * _u(gen, -0.08, 0.08), _u(gen, 0.04, 0.10))
    tilt = torch.nn.functional.normalize(torch.randn(3, generator=gen), dim=0) * _u(gen, 0.3, 0.7)
    _carry_keys(obj, times, _u(gen, 0.10, 0.16), (start_xy[0] + dxy[0], start_xy[1] + dxy[1]), _u(gen, -0.8, 0.8), tilt)
    plan = _pick_place_plan(side, obj, spec, gen, times, _home(side, gen))
    return [plan], [obj], f"single: {side} hand grasps a {shape}, lifts, rotates, places"


def bimanual_lift_task(
    gen: torch.Generator, seconds: float, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """Both hands hold a large object between their flat palms from its sides, lift it, turn it, put it down and
    let go."""
    prim = sample_primitive(gen, shape, large=True)
    pos, quat = rest_pose(prim, (_u(gen, -0.03, 0.03), _u(gen, 0.05, 0.12)), _u(gen, -0.3, 0.3))
    obj = ObjectPlan("object", prim, [0.0], [pos], [quat])
    times = _times(PICK_PLACE, seconds)
    tilt = torch.tensor([0.0, 1.0, 0.0]) * _u(gen, -0.15, 0.15)
    place = (float(pos[0]) + _u(gen, -0.05, 0.05), float(pos[1]) + _u(gen, -0.03, 0.05))
    _carry_keys(obj, times, _u(gen, 0.10, 0.15), place, _u(gen, -0.5, 0.5), tilt)
    plans = []
    for side, sx in (("right", 1.0), ("left", -1.0)):
        spec = _press_spec(prim, quat, torch.tensor([sx, 0.0, 0.0]), torch.tensor([0.0, 1.0, 0.0]), "flat")
        plans.append(_pick_place_plan(side, obj, spec, gen, times, _home(side, gen)))
    return plans, [obj], f"bimanual_lift: both hands lift a large {shape}, turn it, place it"


def bimanual_two_task(
    gen: torch.Generator, seconds: float, shapes: tuple[str, str]
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """Each hand picks, moves and places its own graspable object (slightly offset in time)."""
    plans, objects = [], []
    for side, sx, shape in (("right", 1.0, shapes[0]), ("left", -1.0, shapes[1])):
        prim = sample_primitive(gen, shape)
        start_xy = (sx * _u(gen, 0.10, 0.18), _u(gen, 0.0, 0.10))
        pos, quat = rest_pose(prim, start_xy, _u(gen, -math.pi, math.pi))
        obj = ObjectPlan(f"object_{side}", prim, [0.0], [pos], [quat])
        spec = _wrap_spec(prim, quat, torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0]))
        times = _times(PICK_PLACE, seconds, shift=_u(gen, -0.04, 0.04))
        tilt = torch.nn.functional.normalize(torch.randn(3, generator=gen), dim=0) * _u(gen, 0.2, 0.5)
        place = (sx * _u(gen, 0.10, 0.20), start_xy[1] + _u(gen, 0.03, 0.08))
        _carry_keys(obj, times, _u(gen, 0.10, 0.15), place, _u(gen, -0.8, 0.8), tilt)
        plans.append(_pick_place_plan(side, obj, spec, gen, times, _home(side, gen)))
        objects.append(obj)
    return plans, objects, f"bimanual_two: right hand moves a {shapes[0]}, left hand moves a {shapes[1]}"


#: phase times of the handover, as fractions of the duration
HANDOVER = {
    "g_pre": 0.10,
    "g_grasp": 0.17,
    "g_closed": 0.23,
    "lift": 0.31,
    "meet": 0.42,
    "r_start": 0.26,
    "r_pre": 0.45,
    "r_grasp": 0.51,
    "r_closed": 0.57,
    "g_release": 0.58,
    "g_released": 0.64,
    "above": 0.80,
    "place": 0.88,
    "r_released": 0.94,
    "end": 1.0,
}


def handover_task(
    gen: torch.Generator, seconds: float, giver: str, shape: str
) -> tuple[list[HandPlan], list[ObjectPlan], str]:
    """The giver picks the object from the table, lifts it and turns it (palm towards its own side) in front of
    the body; the receiver grasps the other end, the giver lets go, the receiver turns it once more (the object
    ends upside down), places it on its own side and lets go."""
    receiver = "left" if giver == "right" else "right"
    sx = 1.0 if giver == "right" else -1.0
    t = _times(HANDOVER, seconds)
    prim = sample_primitive(gen, shape)
    pos0, quat0 = rest_pose(prim, (sx * _u(gen, 0.12, 0.18), _u(gen, 0.02, 0.08)), _u(gen, -0.4, 0.4))
    obj = ObjectPlan("object", prim, [0.0], [pos0], [quat0])
    up, forward = torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, 1.0, 0.0])
    g_spec = _wrap_spec(prim, quat0, up, forward, latitude=math.radians(25))
    g_grasp = solve_grasp(giver, prim, pos0, quat0, g_spec, gen)
    # the turn: 90 degrees about the giver's finger direction, bringing its palm to its own side
    axis = torch.nn.functional.normalize(quat_apply(quat0, g_spec.axis) * torch.tensor([1.0, 1.0, 0.0]), dim=0)
    sign = 1.0 if float(torch.linalg.cross(axis, up)[0]) * sx > 0 else -1.0
    turn = _rv_quat(axis * sign * math.pi / 2)
    meet = torch.tensor([_u(gen, -0.02, 0.02), _u(gen, 0.02, 0.08), _u(gen, 0.18, 0.24)])
    q_meet = quat_mul(turn, quat0)
    obj.add(t["g_closed"], pos0, quat0)
    obj.add(t["lift"], pos0 + torch.tensor([0.0, 0.0, 0.08]), quat0)
    obj.add(t["meet"], meet, q_meet)
    obj.add(t["g_released"], meet, q_meet)
    # the receiver grasps the former bottom, fingers up, keeping clear of the giver's hand
    g_plan = HandPlan(giver, g_grasp, obj, t["g_grasp"], t["g_released"], (t["g_closed"], t["g_release"]))
    g_pos, g_quat = attached_wrist(g_plan, torch.tensor([t["meet"]]))
    avoid = skeleton_points(mano_keypoints(giver, g_grasp.q[None], g_pos, g_quat))[0]
    r_spec = _wrap_spec(prim, q_meet, -up, up, latitude=math.radians(25), avoid=avoid, table=False)
    r_grasp = solve_grasp(receiver, prim, meet, q_meet, r_spec, gen)
    q_end = quat_mul(turn, q_meet)
    p_end = torch.tensor([-sx * _u(gen, 0.12, 0.20), _u(gen, 0.0, 0.10), 0.0])
    p_end[2] = -float(prim.lowest_z(p_end[None], q_end[None])[0])
    obj.add(t["above"], p_end + torch.tensor([0.0, 0.0, 0.08]), q_end)
    obj.add(t["place"], p_end, q_end)
    obj.add(t["end"], p_end, q_end)
    r_plan = HandPlan(receiver, r_grasp, obj, t["r_grasp"], t["r_released"], (t["r_closed"], t["place"]))
    _approach(g_plan, gen, 0.0, t["g_pre"], _home(giver, gen))
    _retreat(g_plan, t["end"] * 0.8 + t["g_released"] * 0.2)
    _joint_keys(g_plan, gen, t["g_pre"], t["g_released"], t["end"])
    _approach(r_plan, gen, t["r_start"], t["r_pre"], _home(receiver, gen))
    _retreat(r_plan, t["end"])
    _joint_keys(r_plan, gen, t["r_pre"], t["r_released"], t["end"])
    return [g_plan, r_plan], [obj], f"handover: {giver} hand passes a {shape} to the {receiver} hand, which places it"
