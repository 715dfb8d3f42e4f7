"""Every embodiment: torch FK (yourdfpy parse) agrees with MuJoCo's compiled model of the same URDF."""

import numpy as np
import pytest
import torch

from maniptrans.config import KEYPOINT_NAMES
from maniptrans.embodiments import list_embodiments, load_embodiment
from tests.helpers import mujoco_points, random_in_limits

EMBODIMENTS = sorted(list_embodiments())


@pytest.mark.parametrize("name", EMBODIMENTS)
@pytest.mark.parametrize("side", ["right", "left"])
def test_torch_fk_matches_mujoco(name, side):
    hand = load_embodiment(name).hand(side)
    q = random_in_limits(hand.joint_limits.numpy(), 50, seed=1)
    kp_idx, links, offs = hand.keypoint_points
    bodies = [hand.tree.link_names[i] for i in links]
    expected = mujoco_points(hand.model, hand.joint_names, q, bodies, offs.numpy())
    got = hand.tracked_points(torch.as_tensor(q, dtype=torch.float64)).numpy()
    assert np.abs(got - expected).max() < 1e-5


@pytest.mark.parametrize("name", EMBODIMENTS)
def test_keypoints_shape_mask_and_root_pose(name):
    hand = load_embodiment(name).hand("right")
    B = 7
    q = hand.default_pose().expand(B, -1)
    pos = torch.randn(B, 3)
    quat = torch.nn.functional.normalize(torch.randn(B, 4), dim=-1)
    kp = hand.keypoints(q, pos, quat)
    assert kp.shape == (B, len(KEYPOINT_NAMES), 3)
    assert torch.isnan(kp[:, ~hand.keypoint_mask]).all()
    assert torch.isfinite(kp[:, hand.keypoint_mask]).all()
    # rigid motion of the root moves the keypoints rigidly: pairwise distances are invariant
    kp0 = hand.keypoints(q)[:, hand.keypoint_mask]
    d = torch.cdist(kp[:, hand.keypoint_mask], kp[:, hand.keypoint_mask])
    assert torch.allclose(d, torch.cdist(kp0, kp0), atol=1e-5)
    assert hand.fingertips(q, pos, quat).shape == (B, 5, 3)


@pytest.mark.parametrize("name", EMBODIMENTS)
@pytest.mark.parametrize("side", ["right", "left"])
def test_wrist_alignment_puts_hand_in_mano_frame(name, side):
    """Through the declared alignment the hand sits like a MANO hand: fingers along -x (right) or +x (left)
    of the human wrist frame, index on the +z side of the pinky, palm facing -y."""
    hand = load_embodiment(name).hand(side)
    q = hand.default_pose()[None]
    kp = hand.keypoints_at_wrist(q, torch.zeros(1, 3), torch.tensor([[1.0, 0, 0, 0]]))[0]
    mapped = hand.keypoint_mask
    # a hand with fewer fingers maps no body to the pinky (or ring): use its outermost mapped knuckle and the
    # middle finger's tip, or the index's, so that the directions are never NaN
    outer = next(k for k in (17, 13, 9) if mapped[k])
    tip = next(k for k in (12, 8) if mapped[k])
    fingers = torch.nn.functional.normalize(kp[tip] - kp[0], dim=0)
    across = torch.nn.functional.normalize(kp[5] - kp[outer], dim=0)
    sign = -1.0 if side == "right" else 1.0
    assert fingers[0] * sign > 0.9, fingers
    assert across[2] > 0.85, across
    normal = torch.nn.functional.normalize(torch.linalg.cross(kp[5] - kp[0], kp[outer] - kp[0]), dim=0)
    assert normal[1] * sign > 0.9, normal  # palm towards -y (the cross product flips for a mirrored hand)
    # the wrist keypoint lies near the human wrist (within a palm's length)
    assert kp[0].norm() < 0.05
