import mujoco
import numpy as np
import pytest
import trimesh

from maniptrans.data.objects import RigidObject, convex_parts, make_mesh
from maniptrans.embodiments import load_embodiment
from maniptrans.sim.scene import build_scene


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_nonconvex_object_is_decomposed_and_cached(cache):
    torus = trimesh.creation.torus(0.05, 0.015, major_sections=24, minor_sections=12)
    hulls = convex_parts(torus, max_hulls=8, threshold=0.1)
    assert 2 <= len(hulls) <= 8 and all(h.is_convex for h in hulls)
    assert len(list((cache / "coacd").glob("*.npz"))) == 1
    again = convex_parts(torus, max_hulls=8, threshold=0.1)
    assert all(np.allclose(a.vertices, b.vertices) for a, b in zip(hulls, again, strict=True))


def test_single_left_hand_scene_with_two_objects(cache):
    emb = load_embodiment("mano")
    objs = [
        RigidObject.from_mesh("cube", make_mesh("box", [0.04, 0.04, 0.04])),
        RigidObject.from_mesh("can", make_mesh("cylinder", [0.03, 0.1])),
    ]
    poses = [((0.1, 0.1, 0.021), (1, 0, 0, 0)), ((-0.1, 0.1, 0.051), (1, 0, 0, 0))]
    scene = build_scene(emb, ("left",), objs, object_poses=poses)
    assert list(scene.hands) == ["left"] and set(scene.objects) == {"cube", "can"}
    m = scene.model
    # density 200 kg/m^3: a 4 cm cube weighs 12.8 g
    assert np.isclose(m.body_subtreemass[m.body("cube").id], 200 * 0.04**3, rtol=1e-3)
    d = mujoco.MjData(m)
    for _ in range(100):
        mujoco.mj_step(m, d)
    assert np.allclose(d.qpos[scene.objects["can"].qpos][:3], poses[1][0], atol=2e-3)


def test_wrist_motors_push_in_the_world_frame():
    """A +x force command accelerates the hand along world +x whatever the hand's orientation."""
    scene = build_scene(load_embodiment("inspire"), ("right",))
    m, h = scene.model, scene.hands["right"]
    d = mujoco.MjData(m)
    d.ctrl[h.wrist_actuators[0]] = 1.0
    for _ in range(10):
        mujoco.mj_step(m, d)
    v = d.qvel[h.dof_root][:3]
    assert v[0] > 0.05 and abs(v[1]) < 0.1 * v[0] and abs(v[2]) < 0.1 * v[0]


def _wrist_accelerations(scene) -> tuple[float, float]:
    """(m/s^2, rad/s^2) per unit wrist command: force gear / hand mass, torque gear / mean root inertia (mid pose)."""
    m, h = scene.model, scene.hands["right"]
    d = mujoco.MjData(m)
    d.qpos[h.qpos_joints] = m.jnt_range[[m.dof_jntid[i] for i in h.dof_joints]].mean(axis=1)
    mujoco.mj_forward(m, d)
    inertia = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, inertia)
    rot = np.diag(inertia)[h.dof_root][3:]
    gear = m.actuator_gear[h.wrist_actuators]
    return gear[0, 0] / m.body_subtreemass[h.root_body], gear[3, 3] / rot.mean()


def test_a_hands_own_wrist_accelerations_replace_the_fixed_gears_unless_sim_sets_them():
    """Shadow (1.27 kg) gets about the Inspire's wrist accelerations from its YAML; ``sim.wrist`` overrides both."""
    from maniptrans.config import SimConfig

    inspire = _wrist_accelerations(build_scene(load_embodiment("inspire")))
    shadow = _wrist_accelerations(build_scene(load_embodiment("shadow")))
    assert load_embodiment("inspire").cfg.wrist.force_accel is None  # the official fixed gears
    # 43.4 m/s^2 both; 217 against the Inspire's 235 rad/s^2 (the YAML's value came from the zero pose)
    assert np.allclose(shadow, inspire, rtol=0.1), (shadow, inspire)
    assert np.allclose(shadow, (43.4, 217.0))
    sim = SimConfig()
    sim.wrist.force_accel, sim.wrist.torque_accel = 10.0, 50.0
    assert np.allclose(_wrist_accelerations(build_scene(load_embodiment("shadow"), sim=sim)), (10.0, 50.0))
    assert np.allclose(_wrist_accelerations(build_scene(load_embodiment("inspire"), sim=sim)), (10.0, 50.0))


def test_too_many_objects_rejected():
    box = RigidObject.from_mesh("b", make_mesh("box", [0.05, 0.05, 0.05]))
    with pytest.raises(ValueError, match="at most two objects"):
        build_scene(load_embodiment("mano"), ("right",), [box, box, box])


def test_contact_model_settings_reach_the_compiled_model():
    from maniptrans.config import SimConfig

    sim = SimConfig(cone="elliptic", impratio=10.0, noslip_iterations=3, condim=4, contact_solref=[0.01, 1.0])
    sim.friction.hand_torsional = 0.04
    obj = RigidObject.from_mesh("object", make_mesh("box", [0.06, 0.06, 0.06]), mass=0.2)
    scene = build_scene(load_embodiment("inspire"), ("right",), [obj], sim)
    m = scene.model
    assert m.opt.cone == 1 and m.opt.impratio == 10.0 and m.opt.noslip_iterations == 3
    hand = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == scene.hands["right"].root_body]
    hand = [g for g in hand if m.geom_contype[g]]
    assert hand and all(m.geom_condim[g] == 4 and m.geom_friction[g][1] == 0.04 for g in hand)
    box = m.body_geomadr[scene.objects["object"].body]
    assert list(m.geom_solref[box]) == [0.01, 1.0] and list(m.geom_solref[hand[0]]) == [0.01, 1.0]
