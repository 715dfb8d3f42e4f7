"""Object clearance in the keypoint IK: the depth geometry, the spheres of a hand, and a fit that keeps clear."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import pytest
import torch
import trimesh

from maniptrans.data.schema import ObjectTrajectory, make_sequence
from maniptrans.data.synthetic.fk_motion import fk_sequence, random_motion
from maniptrans.embodiments import load_embodiment
from maniptrans.geometry import quat_to_matrix, rotvec_to_quat
from maniptrans.retarget import RetargetSettings, retarget_sequence
from maniptrans.retarget.cache import cache_key
from maniptrans.retarget.clearance import HandSpheres, ObjectClearance, hand_spheres, hull_planes, object_clearance

FAST = RetargetSettings(iterations=60, first_frame_iterations=200, rescue_iterations=60)


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_depth_is_radius_minus_signed_distance_in_the_objects_frame_beyond_what_is_allowed():
    """A 10 cm cube turned 90 deg about z and moved: spheres of 1 cm at known places around and inside it."""
    planes = hull_planes(trimesh.creation.box((0.1, 0.1, 0.1)))
    assert planes.shape == (6, 4)  # the 12 triangles merge into 6 faces
    rot = quat_to_matrix(rotvec_to_quat(torch.tensor([[0.0, 0.0, math.pi / 2]])))
    pos = torch.tensor([[0.3, 0.0, 0.05]])
    spheres = HandSpheres(torch.zeros(3, dtype=torch.long), torch.zeros(3, 3), torch.full((3,), 0.01))
    term = ObjectClearance(spheres, [planes], [rot], [pos], [torch.tensor([0.002])], 1.0)
    centres = torch.tensor([[[0.355, 0.0, 0.05], [0.3, 0.0, 0.05], [0.3, 0.0, 0.2]]])  # 5 mm out, centre, far
    depth = term.depth(centres, torch.tensor([0]))
    torch.testing.assert_close(depth, torch.tensor([[0.005 - 0.002, 0.06 - 0.002, 0.0]]))  # the far one: clear
    torch.testing.assert_close(term.loss(centres, torch.tensor([0])), torch.tensor([1e4 * (0.003**2 + 0.058**2)]))


def test_spheres_reach_as_deep_as_mujoco_says_the_hand_penetrates_a_box():
    """Shadow at a curled pose, a box pushed into its fingers: the spheres' deepest reach is MuJoCo's deepest
    contact penetration within 3 mm (the spheres cover each collision primitive from inside)."""
    emb = load_embodiment("shadow")
    hand = emb.hand("right")
    spheres = hand_spheres(hand)
    assert len(spheres.radii) > 30 and bool((spheres.radii > 0.003).all())
    q = hand.joint_limits.mean(-1)[None]
    tips = hand.fingertips(q)[0]  # root frame = world here
    centre = tips[1:4].mean(0) + torch.tensor([0.0, 0.0, 0.0])
    spec = hand.spec()
    body = spec.worldbody.add_body(pos=centre.tolist())
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02, 0.02, 0.02], contype=1, conaffinity=1)
    m = spec.compile()
    d = mujoco.MjData(m)
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in hand.joint_names]
    d.qpos[m.jnt_qposadr[ids]] = q[0].numpy()
    mujoco.mj_forward(m, d)
    box_geom = m.ngeom - 1
    mj_depth = max(-c.dist for c in d.contact[: d.ncon] if box_geom in (c.geom1, c.geom2))
    planes = hull_planes(trimesh.creation.box((0.04, 0.04, 0.04)))
    term = ObjectClearance(spheres, [planes], [torch.eye(3)[None]], [centre[None]], [torch.zeros(1)], 1.0)
    centres = hand.tree.points(q, spheres.links, spheres.offsets)
    ours = float(term.depth(centres, torch.tensor([0])).max())
    assert mj_depth > 0.005, mj_depth  # the box does cut into the fingers
    assert abs(ours - mj_depth) < 0.003, (ours, mj_depth)


@pytest.mark.parametrize("name", ["inspire", "shadow"])
def test_every_colliding_primitive_of_the_hand_is_covered(name):
    """Boxes, capsules and spheres alike: each colliding geom's link carries spheres of that geom's radius
    (Inspire's middle phalanges and thumb tip are capsules; the geom type is a numpy integer in the model)."""
    hand = load_embodiment(name).hand("right")
    m = hand.model
    spheres = hand_spheres(hand)
    for g in range(m.ngeom):
        if m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0:
            continue
        link = hand.tree.link_index[mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, int(m.geom_bodyid[g]))]
        radius = float(
            m.geom_size[g][0] if int(m.geom_type[g]) != int(mujoco.mjtGeom.mjGEOM_BOX) else m.geom_size[g].min()
        )
        on_link = spheres.radii[spheres.links == link]
        assert bool(torch.isclose(on_link, torch.tensor(radius)).any()), (name, g, int(m.geom_type[g]), radius)


