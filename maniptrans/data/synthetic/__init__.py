"""Synthetic hand and hand-object motion, deterministic from a seed (the ``synthetic`` loader).

Two products, both built on the articulated MANO hand (``load_embodiment("mano")``, batched torch FK):

- **hand-only** motion for imitator pre-training: the 21 MANO keypoints animated with smooth wrist paths in SE(3)
  (sums of sinusoids in position inside a workspace above the table and in rotation-vector space) and finger motion
  blended (minimum jerk) between natural poses of the 22-DoF joint space (open, relaxed, fist, point, pinch, grasp,
  ...) with small random variation;
- **hand-object** sequences for the residual stage: a box, cylinder or sphere on the table, grasped by one or two
  hands (approach, grasp, lift, move/rotate, place, release). Grasps are solved by a small batched torch
  optimisation of the wrist pose and the 22 joint angles that puts the contacting fingertips on the object surface
  (analytic signed distances), keeps the other keypoints out of the object and above the table; while carried the
  object moves rigidly with the grasping hand(s).

Frames and units follow DESIGN.md: metres, radians, wxyz quaternions, world z up with the table top at z = 0.
``HandTrajectory.wrist_pos``/``wrist_quat`` are the MANO wrist frame (the FK root); keypoint 0 is MANO joint 0
(the root position, *unshifted*, as the MANO loaders deliver it; the preprocessing chain applies the ManipTrans
wrist shift, after which it equals the mano embodiment's own keypoint 0).

Everything draws from a local ``torch.Generator`` seeded per sequence from ``cfg.seed`` and the sequence index;
no global random state is touched.
"""

from __future__ import annotations

import torch

from maniptrans.config import TIPS, SyntheticDataConfig
from maniptrans.data.preprocess import make_hand, make_object
from maniptrans.data.schema import Sequence, make_sequence
from maniptrans.data.synthetic.articulated import PartPlan, bottle_cap_task, box_lid_task, laptop_task
from maniptrans.data.synthetic.common import FPS, KINDS, PALM, SHAPES, SIDES, WORKSPACE
from maniptrans.data.synthetic.hand import bone_lengths, mano_hand, mano_keypoints, skeleton_points
from maniptrans.data.synthetic.motion import hand_only_sequence, hand_only_trajectory, interpolate_keyframes, min_jerk
from maniptrans.data.synthetic.plans import (
    HandPlan,
    ObjectPlan,
    SequenceInfo,
    bimanual_lift_task,
    bimanual_two_task,
    handover_task,
    render_hand,
    single_task,
)
from maniptrans.data.synthetic.primitives import Primitive, sample_primitive, tip_object_distance

#: the package's API (the modules: common, hand, motion, primitives, grasps, plans)
__all__ = [
    "FPS",
    "PALM",
    "SHAPES",
    "SIDES",
    "ALL_TASKS",
    "ARTICULATED_TASKS",
    "TASKS",
    "TASK_PLANS",
    "WORKSPACE",
    "Primitive",
    "SequenceInfo",
    "bone_lengths",
    "generate",
    "hand_object_sequence",
    "hand_only_sequence",
    "hand_only_trajectory",
    "interpolate_keyframes",
    "mano_hand",
    "mano_keypoints",
    "min_jerk",
    "sample_primitive",
    "sequence_generator",
    "skeleton_points",
]

#: each task's plan from ``(gen, seconds, pick, sides, shapes)``, ``pick(options)`` drawing one option
TASK_PLANS = {
    "single": lambda gen, seconds, pick, sides, shapes: single_task(gen, seconds, pick(sides), pick(shapes)),
    "bimanual_lift": lambda gen, seconds, pick, sides, shapes: bimanual_lift_task(gen, seconds, pick(shapes)),
    "bimanual_two": lambda gen, seconds, pick, sides, shapes: bimanual_two_task(
        gen, seconds, (pick(shapes), pick(shapes))
    ),
    "handover": lambda gen, seconds, pick, sides, shapes: handover_task(gen, seconds, pick(sides), pick(shapes)),
    # articulated objects (a base and a hinged part; data/synthetic/articulated.py)
    "box_lid_open": box_lid_task,
    "laptop_open": laptop_task,
    "bottle_cap": bottle_cap_task,
}
#: the tasks on articulated objects (a base and a hinged part, :mod:`maniptrans.data.synthetic.articulated`)
ARTICULATED_TASKS = ("box_lid_open", "laptop_open", "bottle_cap")
#: the tasks on rigid objects
TASKS = tuple(t for t in TASK_PLANS if t not in ARTICULATED_TASKS)
ALL_TASKS = tuple(TASK_PLANS)


