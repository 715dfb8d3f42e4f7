import numpy as np
import torch
import trimesh

from maniptrans.embodiments.kinematics import KinematicTree
from maniptrans.embodiments.mano_hand import build_mano_model
from maniptrans.embodiments.urdf_tools import Primitive, fit_primitive, load_urdf, mirror_model, write_urdf


def test_fit_capsule_recovers_dimensions():
    cap = trimesh.creation.capsule(height=0.04, radius=0.01)
    R = trimesh.transformations.rotation_matrix(0.7, [1, 1, 0])
    cap.apply_transform(R)
    pts = cap.sample(4000)
    prim = fit_primitive(pts, radius_quantile=1.0)
    assert prim.kind == "capsule"
    assert abs(prim.size[0] - 0.01) < 1e-3
    assert abs(prim.size[1] - 0.04) < 2e-3
    axis = prim.pose[:3, 2]
    assert abs(abs(axis @ (R[:3, :3] @ [0, 0, 1])) - 1) < 1e-3


def test_fit_box_for_flat_cloud():
    box = trimesh.creation.box(extents=[0.08, 0.1, 0.02])
    prim = fit_primitive(box.sample(3000))
    assert prim.kind == "box"
    assert np.allclose(sorted(prim.size), [0.02, 0.08, 0.1], atol=2e-3)


def test_capsule_inertia_matches_trimesh():
    prim = Primitive("capsule", (0.01, 0.05))
    mesh = trimesh.creation.capsule(height=0.05, radius=0.01, count=[64, 64])
    mass = 0.1
    assert np.isclose(prim.volume(), mesh.volume, rtol=1e-2)
    mesh.density = mass / mesh.volume
    assert np.allclose(prim.inertia(mass), np.diag(mesh.moment_inertia), rtol=2e-2)


def _mano_skeleton():
    rng = np.random.default_rng(0)
    joints = np.zeros((16, 3))
    joints[0] = [0.09, 0.0, 0.0]
    for base, (z, start) in {1: (0.025, 0.0), 4: (0.0, 0.0), 7: (-0.04, 0.02), 10: (-0.02, 0.01)}.items():
        for k in range(3):
            joints[base + k] = [start - 0.03 * k, 0.003 * k, z]
    joints[13:16] = [[0.07, -0.01, 0.03], [0.05, -0.01, 0.055], [0.03, -0.014, 0.07]]
    tips = np.array(
        [
            [0.005, -0.016, 0.09],
            [-0.08, 0.005, 0.025],
            [-0.08, 0.005, 0.0],
            [-0.07, 0.005, -0.02],
            [-0.05, 0.005, -0.04],
        ]
    )
    return joints + rng.normal(0, 1e-4, joints.shape), tips


def test_mirrored_hand_is_reflection(tmp_path):
    right = build_mano_model(*_mano_skeleton())
    left = mirror_model(right, axis="x")
    write_urdf(right, tmp_path / "r.urdf")
    write_urdf(left, tmp_path / "l.urdf")
    tr, tl = (load_urdf(tmp_path / f) for f in ("r.urdf", "l.urdf"))
    names = [j.name for j in right.joints if j.kind != "fixed"]
    fr, fl = KinematicTree(tr, names, torch.float64), KinematicTree(tl, names, torch.float64)
    q = torch.rand(20, len(names), dtype=torch.float64)
    pr = fr.link_transforms(q)[:, :, :3, 3]
    pl = fl.link_transforms(q)[:, :, :3, 3]
    assert torch.allclose(pl, pr * torch.tensor([-1.0, 1.0, 1.0], dtype=torch.float64), atol=1e-9)
    # not a copy: the left hand differs from the right one
    assert (pl - pr).abs().max() > 0.05


def test_write_urdf_leaves_no_temporary(tmp_path):
    write_urdf(build_mano_model(*_mano_skeleton()), tmp_path / "hand.urdf")
    assert [p.name for p in tmp_path.iterdir()] == ["hand.urdf"]
