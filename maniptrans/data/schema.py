"""The one trajectory schema every later stage sees (DESIGN.md "Data model").

Units: metres, radians, seconds; quaternions wxyz; world frame z up with the table top at z = 0. Every tensor
has the frame dimension ``T`` first (the tensorclass batch dimension), so ``seq[10:70]`` crops everything.
Velocities are world-frame.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, tensorclass

from maniptrans.config import KEYPOINT_NAMES

NUM_KEYPOINTS = len(KEYPOINT_NAMES)


@tensorclass
class HandTrajectory:
    """One hand over ``T`` frames.

    Attributes:
        wrist_pos: ``(T, 3)`` wrist position (m); the ManipTrans-shifted wrist keypoint when the shift is on.
        wrist_quat: ``(T, 4)`` wrist orientation (wxyz), MANO's wrist frame (right: fingers -x, palm -y).
        wrist_lin_vel: ``(T, 3)`` m/s.
        wrist_ang_vel: ``(T, 3)`` rad/s.
        joints: ``(T, 21, 3)`` keypoints in the order of ``maniptrans.config.KEYPOINT_NAMES`` (m).
        joints_vel: ``(T, 21, 3)`` m/s.
        tip_object_dist: ``(T, 5)`` fingertip (thumb..pinky) to nearest object surface (m); ``inf`` without
            objects.
        side: ``"right"`` or ``"left"``.
    """

    wrist_pos: torch.Tensor
    wrist_quat: torch.Tensor
    wrist_lin_vel: torch.Tensor
    wrist_ang_vel: torch.Tensor
    joints: torch.Tensor
    joints_vel: torch.Tensor
    tip_object_dist: torch.Tensor
    side: str


@tensorclass
class ObjectTrajectory:
    """One rigid (optionally articulated) object over ``T`` frames.

    Attributes:
        pos: ``(T, 3)`` object frame origin (m).
        quat: ``(T, 4)`` orientation (wxyz).
        lin_vel: ``(T, 3)`` m/s.
        ang_vel: ``(T, 3)`` rad/s.
        articulation: ``(T,)`` articulation angle (rad, ARCTIC) or None.
        articulation_vel: ``(T,)`` rad/s or None.
        mesh_path: the object mesh in its own frame (m); relative paths are relative to the sequence file. For an
            articulated object, the base's.
        mass: kg; ``nan`` means "from density" (200 kg/m^3, at most 0.5 kg). For an articulated object, the base's.
        name: object id.
        part_mesh_path: an articulated object's moving part (m, in the base frame at joint value 0 once shifted
            by the joint's ``part_pos``); empty for a rigid object.
        joint: an articulated object's joint as JSON (:func:`maniptrans.data.articulated.joint_json`: type, axis,
            anchor, range, part mass and placement); empty for a rigid object.
    """

    pos: torch.Tensor
    quat: torch.Tensor
    lin_vel: torch.Tensor
    ang_vel: torch.Tensor
    articulation: torch.Tensor | None = None
    articulation_vel: torch.Tensor | None = None
    mesh_path: str = ""
    mass: float = float("nan")
    name: str = "object"
    part_mesh_path: str = ""
    joint: str = ""

    @property
    def articulated(self) -> bool:
        """A base and a moving part (``part_mesh_path`` and ``joint`` set; ``articulation`` is its joint value)."""
        return bool(self.part_mesh_path)


@tensorclass
class Sequence:
    """One or two hands and zero to two objects over ``T`` frames at ``fps``.

    Attributes:
        hands: ``TensorDict`` ``{"right": HandTrajectory, "left": HandTrajectory}`` (one or both).
        objects: ``TensorDict`` ``{name: ObjectTrajectory}`` (zero to two).
        name: sequence id.
        fps: frames per second.
        source: where it came from (loader name and file).
        description: free text (task, intent).
    """

    hands: TensorDict
    objects: TensorDict
    name: str
    fps: float
    source: str = ""
    description: str = ""

    @property
    def num_frames(self) -> int:
        """Number of frames ``T``."""
        return int(self.batch_size[0])

    @property
    def sides(self) -> list[str]:
        """Hands present, right first."""
        return [s for s in ("right", "left") if s in self.hands.keys()]

    @property
    def object_names(self) -> list[str]:
        """Objects present, in insertion order."""
        return list(self.objects.keys())

    @property
    def duration(self) -> float:
        """Seconds covered (``(T - 1) / fps``)."""
        return (self.num_frames - 1) / self.fps


#: how far a quaternion's norm may be from 1 (float32 data written by other tools drift a little)
QUAT_NORM_TOLERANCE = 1e-2


def _check_unit_quaternions(label: str, quat: torch.Tensor) -> None:
    norm = quat.double().norm(dim=-1)
    bad = ~((norm - 1).abs() <= QUAT_NORM_TOLERANCE)  # NaN counts as bad
    if bad.any():
        frames = bad.nonzero().flatten().tolist()
        raise ValueError(
            f"{label} is not a unit quaternion in {len(frames)} frames (first {frames[:5]}, norms "
            f"{[round(float(norm[f]), 4) for f in frames[:5]]}); expected wxyz with norm 1"
        )


def make_sequence(
    hands: dict[str, HandTrajectory], objects: dict[str, ObjectTrajectory] | None = None, **meta
) -> Sequence:
    """Assemble a :class:`Sequence` from per-hand and per-object trajectories of equal length.

    Raises:
        ValueError: no hand, more than two objects, lengths that differ, or an orientation that is not a unit
            quaternion (an all-zero or NaN wrist quaternion would turn retargeting into NaN); the message names
            the hand or object and the first bad frames.
    """
    objects = objects or {}
    if not hands:
        raise ValueError("a sequence needs at least one hand")
    if len(objects) > 2:
        raise ValueError(f"a sequence holds at most two objects, got {len(objects)}")
    lengths = {k: v.batch_size[0] for k, v in {**hands, **objects}.items()}
    if len(set(lengths.values())) != 1:
        raise ValueError(f"hands and objects must have the same number of frames, got {lengths}")
    T = next(iter(lengths.values()))
    for label, quat in [(f"hand '{k}' wrist_quat", v.wrist_quat) for k, v in hands.items()] + [
        (f"object '{k}' quat", v.quat) for k, v in objects.items()
    ]:
        _check_unit_quaternions(label, quat)
    return Sequence(
        hands=TensorDict(dict(hands), batch_size=[T]),
        objects=TensorDict(dict(objects), batch_size=[T]),
        batch_size=[T],
        **meta,
    )
