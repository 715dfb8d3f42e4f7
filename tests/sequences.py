"""Reference sequences made from a robot hand's own kinematics (reachable by construction), for env tests."""

from __future__ import annotations

import torch

from maniptrans.data.objects import primitive_uri
from maniptrans.data.preprocess import make_hand, make_object
from maniptrans.data.schema import make_sequence
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.reference import HandInit
from maniptrans.geometry import matrix_to_quat, quat_apply
from maniptrans.sim.scene import DEFAULT_WRIST_POS, DEFAULT_WRIST_ROT


def fk_sequence(
    sides=("right",), T=40, fps=60.0, with_object=False, seed=0, embodiment="mano", still=False, return_init=False
):
    """Keypoints from ``embodiment``'s FK: joints blend between two in-limit poses, the palm-down wrist drifts
    2 cm; with an object, a 5 cm box under each... (one box, under the first hand's palm, moving with it)."""
    g = torch.Generator().manual_seed(seed)
    emb = load_embodiment(embodiment)
    hands, boxes, inits = {}, {}, {}
    a = torch.linspace(0, 1, T)[:, None]
    for side in sides:
        hand = emb.hand(side)
        lo, hi = hand.joint_limits.unbind(-1)
        q0 = lo + (hi - lo) * 0.2 * torch.rand(hand.num_joints, generator=g)
        q1 = lo + (hi - lo) * 0.5 * torch.rand(hand.num_joints, generator=g)
        q = q0.expand(T, -1) if still else q0 + (q1 - q0) * a
        wrist_quat = matrix_to_quat(torch.as_tensor(DEFAULT_WRIST_ROT[side], dtype=torch.float32)).expand(T, 4)
        drift = 0.0 if still else 0.02
        wrist = torch.as_tensor(DEFAULT_WRIST_POS[side], dtype=torch.float32) + drift * a * torch.tensor([1.0, 0, 0])
        root_pos, root_quat = hand.root_pose_from_wrist(wrist, wrist_quat)
        kp = hand.keypoints(q, root_pos, root_quat)
        kp = torch.where(torch.isnan(kp), root_pos[:, None].expand_as(kp), kp)  # unmapped keypoints: at the root
        hands[side] = make_hand(kp, wrist_quat, fps, side, wrist_pos=wrist)
        inits[side] = HandInit(root_pos, root_quat, q)
    if with_object:
        palm_down = quat_apply(hands[sides[0]].wrist_quat, torch.tensor([0.0, -1.0, 0.0]).expand(T, 3))
        pos = hands[sides[0]].joints[:, 9] + 0.05 * palm_down
        boxes["box"] = make_object(
            pos,
            torch.tensor([1.0, 0, 0, 0]).expand(T, 4),
            fps,
            mesh_path=primitive_uri("box", [0.05, 0.05, 0.05]),
            name="box",
        )
    seq = make_sequence(hands, boxes, name=f"fk_{embodiment}_{'_'.join(sides)}", fps=fps, source="tests")
    return (seq, inits) if return_init else seq
