"""The rollout record: one episode of a robot hand (or two) tracking a reference, as plain numpy arrays.

Everything downstream of a rollout reads this record and nothing else: the metrics (``eval/metrics.py``), the
DexManipNet export (``export/dexmanipnet.py``), videos and plots. Another method's output converted to it is scored
by the same code. Frame 0 is the state right after the reset at ``start_frame`` of the reference; frame ``i`` is the
state after ``i`` control steps, compared with reference frame ``start_frame + i``. Units: metres, radians, seconds;
quaternions wxyz; world frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SIDE_TAGS = {"right": "rh", "left": "lh"}


@dataclass
class HandRollout:
    """One simulated hand over ``T`` frames.

    Attributes:
        side: ``"right"`` or ``"left"``.
        joint_names: the ``n`` actuated joints, in the order of ``q``.
        body_names: the ``B`` bodies of the hand, in the order of ``joint_state``.
        q: ``(T, n)`` joint angles (rad).
        dq: ``(T, n)`` joint velocities (rad/s).
        state: ``(T, 13)`` root pose and velocity: position (m), quaternion, linear (m/s) and angular (rad/s) velocity.
        joint_state: ``(T, B, 13)`` the same for every body of the hand.
        tip_force: ``(T, 5, 3)`` net contact force (N) on each contact body from the objects.
        keypoints: ``(T, P, 3)`` simulated points of the keypoint map (wrist included).
        ref_keypoints: ``(T, P, 3)`` their reference positions.
        tips: ``(T, 5, 3)`` simulated fingertips (thumb, index, middle, ring, pinky).
        ref_tips: ``(T, 5, 3)`` reference fingertips.
        human_keypoints: ``(T, 21, 3)`` the reference human keypoints (REFERENCE.md order), for drawing.
    """

    side: str
    joint_names: list[str]
    body_names: list[str]
    q: np.ndarray
    dq: np.ndarray
    state: np.ndarray
    joint_state: np.ndarray
    tip_force: np.ndarray
    keypoints: np.ndarray
    ref_keypoints: np.ndarray
    tips: np.ndarray
    ref_tips: np.ndarray
    human_keypoints: np.ndarray

    @property
    def tag(self) -> str:
        """``"rh"`` or ``"lh"`` (the DexManipNet suffix)."""
        return SIDE_TAGS[self.side]


@dataclass
class ObjectRollout:
    """One manipulated object over ``T`` frames.

    Attributes:
        name: object name in the sequence.
        mesh_path: its mesh (file path or primitive URI), as the sequence gives it.
        state: ``(T, 13)`` simulated pose and velocity (as :attr:`HandRollout.state`).
        ref_pos: ``(T, 3)`` reference position (m).
        ref_quat: ``(T, 4)`` reference orientation (wxyz).
    """

    name: str
    mesh_path: str
    state: np.ndarray
    ref_pos: np.ndarray
    ref_quat: np.ndarray


@dataclass
class Rollout:
    """One episode.

    Attributes:
        sequence: reference sequence name.
        embodiment: hand name (``conf/embodiment`` YAML).
        method: what produced it (``"maniptrans"``, ``"retarget_only"``, ...).
        fps: control frequency (Hz).
        start_frame: reference frame of frame 0.
        seq_len: frames in the reference sequence.
        terminated: the episode ended early (a termination fired, or the simulation diverged).
        hands: per side, in simulation order.
        objects: the manipulated objects (empty for hand-only sequences).
        actions: ``(T, A)`` the action applied to reach each frame (row 0 is zeros).
        reward: ``(T,)`` the reward received on reaching each frame (row 0 is zero).
        description: free text (the sequence's description).
    """

    sequence: str
    embodiment: str
    method: str
    fps: float
    start_frame: int
    seq_len: int
    terminated: bool
    hands: dict[str, HandRollout]
    objects: list[ObjectRollout] = field(default_factory=list)
    actions: np.ndarray | None = None
    reward: np.ndarray | None = None
    description: str = ""

    @property
    def num_frames(self) -> int:
        """``T``."""
        return int(next(iter(self.hands.values())).q.shape[0])

    @property
    def bimanual(self) -> bool:
        """Two hands."""
        return len(self.hands) == 2
