"""Articulated-object tasks of the generator (issue #16): a base resting on the table and a part on one hinge.

- ``box_lid_open``: the left hand holds a box from its side, flat; the right hand pinches the front lip of its lid
  (thumb under the lip) and swings the lid open by 70-95 degrees about its back edge, holds it, closes it again
  and lets go.
- ``laptop_open``: one hand pinches the front edge of a laptop's screen lying on its base and swings it open by
  95-110 degrees, to the hinge's stop, and lets go (the screen rests against the stop).
- ``bottle_cap``: the left hand holds a bottle around its middle; the right hand grasps its cap from above and
  twists it by 70-100 degrees about the bottle's axis, and lets go.

The part follows its hinge exactly (:class:`PartPlan` computes its pose from the angle profile, so the hand that
holds it moves on the hinge's circle, not on a chord between keyframes). The sequence stores the base as the
object, with the part's primitive, its joint and the angle (see :mod:`maniptrans.data.articulated`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import torch

from maniptrans.data.articulated import joint_json
from maniptrans.data.synthetic.grasps import GraspSpec
from maniptrans.data.synthetic.motion import interpolate_keyframes, rotvec_matrix
from maniptrans.data.synthetic.plans import (
    ObjectPlan,
    _home,
    _pick_place_plan,
    _press_spec,
    _times,
    _u,
    _wrap_spec,
)
from maniptrans.data.synthetic.primitives import Primitive, rest_pose
from maniptrans.geometry import matrix_to_quat, quat_to_matrix


@dataclass
class PartPlan(ObjectPlan):
    """A part on a hinge of a static base: its pose at any time from the angle profile.

    Attributes (besides :class:`ObjectPlan`'s, whose ``times``/``pos``/``quat`` hold the closed pose):
        base: the base's plan (static).
        axis: ``(3,)`` hinge axis, base frame.
        anchor: ``(3,)`` a point on it, base frame (m).
        centre: ``(3,)`` the part primitive's centre at angle 0, base frame (m).
        range: hinge limits (rad).
        angle_times: keyframe times (s) of the angle profile ...
        angles: ... and its values (rad), minimum-jerk between them.
    """

    base: ObjectPlan | None = None
    axis: torch.Tensor = field(default_factory=lambda: torch.tensor([1.0, 0.0, 0.0]))
    anchor: torch.Tensor = field(default_factory=lambda: torch.zeros(3))
    centre: torch.Tensor = field(default_factory=lambda: torch.zeros(3))
    range: tuple[float, float] = (0.0, math.pi)
    angle_times: list[float] = field(default_factory=list)
    angles: list[float] = field(default_factory=list)

    def angle(self, t: torch.Tensor) -> torch.Tensor:
        """The hinge angle ``(T,)`` (rad) at times ``t`` ``(T,)``."""
        return interpolate_keyframes(torch.tensor(self.angle_times), torch.tensor(self.angles)[:, None], t)[:, 0]

    def at(self, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The part primitive's world poses ``(pos (T, 3), quat (T, 4))`` at times ``t``: base pose, then the
        hinge rotation about ``anchor``."""
        b_pos, b_quat = self.base.at(t)
        R_b = quat_to_matrix(b_quat)  # (T, 3, 3)
        R_h = rotvec_matrix(self.angle(t)[:, None] * self.axis)  # (T, 3, 3)
        local = self.anchor + (R_h @ (self.centre - self.anchor)[:, None])[..., 0]
        pos = b_pos + (R_b @ local[..., None])[..., 0]
        return pos, matrix_to_quat(R_b @ R_h)

    def joint(self) -> str:
        """The sequence's joint string (:func:`maniptrans.data.articulated.joint_json`); the part's primitive mesh
        is centred at ``centre``."""
        return joint_json("hinge", self.axis.tolist(), self.anchor.tolist(), self.range, part_pos=self.centre.tolist())


def _static(name: str, prim: Primitive, pos: torch.Tensor, quat: torch.Tensor, seconds: float) -> ObjectPlan:
    return ObjectPlan(name, prim, [0.0, seconds], [pos, pos], [quat, quat])


def _part(base: ObjectPlan, prim: Primitive, axis, anchor, centre, rng, times, angles) -> PartPlan:
    part = PartPlan(f"{base.name}/part", prim, [], [], [], base=base, axis=torch.tensor(axis), range=rng)
    part.anchor, part.centre = torch.tensor(anchor), torch.tensor(centre)
    part.angle_times, part.angles = list(times), list(angles)
    p0, q0 = part.at(torch.zeros(1))
    part.times, part.pos, part.quat = [0.0], [p0[0]], [q0[0]]  # where the grasp is solved
    return part


#: phase times (fractions of the duration) of the hand on the part: pre-grasp, grasp, closed, released, end
#: (the reach takes a quarter of the clip: at 4 s its peak wrist speed is about 1 m/s, as a person's)
PART_HAND = {"pre": 0.24, "grasp": 0.32, "closed": 0.38, "place": 0.84, "released": 0.90, "end": 1.0}
#: the holding hand on the base: it grasps first and lets go last
BASE_HAND = {"pre": 0.18, "grasp": 0.26, "closed": 0.32, "place": 0.90, "released": 0.95, "end": 1.0}


#: the lip pinches reach over the lip at 45 degrees, the forearm well above the table (a robot hand's housing
#: below the wrist would otherwise sit in it)
LIP_PITCH = math.radians(45.0)
#: a box lid's lip (m) beyond the box's front, and how far from its edge the pinch holds it: a 1.2 cm pinch of a 3 cm
#: lip let the lid slip out of the Inspire's thumb mid-swing (tip errors of 1.5 cm are the hand's norm)
LID_OVERHANG, LID_PINCH = 0.04, 0.02


def _lip_pinch(axis_up: torch.Tensor, front: torch.Tensor, depth: float = 0.012, pitch: float = 0.0) -> GraspSpec:
    """A pinch of a plate's front lip: index and middle on the ``axis_up`` side, the thumb on the other, the palm
    towards ``-front`` with the fingers tilted ``pitch`` (rad) from ``axis_up`` towards the plate."""
    return GraspSpec("wrap", front, axis_up, depth=depth, fingers=2, pitch=pitch)


def box_lid_task(gen: torch.Generator, seconds: float, pick, sides, shapes):
    """The left hand holds the box flat from its side; the right hand opens its lid, holds it, closes it."""
    bx, by, bz = _u(gen, 0.16, 0.22), _u(gen, 0.11, 0.15), _u(gen, 0.10, 0.14)
    lid = Primitive("box", (round(bx, 4), round(by + LID_OVERHANG, 4), 0.012))
    base_prim = Primitive("box", (round(bx, 4), round(by, 4), round(bz, 4)))
    pos, quat = rest_pose(base_prim, (_u(gen, -0.03, 0.03), _u(gen, 0.04, 0.10)), _u(gen, -0.3, 0.3))
    base = _static("object", base_prim, pos, quat, seconds)
    t = _times(PART_HAND, seconds)
    opened = math.radians(_u(gen, 70.0, 95.0))
    span = t["place"] - t["closed"]
    times = [0.0, t["closed"] + 0.05 * span, t["closed"] + 0.55 * span, t["closed"] + 0.68 * span, t["place"]]
    # the hinge runs along the back top edge (+y); the lid overhangs the front (-y), so a thumb fits under
    part = _part(
        base,
        lid,
        axis=[-1.0, 0.0, 0.0],
        anchor=[0.0, by / 2, bz / 2],
        centre=[0.0, -LID_OVERHANG / 2, bz / 2 + 0.006],
        rng=(0.0, math.radians(120.0)),
        times=times,
        angles=[0.0, 0.0, opened, opened, 0.02],
    )
    right = _pick_place_plan(
        "right",
        part,
        _lip_pinch(torch.tensor([0.0, 0.0, 1.0]), torch.tensor([0.0, -1.0, 0.0]), depth=LID_PINCH, pitch=LIP_PITCH),
        gen,
        t,
        _home("right", gen),
    )
    spec = _press_spec(base_prim, quat, torch.tensor([-1.0, 0.0, 0.0]), torch.tensor([0.0, 1.0, 0.0]), "flat")
    left = _pick_place_plan("left", base, spec, gen, _times(BASE_HAND, seconds), _home("left", gen))
    desc = f"box_lid_open: left hand holds a box, right hand opens its lid by {math.degrees(opened):.0f} deg"
    return [right, left], [base, part], desc


def laptop_task(gen: torch.Generator, seconds: float, pick, sides, shapes):
    """One hand swings a laptop's screen open to the hinge's stop and lets go."""
    side = pick(sides)
    bx, by = _u(gen, 0.28, 0.33), _u(gen, 0.19, 0.22)
    base_prim = Primitive("box", (round(bx, 4), round(by, 4), 0.024))
    screen = Primitive("box", (round(bx, 4), round(by + 0.025, 4), 0.008))
    sx = 1.0 if side == "right" else -1.0
    pos, quat = rest_pose(base_prim, (sx * _u(gen, 0.0, 0.04), _u(gen, 0.06, 0.10)), _u(gen, -0.25, 0.25))
    base = _static("object", base_prim, pos, quat, seconds)
    t = _times({**PART_HAND, "place": 0.78, "released": 0.86}, seconds)
    opened = math.radians(_u(gen, 95.0, 110.0))
    times = [0.0, t["closed"] + 0.02 * seconds, t["place"] - 0.05 * seconds, t["place"]]
    part = _part(
        base,
        screen,
        axis=[-1.0, 0.0, 0.0],
        anchor=[0.0, by / 2, 0.012],
        centre=[0.0, -0.0125, 0.016],
        rng=(0.0, opened),  # the stop: the screen rests there once let go
        times=times,
        angles=[0.0, 0.0, opened, opened],
    )
    # fingertips under the screen's front lip, the thumb on top (the base leaves no room for a thumb underneath)
    spec = _lip_pinch(torch.tensor([0.0, 0.0, -1.0]), torch.tensor([0.0, -1.0, 0.0]), pitch=LIP_PITCH)
    plan = _pick_place_plan(side, part, spec, gen, t, _home(side, gen))
    return [plan], [base, part], f"laptop_open: {side} hand opens a laptop by {math.degrees(opened):.0f} deg"


def bottle_cap_task(gen: torch.Generator, seconds: float, pick, sides, shapes):
    """The left hand holds a bottle; the right hand twists its cap by 70-100 degrees and lets go."""
    r, h = _u(gen, 0.03, 0.038), _u(gen, 0.14, 0.18)
    cap_r, cap_h = round(r + 0.002, 4), 0.025
    bottle = Primitive("cylinder", (round(r, 4), round(h, 4)))
    cap = Primitive("cylinder", (cap_r, cap_h))
    pos, quat = rest_pose(bottle, (_u(gen, -0.02, 0.04), _u(gen, 0.04, 0.08)), _u(gen, -math.pi, math.pi))
    base = _static("object", bottle, pos, quat, seconds)
    t = _times(PART_HAND, seconds)
    twist = math.radians(_u(gen, 70.0, 100.0))
    span = t["place"] - t["closed"]
    part = _part(
        base,
        cap,
        axis=[0.0, 0.0, 1.0],
        anchor=[0.0, 0.0, h / 2],
        centre=[0.0, 0.0, h / 2 + cap_h / 2],
        rng=(-math.pi, math.pi),
        times=[0.0, t["closed"] + 0.05 * span, t["place"] - 0.1 * span],
        angles=[0.0, 0.0, twist],
    )
    up = torch.tensor([0.0, 0.0, 1.0])
    cap_spec = _wrap_spec(cap, part.quat[0], up, torch.tensor([0.0, 1.0, 0.0]))
    right = _pick_place_plan("right", part, cap_spec, gen, t, _home("right", gen))
    side_spec = _wrap_spec(bottle, quat, torch.tensor([-1.0, 0.0, 0.0]), torch.tensor([0.0, 1.0, 0.0]))
    left = _pick_place_plan("left", base, side_spec, gen, _times(BASE_HAND, seconds), _home("left", gen))
    return [right, left], [base, part], "bottle_cap: left hand holds a bottle, right hand twists its cap"
