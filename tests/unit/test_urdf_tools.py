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


def _mujoco_fk(path, q: dict, mesh_dir=None):
    import mujoco

    spec = mujoco.MjSpec.from_file(str(path))
    spec.compiler.fusestatic = False
    spec.compiler.balanceinertia = True
    m = spec.compile()
    d = mujoco.MjData(m)
    for name, v in q.items():
        d.qpos[m.jnt_qposadr[m.joint(name).id]] = v
    mujoco.mj_kinematics(m, d)
    bodies = {m.body(i).name: i for i in range(1, m.nbody)}
    return m, d, bodies


def test_urdf_file_mirror_is_an_exact_reflection(tmp_path):
    """The project's Inspire right hand mirrored in y: for the same joint angles every body sits at the reflected
    position, masses are kept, capsules stay capsules, and the robot is named as a left hand."""
    from maniptrans.config import project_root
    from maniptrans.embodiments.urdf_tools import mirror_urdf_file

    src = project_root() / "embodiments" / "inspire" / "right.urdf"
    dst = mirror_urdf_file(src, tmp_path / "left.urdf", axis="y")
    mr, dr, br = _mujoco_fk(src, {})
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = {}
        for j in range(mr.njnt):
            lo, hi = mr.jnt_range[j]
            q[mr.joint(j).name] = float(rng.uniform(lo, hi))
        mr, dr, br = _mujoco_fk(src, q)
        ml, dl, bl = _mujoco_fk(dst, q)
        assert set(br) == set(bl)
        for name, i in br.items():
            assert np.allclose(dl.xpos[bl[name]], dr.xpos[i] * [1, -1, 1], atol=1e-9), name
    assert np.allclose(ml.body_mass, mr.body_mass) and np.allclose(ml.body_inertia, mr.body_inertia)
    assert (ml.geom_type == mr.geom_type).all()  # no refitting
    text = dst.read_text()
    assert "capsule" in text and "right" not in ET_robot_name(dst)


def ET_robot_name(path):
    import xml.etree.ElementTree as ET

    return ET.parse(path).getroot().get("name")


def test_urdf_file_mirror_reflects_meshes(tmp_path):
    from maniptrans.embodiments.urdf_tools import mirror_urdf_file

    mesh = trimesh.creation.box(extents=[0.04, 0.02, 0.01])
    mesh.apply_translation([0.0, 0.03, 0.0])  # off-centre in y
    mesh.export(tmp_path / "part.obj")
    (tmp_path / "r.urdf").write_text(
        '<?xml version="1.0"?><robot name="right_thing"><link name="base"><inertial><mass value="0.1"/>'
        '<inertia ixx="1e-4" ixy="2e-5" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial><collision>'
        '<geometry><mesh filename="part.obj"/></geometry></collision></link></robot>'
    )
    out = mirror_urdf_file(tmp_path / "r.urdf", tmp_path / "out" / "l.urdf", axis="y")
    assert ET_robot_name(out) == "left_thing"
    mirrored = trimesh.load(tmp_path / "out" / "part_mirrored_y.obj", force="mesh")
    assert np.allclose(mirrored.bounds[:, 1], [-0.04, -0.02]) and mirrored.volume > 0  # reflected, normals out
    assert 'ixy="-2e-05"' in out.read_text()
