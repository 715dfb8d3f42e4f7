"""Articulated objects in the tracking env and the generator (issue #16): the part's joint is observed, rewarded,
terminates, starts at the reference and is touched; the generator's tasks; npz version 2 next to version 1."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from maniptrans.config import SimConfig
from maniptrans.data.npz import SequenceFormatError, load_sequence, save_sequence
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.config import EnvConfig
from maniptrans.envs.reference import retargeted_inits
from maniptrans.envs.tracking import TrackingEnv

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "samples"


@pytest.fixture(scope="module")
def lid():
    return load_sequence(SAMPLES / "box_lid_open.npz")


@pytest.fixture(scope="module")
def emb():
    return load_embodiment("inspire")


def _env(emb, seq, training=False, num_envs=2, task="residual", inits=None):
    cfg = EnvConfig(task=task, num_envs=num_envs, training=training)
    return TrackingEnv(emb, [seq], cfg, SimConfig(threads=1), seq.sides, inits)


def test_the_bundled_lid_sample_is_articulated_and_opens_past_60_degrees(lid):
    o = lid.objects["object"]
    assert o.articulated and lid.sides == ["right", "left"]
    assert math.degrees(float(o.articulation.max() - o.articulation[0])) > 60.0
    # while the lid swings, the right thumb (under the lip) stays on the lid: the distances see the moving part
    moving = (o.articulation_vel.abs() > 0.3).nonzero().flatten()
    assert len(moving) > 10
    thumb = lid.hands["right"].tip_object_dist[moving, 0]
    assert float(thumb.abs().max()) < 0.01, thumb


def test_an_articulated_scene_adds_the_joint_terms_and_passes_the_spec_check(emb, lid):
    env = _env(emb, lid, training=True)
    assert "articulation" in env.task.observations
    assert {"object_articulation", "object_articulation_vel"} <= set(env.task.rewards)
    assert "articulation" in env.task.terminations
    assert env.observation_spec["observation", "articulation"].shape[-1] == 4  # one articulated object
    check_env_specs(env)
    td = env.rand_step(env.reset())
    assert torch.isfinite(td["next", "info", "articulation_error"]).all()
    assert torch.isfinite(td["next", "reward_terms", "object_articulation"]).all()


def test_a_rigid_scene_keeps_its_task_unchanged(emb):
    seq = load_sequence(SAMPLES / "grasp_lift_box.npz")
    env = _env(emb, seq)
    assert "articulation" not in env.task.observations and "object_articulation" not in env.task.rewards
    assert "articulation_error" not in env.observation_spec["info"].keys()
    assert env.state.art_q is None


def test_episodes_start_at_the_reference_angle_and_a_wrong_angle_terminates(emb, lid):
    o = lid.objects["object"]
    start = int((o.articulation > 0.5).nonzero()[0])  # mid-swing
    seq = lid[start:]
    env = _env(emb, seq)
    td = env.reset()
    np.testing.assert_allclose(env.state.art_q[:, 0].numpy(), float(seq.objects["object"].articulation[0]), atol=1e-5)
    # open the lid 45 degrees past its reference in env 0: the articulation termination fires (check_after aside)
    qpos = env.backend.qpos.clone()
    qvel = env.backend.qvel.clone()
    qpos[0, env.reader.art_qpos] += math.radians(45.0)
    env.backend.reset(torch.tensor([0]), qpos[:1], qvel[:1])
    env.steps[:] = 100
    td = env.step(td.set("action", torch.zeros(env.action_spec.shape)))
    fired = td["next", "info", "fail_articulation"].flatten()
    assert bool(fired[0]) and not bool(fired[1]), fired
    assert float(td["next", "info", "articulation_error"][0]) > math.radians(30.0)


def test_a_finger_on_the_lid_counts_as_contact_with_the_object(emb, lid):
    """The contact sensors cover the base's subtree: the retargeted right hand, pinching the lid's lip, touches
    only the part, and its sensor sees the object."""
    import mujoco

    from maniptrans.eval.baselines import RetargetOnlyPolicy

    o = lid.objects["object"]
    start = int((o.articulation > 0.6).nonzero()[0])  # the lid is up: only the right hand's pinch touches it
    seq = lid[start : start + 12]
    env = _env(emb, seq, num_envs=1, inits=retargeted_inits(emb, [seq], seq.sides))
    td = env.reset()
    with torch.no_grad():
        td = env.step(RetargetOnlyPolicy(env)(td))
    m, d = env.scene.model, mujoco.MjData(env.scene.model)
    d.qpos[:] = env.backend.qpos[0].numpy()
    mujoco.mj_forward(m, d)
    part, base = env.scene.objects["object"].part_body, env.scene.objects["object"].body
    right = set(env.scene.hands["right"].bodies.tolist())
    pairs = [{int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])} for c in d.contact[: d.ncon]]
    assert any(p & right and part in p for p in pairs)  # the right hand touches the lid ...
    assert not any(p & right and base in p for p in pairs)  # ... and not the box
    assert float(env.state.hand_contacts[0, 0]) > 0  # its sensor on the object sees the lid
    assert float(env.state.contact_force[0, 0].norm(dim=-1).max()) > 0  # and so do its fingers'


@pytest.mark.parametrize(
    ("task", "least_deg", "sides"), [("box_lid_open", 70, 2), ("laptop_open", 95, 1), ("bottle_cap", 70, 2)]
)
def test_the_generator_tasks_move_the_part_while_a_hand_holds_it(task, least_deg, sides):
    from maniptrans.data.synthetic import hand_object_sequence, sequence_generator

    seq, info = hand_object_sequence(task, sequence_generator(0, 1), seconds=4.0, name=task)
    o = seq.objects["object"]
    assert o.articulated and len(seq.sides) == sides and seq.object_names == ["object"]
    assert math.degrees(float(o.articulation.abs().max())) >= least_deg - 1e-3
    part_hand = "right"
    a, b = info.hold[part_hand]
    held = seq.hands[part_hand].tip_object_dist[a : b + 1][:, info.contacts[part_hand]]
    assert float(held.abs().max()) < 0.005  # the contacting fingertips stay on the (moving) part
    assert float(o.articulation[a]) < math.radians(1.0)  # the part starts moving after the grasp closes


def test_npz_version_2_round_trips_an_articulated_object_and_version_1_files_still_read(tmp_path, lid):
    back = load_sequence(save_sequence(lid, tmp_path / "lid.npz"))
    o, p = lid.objects["object"], back.objects["object"]
    assert (p.part_mesh_path, p.joint) == (o.part_mesh_path, o.joint)
    assert torch.equal(p.articulation, o.articulation) and torch.equal(p.articulation_vel, o.articulation_vel)
    data = dict(np.load(SAMPLES / "grasp_lift_box.npz"))
    assert int(data["format_version"]) == 1  # written before version 2
    assert not load_sequence(SAMPLES / "grasp_lift_box.npz").objects["object"].articulated
    bad = dict(np.load(tmp_path / "lid.npz"))
    bad["objects.object.joint"] = np.array('{"type": "ball"}')
    np.savez(tmp_path / "bad.npz", **bad)
    with pytest.raises(SequenceFormatError, match=r"bad\.npz.*joint"):
        load_sequence(tmp_path / "bad.npz")


def test_mirroring_an_articulated_sequence_mirrors_its_hinge(lid):
    """The part's world pose of the mirrored sequence is the mirror image of the original's (M R M, M p)."""
    from maniptrans.data.articulated import part_poses
    from maniptrans.data.preprocess import mirror

    o, m = lid.objects["object"], mirror(lid).objects["object"]
    pos, rot = part_poses(o)
    mpos, mrot = part_poses(m)
    M = np.diag([-1.0, 1.0, 1.0])
    np.testing.assert_allclose(mpos, pos @ M, atol=1e-5)
    np.testing.assert_allclose(mrot, M @ rot @ M, atol=1e-5)
    assert mirror(mirror(lid)).objects["object"].joint == o.joint


LID_URDF = """<robot name="lidded_box">
  <link name="box"><collision><geometry><box size="{bx} {by} {bz}"/></geometry></collision></link>
  <link name="lid"><collision><origin xyz="0 {ly} 0.006"/><geometry><box size="{bx} {lw} 0.012"/></geometry>
  </collision></link>
  <joint name="hinge" type="revolute"><parent link="box"/><child link="lid"/>
    <origin xyz="0 {hy} {hz}"/><axis xyz="-1 0 0"/><limit lower="0" upper="2.0944"/></joint>
