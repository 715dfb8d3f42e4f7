"""Rollouts filled directly from a reachable reference (no physics), for the video and plot tests."""

from __future__ import annotations

import numpy as np

from maniptrans.embodiments import load_embodiment
from maniptrans.eval.rollout import HandRollout, ObjectRollout, Rollout
from tests.sequences import fk_sequence

TIPS = [4, 8, 12, 16, 20]


def fk_rollout(sides=("right",), T=12, with_object=True, embodiment="mano", seed=2, method="test") -> Rollout:
    """The robot exactly at the FK reference of :func:`tests.sequences.fk_sequence` (zero errors), the object at
    its reference."""
    seq, inits = fk_sequence(sides, T=T, seed=seed, with_object=with_object, embodiment=embodiment, return_init=True)
    emb = load_embodiment(embodiment)
    hands = {}
    for side in sides:
        init, joints = inits[side], seq.hands[side].joints.double().numpy()
        kp = emb.hand(side).keypoint_points[0].numpy()
        state = np.zeros((T, 13))
        state[:, :3], state[:, 3:7] = init.root_pos.double().numpy(), init.root_quat.double().numpy()
        n = emb.hand(side).num_joints
        hands[side] = HandRollout(
            side=side,
            joint_names=list(emb.hand(side).joint_names),
            body_names=[],
            q=init.q.double().numpy(),
            dq=np.zeros((T, n)),
            state=state,
            joint_state=np.zeros((T, 0, 13)),
            tip_force=np.zeros((T, 5, 3)),
            keypoints=joints[:, kp].copy(),
            ref_keypoints=joints[:, kp].copy(),
            tips=joints[:, TIPS].copy(),
            ref_tips=joints[:, TIPS].copy(),
            human_keypoints=joints,
        )
    objects = []
    for name in seq.object_names:
        o = seq.objects[name]
        state = np.zeros((T, 13))
        state[:, :3], state[:, 3:7] = o.pos.double().numpy(), o.quat.double().numpy()
        objects.append(
            ObjectRollout(name, o.mesh_path, state, o.pos.double().numpy().copy(), o.quat.double().numpy().copy())
        )
    return Rollout(
        sequence=seq.name,
        embodiment=embodiment,
        method=method,
        fps=seq.fps,
        start_frame=0,
        seq_len=T,
        terminated=False,
        hands=hands,
        objects=objects,
    )
