"""Articulated objects (issue #16, first part): the sources and the scene's hinge against analytic kinematics."""

import math

import mujoco
import numpy as np
import pytest
import trimesh

from maniptrans.config import SimConfig
from maniptrans.data.articulated import ARCTIC_AXIS, from_arctic_template, from_meshes, from_urdf
from maniptrans.sim.scene import add_articulated_object, add_table, set_options


def _box(size, centre):
    m = trimesh.creation.box(extents=size)
    m.apply_translation(centre)
    return m


def _lidded_box(joint="hinge"):
    base = _box([0.2, 0.15, 0.1], [0, 0, 0])
    lid = _box([0.2, 0.15, 0.01], [0, 0, 0.055])
    axis, anchor = ([1.0, 0, 0], [0, -0.075, 0.05]) if joint == "hinge" else ([0, 0, 1.0], [0, 0, 0.05])
    rng = (0.0, 2.0) if joint == "hinge" else (0.0, 0.08)
    return from_meshes("box", base, lid, joint, axis, anchor, rng, max_hulls=4)


def _scene(obj, pos, quat):
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    set_options(spec, SimConfig())
    add_table(spec, SimConfig())
    add_articulated_object(spec, obj, pos, quat, SimConfig(), damping=0.01)
    return spec.compile()


@pytest.mark.parametrize(("joint", "values"), [("hinge", [0.0, 0.4, 1.3, 2.0]), ("slide", [0.0, 0.03, 0.08])])
def test_the_part_sits_where_analytic_forward_kinematics_puts_it(joint, values):
    obj = _lidded_box(joint)
    pos, quat = (
        np.array([0.1, -0.05, 0.3]),
        np.array([math.cos(0.35), 0.3 * math.sin(0.35), 0.0, 0.95 * math.sin(0.35)]),
    )
    quat /= np.linalg.norm(quat)
    m = _scene(obj, pos, quat)
    d = mujoco.MjData(m)
    jnt, part = m.joint("box/joint"), m.body("box/part").id
    assert np.allclose(m.jnt_range[jnt.id], obj.range)
    for q in values:
        d.qpos[:7] = [*pos, *quat]
        d.qpos[jnt.qposadr[0]] = q
        mujoco.mj_forward(m, d)
        base_rot = d.xmat[m.body("box").id].reshape(3, 3)
        want_pos, want_rot = obj.part_pose(pos, base_rot, q)
        assert np.allclose(d.xpos[part], want_pos, atol=1e-9)
        assert np.allclose(d.xmat[part].reshape(3, 3), want_rot, atol=1e-9)
    if joint == "hinge":  # the lid's far edge rises as it opens about its back edge
        d.qpos[:7] = [0, 0, 0.3, 1, 0, 0, 0]
        d.qpos[jnt.qposadr[0]] = math.radians(90)
        mujoco.mj_forward(m, d)
        corner = d.xpos[part] + d.xmat[part].reshape(3, 3) @ np.array([0.1, 0.15, 0.005])
        assert corner[2] == pytest.approx(0.3 + 0.05 + 0.15, abs=1e-6)


def test_each_part_has_its_own_hulls_and_mass():
    obj = _lidded_box()
    assert obj.base.mass > 5 * obj.part.mass > 0  # density-based: the lid is a tenth of the box
    m = _scene(obj, [0, 0, 0.3], [1, 0, 0, 0])
    assert m.body_mass[m.body("box").id] == pytest.approx(obj.base.mass, rel=1e-6)
    assert m.body_mass[m.body("box/part").id] == pytest.approx(obj.part.mass, rel=1e-6)


URDF = """<robot name="laptop">
  <link name="base"><collision><geometry><box size="0.3 0.2 0.02"/></geometry></collision></link>
  <link name="screen">
    <collision><origin xyz="0 0.1 0"/><geometry><box size="0.3 0.2 0.01"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="screen"/>
    <origin xyz="0 0.1 0.015" rpy="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="0" upper="2.2"/>
  </joint>
</robot>"""


def test_a_two_link_urdf_gives_the_joint_axis_anchor_limits_and_part_geometry(tmp_path):
    path = tmp_path / "laptop.urdf"
    path.write_text(URDF)
    obj = from_urdf(path, "laptop", max_hulls=2)
    assert obj.joint == "hinge" and obj.range == (0.0, 2.2)
    assert np.allclose(obj.anchor, [0, 0.1, 0.015])
    assert np.allclose(obj.axis, [math.cos(0.5), math.sin(0.5), 0])  # the joint axis through the origin's yaw
    m = _scene(obj, [0, 0, 0], [1, 0, 0, 0])
    d = mujoco.MjData(m)
    d.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
    mujoco.mj_forward(m, d)
    # at 0 the screen's centre is the joint origin plus its rotated 10 cm offset
    centre = obj.part.mesh.bounds.mean(0)
    world = d.xpos[m.body("laptop/part").id] + d.xmat[m.body("laptop/part").id].reshape(3, 3) @ centre
    assert np.allclose(world, [0 - 0.1 * math.sin(0.5), 0.1 + 0.1 * math.cos(0.5), 0.015], atol=1e-6)


def test_a_urdf_of_another_shape_is_refused_with_the_file_named(tmp_path):
    path = tmp_path / "three.urdf"
    path.write_text(URDF.replace("</robot>", '<link name="extra"/></robot>'))
    with pytest.raises(ValueError, match=r"three\.urdf: expected two links and one movable joint"):
        from_urdf(path)


def test_an_arctic_template_hinges_its_top_about_minus_z_in_metres(tmp_path):
    _box([100, 80, 40], [0, 0, -20]).export(tmp_path / "bottom.obj")  # mm, as ARCTIC writes them
    _box([100, 80, 10], [0, 0, 5]).export(tmp_path / "top.obj")
    obj = from_arctic_template(tmp_path, "box", max_hulls=2)
    assert np.array_equal(obj.axis, ARCTIC_AXIS) and np.array_equal(obj.anchor, np.zeros(3))
    assert np.allclose(obj.part.mesh.extents, [0.1, 0.08, 0.01]) and np.allclose(
        obj.base.mesh.extents, [0.1, 0.08, 0.04]
    )
    (tmp_path / "top.obj").unlink()
    with pytest.raises(FileNotFoundError, match=r"without \['top.obj'\]"):
        from_arctic_template(tmp_path)