# --------------------------------------------------------------------------------------------- assembly
def assemble(
    plans: list[HandPlan], objects: list[ObjectPlan], num_frames: int, fps: float, **meta
) -> tuple[Sequence, dict[str, tuple[int, int]]]:
    """Render plans into a :class:`Sequence` (keypoints by FK, velocities, fingertip-surface distances).

    Returns:
        The sequence and, per side, the inclusive frame range of its closed grasp.
    """
    t = torch.arange(num_frames, dtype=torch.float32) / fps
    obj_traj = {o.name: (o.prim, *o.at(t)) for o in objects}
    hands, hold = {}, {}
    for plan in sorted(plans, key=lambda p: SIDES.index(p.side)):
        q, pos, quat = render_hand(plan, t)
        joints = mano_keypoints(plan.side, q, pos, quat)
        hand = make_hand(joints, quat, fps, plan.side, wrist_pos=pos)
        hand.tip_object_dist = tip_object_distance(joints[:, list(TIPS)], list(obj_traj.values()))
        hands[plan.side] = hand
        inside = ((t >= plan.hold[0] - 1e-6) & (t <= plan.hold[1] + 1e-6)).nonzero()[:, 0]
        hold[plan.side] = (int(inside[0]), int(inside[-1]))
    parts = {o.base.name: o for o in objects if isinstance(o, PartPlan)}  # base name -> its hinged part
    objs = {}
    for name, (prim, pos, quat) in obj_traj.items():
        if any(name == p.name for p in parts.values()):
            continue  # a part belongs to its base's trajectory
        part = parts.get(name)
        if part is None:
            objs[name] = make_object(pos, quat, fps, mesh_path=prim.uri, name=name)
        else:
            angle = part.angle(t)
            objs[name] = make_object(
                pos, quat, fps, prim.uri, name, articulation=angle, part_mesh_path=part.prim.uri, joint=part.joint()
            )
    return make_sequence(hands, objs, fps=fps, **meta), hold


def hand_object_sequence(
    task: str,
    gen: torch.Generator,
    seconds: float = 4.0,
    fps: float = FPS,
    shapes: tuple[str, ...] = SHAPES,
    sides: tuple[str, ...] = ("right",),
    name: str = "hand_object",
) -> tuple[Sequence, SequenceInfo]:
    """One hand-object sequence of ``task`` (see :data:`TASKS` and :data:`ARTICULATED_TASKS`) with objects drawn
    from ``shapes`` (the articulated tasks make their own objects).

    ``sides`` picks the hand of ``single`` and the giver of ``handover`` (at random among them); the bimanual
    tasks always use both hands. Phase times are fractions of ``seconds``: 3-6 s give human-like speeds (peak
    wrist speed about 1 m/s at 4 s, twice that at 2 s).

    Returns:
        The sequence (60 fps by default, ``seconds`` long) and its :class:`SequenceInfo`.

    Raises:
        ValueError: unknown task, shape or side.
    """
    _check(task, ALL_TASKS, "task")
    for s in shapes:
        _check(s, SHAPES, "object shape")
    for s in sides:
        _check(s, SIDES, "side")

    def pick(options):
        return options[int(torch.randint(len(options), (1,), generator=gen))]

    plans, objects, desc = TASK_PLANS[task](gen, seconds, pick, sides, shapes)
    T = max(int(round(seconds * fps)) + 1, 2)
    seq, hold = assemble(plans, objects, T, fps, name=name, source="synthetic", description=desc)
    info = SequenceInfo(
        task,
        hold,
        {p.side: p.grasp.contacts for p in plans},
        {p.side: p.obj.name for p in plans},
        receiver=plans[1].side if task == "handover" else None,
        grasps={p.side: p.grasp for p in plans},
    )
    return seq, info


def _check(value: str, options: tuple[str, ...], what: str) -> None:
    if value not in options:
        raise ValueError(f"unknown {what} {value!r}; expected one of {list(options)}")


def sequence_generator(seed: int, index: int) -> torch.Generator:
    """The generator of sequence ``index`` for ``seed`` (independent of how many sequences are made)."""
    return torch.Generator().manual_seed((int(seed) * 1_000_003 + int(index)) % (2**63))


def generate(cfg: SyntheticDataConfig) -> list[Sequence]:
    """The ``synthetic`` loader: ``cfg.num_sequences`` sequences of ``cfg.seconds`` at 60 fps from ``cfg.seed``.

    ``cfg.kind`` ``hand_only`` gives free hand motion of every side in ``cfg.sides``; ``hand_object`` cycles
    through ``cfg.tasks`` with objects drawn from ``cfg.shapes``.

    Raises:
        ValueError: unknown kind, task, shape or side, no sequences or a non-positive duration.
    """
    _check(cfg.kind, KINDS, "synthetic data kind")
    if cfg.num_sequences < 1 or cfg.seconds <= 0:
        raise ValueError(f"need num_sequences >= 1 and seconds > 0, got {cfg.num_sequences} and {cfg.seconds}")
    sides, tasks, shapes = tuple(cfg.sides), tuple(cfg.tasks), tuple(cfg.shapes)
    for values, options, what in ((sides, SIDES, "side"), (tasks, ALL_TASKS, "task"), (shapes, SHAPES, "object shape")):
        if not values:
            raise ValueError(f"the synthetic data config lists no {what}")
        for v in values:
            _check(v, options, what)
    out = []
    for i in range(cfg.num_sequences):
        gen = sequence_generator(cfg.seed, i)
        if cfg.kind == "hand_only":
            name = f"synthetic_hand_only_s{cfg.seed}_{i:03d}"
            seq = hand_only_sequence(gen, cfg.seconds, FPS, sides, name)
        else:
            task = tasks[i % len(tasks)]
            name = f"synthetic_{task}_s{cfg.seed}_{i:03d}"
            seq, _ = hand_object_sequence(task, gen, cfg.seconds, FPS, shapes, sides, name)
        seq.source = f"synthetic(seed={cfg.seed}, index={i})"
        out.append(seq)
    return out