</robot>
"""


def test_a_tracks_clip_whose_object_is_a_two_link_urdf_loads_articulated_and_runs(tmp_path, emb, lid):
    """``data=tracks`` with ``object_mesh`` a URDF and ``object_articulation``: the same lidded box as the sample."""
    from omegaconf import OmegaConf

    from maniptrans.config import DATA_SCHEMAS
    from maniptrans.data.articulated import parse_joint
    from maniptrans.data.loaders import load_data

    o = lid.objects["object"]
    spec = parse_joint(o.joint)
    bx, by, bz = (float(v) for v in o.mesh_path.split(":")[-1].split(","))
    lw = float(o.part_mesh_path.split(":")[-1].split(",")[1])
    (tmp_path / "box.urdf").write_text(
        LID_URDF.format(bx=bx, by=by, bz=bz, lw=lw, ly=-lw / 2, hy=spec["anchor"][1], hz=spec["anchor"][2])
    )
    clip = {f"{s}_joints": (lid.hands[s].joints.numpy() * 1000.0) for s in lid.sides}  # mm
    clip["object_pose"] = np.concatenate([o.quat.numpy(), o.pos.numpy() * 1000.0], -1)
    clip["object_mesh"] = np.array("box.urdf")
    clip["object_articulation"] = o.articulation.numpy()
    clip["fps"] = np.array(60.0)
    np.savez(tmp_path / "lid_clip.npz", **clip)
    cfg = OmegaConf.merge(
        OmegaConf.structured(DATA_SCHEMAS["tracks"]),
        {"path": str(tmp_path), "unit_scale": 0.001, "preprocess": {"wrist_shift": False}},
    )
    seq = load_data(cfg)[0]
    got = seq.objects["object"]
    assert got.articulated and parse_joint(got.joint)["type"] == "hinge"
    np.testing.assert_allclose(got.articulation.numpy(), o.articulation.numpy(), atol=1e-6)
    np.testing.assert_allclose(parse_joint(got.joint)["anchor"], spec["anchor"], atol=1e-6)
    # the same tip distances as the generator's (the lid seen at each frame's angle), to a millimetre
    np.testing.assert_allclose(
        seq.hands["right"].tip_object_dist.numpy(), lid.hands["right"].tip_object_dist.numpy(), atol=1.5e-3
    )
    env = _env(emb, seq, training=True)
    assert "articulation" in env.task.observations
    check_env_specs(env)


def test_the_warp_backend_simulates_the_hinge_as_the_cpu_one(emb, lid):
    """The articulated scene on MuJoCo-Warp (Warp's CPU device here): the part's joint value and the contacts read
    as on the CPU backend (float32 and solver details apart)."""
    pytest.importorskip("mujoco_warp", reason="mujoco_warp (MuJoCo-Warp) is not installed: pip install mujoco-warp")
    out = {}
    for backend in ("cpu", "warp"):
        cfg = EnvConfig(task="residual", num_envs=2, training=False)
        env = TrackingEnv(emb, [lid], cfg, SimConfig(threads=1, backend=backend), lid.sides)
        td = env.reset()
        for _ in range(5):
            td = env.step(td.set("action", torch.zeros(env.action_spec.shape)))["next"]
        out[backend] = (env.state.art_q.clone(), td["info", "articulation_error"].clone(), env.state.hand_contacts)
    (q_cpu, e_cpu, c_cpu), (q_gpu, e_gpu, c_gpu) = out["cpu"], out["warp"]
    assert torch.allclose(q_cpu, q_gpu, atol=2e-3) and torch.allclose(e_cpu, e_gpu, atol=2e-3)
    assert bool((c_gpu[:, 1] > 0).all()) and bool((c_cpu[:, 1] > 0).all())  # the left hand holds the box on both
