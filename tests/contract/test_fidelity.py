"""Kinematic fidelity: the project's primitive URDFs reproduce the vendor models' kinematics (within 1 mm).

Reads the vendor models in the reference folder; skipped when it is absent.
"""

import mujoco
import numpy as np
import pytest
import torch

from maniptrans.embodiments import load_embodiment
from tests.helpers import mujoco_points, random_in_limits

VENDOR = {
    ("inspire", "right"): "assets/hands/inspire/inspire_hand_right.urdf",
    ("inspire", "left"): "assets/hands/inspire/inspire_hand_left.urdf",
    ("shadow", "right"): "assets/hands/shadow/dexurdf/shadow_hand_right_woarm.urdf",
    ("shadow", "left"): "assets/hands/shadow/dexurdf/shadow_hand_left_woarm.urdf",
    ("allegro", "right"): "assets/hands/allegro/dexurdf/allegro_hand_right.urdf",
    ("allegro", "left"): "assets/hands/allegro/dexurdf/allegro_hand_left.urdf",
}


def vendor_model(path) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(path))
    spec.meshdir = str(path.parent)
    spec.compiler.fusestatic = False
    spec.compiler.discardvisual = True
    spec.compiler.balanceinertia = True
    return spec.compile()


@pytest.mark.parametrize("name,side", sorted(VENDOR))
def test_project_urdf_matches_vendor(shared, name, side):
    hand = load_embodiment(name).hand(side)
    vendor = vendor_model(shared / VENDOR[(name, side)])
    vendor_limits = np.array([vendor.joint(j).range for j in hand.joint_names])
    assert np.allclose(vendor_limits, hand.joint_limits.numpy(), atol=1e-6)
    q = random_in_limits(vendor_limits, 100, seed=3)
    _, links, offs = hand.keypoint_points
    tip_links, tip_offs = hand.fingertip_points
    bodies = [hand.tree.link_names[i] for i in torch.cat([links, tip_links])]
    offsets = torch.cat([offs, tip_offs]).numpy()
    expected = mujoco_points(vendor, hand.joint_names, q, bodies, offsets)
    ours = torch.cat([hand.tracked_points(torch.as_tensor(q)), hand.fingertips(torch.as_tensor(q))], dim=1)
    err = np.linalg.norm(ours.numpy() - expected, axis=-1)
    assert err.max() < 1e-3, f"max error {err.max() * 1000:.3f} mm at {bodies[err.max(0).argmax()]}"
