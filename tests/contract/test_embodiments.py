"""Contract over every embodiment YAML: compose, load, validate, build a bimanual scene, simulate."""

import mujoco
import numpy as np
import pytest

from maniptrans.config import compose_config
from maniptrans.data.objects import RigidObject, make_mesh
from maniptrans.embodiments import Embodiment, list_embodiments
from maniptrans.sim.scene import build_scene

EMBODIMENTS = sorted(list_embodiments())


def compose_cfg(overrides):
    """The app config, with the config roots of $MANIPTRANS_CONF_DIRS on Hydra's search path (users' own hands)."""
    return compose_config(overrides)


def test_all_four_hands_registered():
    assert {"inspire", "shadow", "allegro", "mano"} <= set(EMBODIMENTS)


@pytest.mark.parametrize("name", EMBODIMENTS)
def test_compose_validate_build_and_step(name):
    cfg = compose_cfg([f"embodiment={name}"])
    emb = Embodiment(cfg.embodiment, list_embodiments()[name]).validate()
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.08]))
    scene = build_scene(emb, ("right", "left"), [box], cfg.sim)
    m = scene.model
    assert set(scene.hands) == {"right", "left"}
    assert m.nu == sum(6 + h.hand.num_joints for h in scene.hands.values())
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    for h in scene.hands.values():
        lo, hi = h.hand.joint_limits.numpy().T
        q = rng.uniform(lo, hi)
        d.qpos[h.qpos_joints] = q
        d.ctrl[h.joint_actuators] = q
    mujoco.mj_forward(m, d)
    for _ in range(200):
        mujoco.mj_step(m, d)
    assert np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()
    assert all(d.warning[i].number == 0 for i in range(len(d.warning))), "MuJoCo warned (instability)"
    # the object rests on the table; hands float (no gravity on the hand) and stay near where they started
    assert abs(d.qpos[scene.objects["box"].qpos][2] - 0.04) < 5e-3
    for h in scene.hands.values():
        assert np.linalg.norm(d.qpos[h.qpos_root][:3] - m.qpos0[h.qpos_root][:3]) < 0.05


@pytest.mark.parametrize("name", EMBODIMENTS)
def test_collision_filtering(name):
    """Hand-object, object-table, hand-table collide; hand-hand never; self-collision as declared."""
    cfg = compose_cfg([f"embodiment={name}"])
    emb = Embodiment(cfg.embodiment, list_embodiments()[name]).validate()
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.08]))
    m = build_scene(emb, ("right", "left"), [box], cfg.sim).model

    def collide(g1, g2):
        return bool((m.geom_contype[g1] & m.geom_conaffinity[g2]) or (m.geom_contype[g2] & m.geom_conaffinity[g1]))

    table = m.geom("table").id
    obj = [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body("box").id][0]
    right = [g for g in range(m.ngeom) if m.body(m.geom_bodyid[g]).name.startswith("right/")]
    left = [g for g in range(m.ngeom) if m.body(m.geom_bodyid[g]).name.startswith("left/")]
    assert collide(right[0], obj) and collide(left[0], obj) and collide(obj, table)
    assert collide(right[0], table)
    assert not any(collide(a, b) for a in right for b in left)
    assert collide(right[0], right[-1]) == emb.cfg.self_collision


def test_wrong_key_fails_at_compose():
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException, match="jionts"):
        compose_cfg(["embodiment=shadow", "embodiment.jionts=[a]"])
    with pytest.raises(ConfigCompositionException):
        compose_cfg(["sim.timestep=fast"])