def _resting_box_in_the_fingers(T: int = 24):
    """A Shadow hand's own motion, and a 4 cm cube resting (constant pose) where its fingertips pass."""
    emb = load_embodiment("shadow")
    hand = emb.hand("right")
    q, pos, quat = random_motion(hand, T, num_keys=2, seed=4)
    seq = fk_sequence(hand, q, pos, quat)
    tips = hand.fingertips(q, pos, quat)  # (T, 5, 3)
    centre = tips[:, 1:4].mean(1).mean(0)
    z = torch.zeros(T, 3)
    box = ObjectTrajectory(
        pos=centre.expand(T, 3).clone(),
        quat=torch.tensor([1.0, 0.0, 0.0, 0.0]).expand(T, 4).clone(),
        lin_vel=z,
        ang_vel=z.clone(),
        mesh_path="primitive:box:0.04,0.04,0.04",
        name="box",
        batch_size=[T],
    )
    return emb, make_sequence({"right": seq.hands["right"]}, {"box": box}, name="box_in_fingers", fps=30.0)


def test_a_fit_with_clearance_keeps_out_of_a_resting_object_and_still_tracks():
    emb, seq = _resting_box_in_the_fingers()
    hand = emb.hand("right")
    off = retarget_sequence(seq, emb, FAST, cache=False)["right"]
    on_settings = dataclasses.replace(FAST, clearance_weight=1.0, clearance_free_depth=0.002)
    on = retarget_sequence(seq, emb, on_settings, cache=False)["right"]
    probe = object_clearance(hand, seq, dataclasses.replace(on_settings, clearance_free_depth=0.0))
    frames = torch.arange(seq.num_frames)

    def deepest(r):
        return probe.depth(hand.tree.points(r.q, *_sphere_points(probe), r.root_pos, r.root_quat), frames).amax(-1)

    before, after = deepest(off), deepest(on)
    # the keypoints are the hand's own, so the fit without the term sinks the fingers 2 cm deep; the term trades
    # the 2 mm it allows for a few mm of fingertip error (measured: 23 -> 6 mm deepest, 4.1 -> 1.0 mm mean)
    assert float(before.max()) > 0.015, before
    assert float(after.max()) < 0.3 * float(before.max()), (before, after)
    assert float(after.mean()) < 0.3 * float(before.mean()), (before, after)
    assert on.mean_fingertip_error < off.mean_fingertip_error + 0.005, (on.summary(), off.summary())


def _sphere_points(term):
    return term.spheres.links, term.spheres.offsets


def test_clearance_is_off_by_default_and_keys_the_cache_only_when_on():
    emb, seq = _resting_box_in_the_fingers(8)
    hand, traj = emb.hand("right"), seq.hands["right"]
    assert object_clearance(hand, seq, FAST) is None
    key = cache_key(hand, traj.joints, traj.wrist_pos, traj.wrist_quat, FAST)
    same = dataclasses.replace(FAST, clearance_held_depth=0.01)  # ignored while the weight is 0
    assert cache_key(hand, traj.joints, traj.wrist_pos, traj.wrist_quat, same) == key
    on = dataclasses.replace(FAST, clearance_weight=1.0)
    term = object_clearance(hand, seq, on)
    keyed = cache_key(hand, traj.joints, traj.wrist_pos, traj.wrist_quat, on, term.digest())
    assert keyed != key
    # the spheres are part of the term: a hand covered differently must not reuse the cached fit
    fewer = dataclasses.replace(term, spheres=HandSpheres(*(x[::2] for x in dataclasses.astuple(term.spheres))))
    assert fewer.digest() != term.digest()
    with pytest.raises(ValueError, match="clearance_weight"):
        RetargetSettings(clearance_weight=-1.0)
