import math

import numpy as np
import pytest
import torch

from maniptrans.data.npz import SequenceFormatError, load_sequence, save_sequence
from maniptrans.data.preprocess import (
    add_keypoint_noise,
    apply_wrist_shift,
    make_hand,
    make_object,
    mirror,
    preprocess,
    resample,
    wrist_frame_from_keypoints,
)
from maniptrans.data.schema import make_sequence
from maniptrans.geometry import quat_angle, rotvec_to_quat


def analytic_sequence(T=90, fps=30.0, bimanual=True, with_object=True):
    """Wrist moving along x = 0.1 sin(t), rotating about z at 0.5 rad/s; an articulated object on the table."""
    t = torch.arange(T, dtype=torch.float32) / fps
    g = torch.Generator().manual_seed(0)
    offsets = 0.05 * torch.randn(21, 3, generator=g)
    offsets[0] = 0
    quat = rotvec_to_quat(torch.stack([torch.zeros(T), torch.zeros(T), 0.5 * t], -1))
    hands = {}
    for side, y in (("right", -0.1), ("left", 0.1))[: 2 if bimanual else 1]:
        wrist = torch.stack([0.1 * torch.sin(t), torch.full((T,), y), torch.full((T,), 0.2)], -1)
        hands[side] = make_hand(wrist[:, None] + offsets, quat, fps, side)
    objects = {}
    if with_object:
        pos = torch.stack([0.05 * t, torch.zeros(T), torch.full((T,), 0.03)], -1)
        objects["box"] = make_object(
            pos, quat, fps, mesh_path="primitive:box:0.06,0.06,0.06", name="box", mass=0.1, articulation=0.3 * t
        )
    return make_sequence(hands, objects, name="analytic", fps=fps, source="test", description="analytic motion")


def assert_same(a, b):
    assert a.name == b.name and a.fps == b.fps and a.sides == b.sides and a.object_names == b.object_names
    for s in a.sides:
        for f in (
            "wrist_pos",
            "wrist_quat",
            "wrist_lin_vel",
            "wrist_ang_vel",
            "joints",
            "joints_vel",
            "tip_object_dist",
        ):
            assert torch.equal(getattr(a.hands[s], f), getattr(b.hands[s], f)), f
    for n in a.object_names:
        for f in ("pos", "quat", "lin_vel", "ang_vel", "articulation", "articulation_vel"):
            x, y = getattr(a.objects[n], f), getattr(b.objects[n], f)
            assert (x is None and y is None) or torch.equal(x, y), f
        assert a.objects[n].mesh_path == b.objects[n].mesh_path and a.objects[n].mass == b.objects[n].mass


def test_npz_round_trip_is_exact(tmp_path):
    seq = analytic_sequence()
    path = save_sequence(seq, tmp_path / "s.npz")
    assert_same(seq, load_sequence(path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.npz"]  # nothing half-written left behind
    one = analytic_sequence(bimanual=False, with_object=False)
    assert_same(one, load_sequence(save_sequence(one, tmp_path / "one.npz")))


def _corrupt(tmp_path, **changes):
    path = save_sequence(analytic_sequence(), tmp_path / "s.npz")
    data = dict(np.load(path))
    for k, v in changes.items():
        if v is None:
            data.pop(k)
        else:
            data[k] = v
    np.savez(path, **data)
    return path


@pytest.mark.parametrize(
    "change,message",
    [
        ({"hands.right.joints": None}, "missing key 'hands.right.joints'"),
        ({"hands.left.wrist_pos": np.zeros((90, 2), np.float32)}, "'hands.left.wrist_pos' has shape"),
        ({"objects.box.pos": np.zeros((80, 3), np.float32)}, "'objects.box.pos' has shape"),
        ({"format_version": np.array(99)}, "newer"),
        ({"format": np.array("something")}, "key 'format'"),
    ],
)
def test_npz_bad_input_names_file_and_key(tmp_path, change, message):
    path = _corrupt(tmp_path, **change)
    with pytest.raises(SequenceFormatError, match=message) as err:
        load_sequence(path)
    assert str(path) in str(err.value)


def test_npz_nan_is_rejected(tmp_path):
    joints = np.array(np.load(save_sequence(analytic_sequence(), tmp_path / "x.npz"))["hands.right.joints"])
    joints[3, 4, 1] = np.nan
    with pytest.raises(SequenceFormatError, match="'hands.right.joints' contains NaN"):
        load_sequence(_corrupt(tmp_path, **{"hands.right.joints": joints}))


def test_not_an_npz(tmp_path):
    (tmp_path / "bad.npz").write_text("hello")
    with pytest.raises(SequenceFormatError, match="bad.npz"):
        load_sequence(tmp_path / "bad.npz")
    (tmp_path / "empty.npz").write_bytes(b"")  # np.load raises a bare EOFError on a 0-byte file
    with pytest.raises(SequenceFormatError, match="empty.npz.*not a readable"):
        load_sequence(tmp_path / "empty.npz")


def test_zero_wrist_quaternion_is_rejected_at_load(tmp_path):
    """An all-zero quaternion in one frame used to pass, then turn the whole retargeted sequence into NaN."""
    quat = np.array(np.load(save_sequence(analytic_sequence(), tmp_path / "x.npz"))["hands.right.wrist_quat"])
    quat[7] = 0.0
    with pytest.raises(SequenceFormatError, match=r"s.npz: hand 'right' wrist_quat is not a unit quaternion.*\[7\]"):
        load_sequence(_corrupt(tmp_path, **{"hands.right.wrist_quat": quat}))


def test_mirror_twice_is_identity_and_swaps_sides():
    seq = analytic_sequence(bimanual=False)
    m = mirror(seq)
    assert m.sides == ["left"] and m.name == "analytic_mirrored"
    assert torch.allclose(m.hands["left"].joints[..., 0], -seq.hands["right"].joints[..., 0])
    mm = mirror(m)
    assert mm.name == seq.name and mm.description == seq.description
    for f in ("wrist_pos", "joints", "wrist_lin_vel", "wrist_ang_vel", "joints_vel"):
        assert torch.allclose(getattr(mm.hands["right"], f), getattr(seq.hands["right"], f), atol=1e-6), f
    assert quat_angle(mm.hands["right"].wrist_quat, seq.hands["right"].wrist_quat).max() < 1e-3
    assert torch.allclose(mm.objects["box"].ang_vel, seq.objects["box"].ang_vel, atol=1e-6)


def test_mirrored_angular_velocity_matches_mirrored_orientation():
    m = mirror(analytic_sequence(bimanual=False))
    h = m.hands["left"]
    from maniptrans.data.preprocess import angular_velocity

    assert torch.allclose(angular_velocity(h.wrist_quat, m.fps)[2:-2], h.wrist_ang_vel[2:-2], atol=1e-3)


def test_resample_gives_analytic_velocities():
    seq = analytic_sequence(T=91, fps=30.0)
    r = resample(seq, 60.0)
    assert r.fps == 60.0 and r.num_frames == 181
    t = torch.arange(r.num_frames) / 60.0
    v = r.hands["right"].wrist_lin_vel[5:-5, 0]
    assert (v - 0.1 * torch.cos(t[5:-5])).abs().max() < 2e-3
    w = r.hands["right"].wrist_ang_vel[2:-2]
    assert torch.allclose(w, torch.tensor([0.0, 0.0, 0.5]).expand_as(w), atol=1e-4)
    assert torch.allclose(r.objects["box"].lin_vel[2:-2, 0], torch.tensor(0.05), atol=1e-5)
    assert torch.allclose(r.objects["box"].articulation_vel[2:-2], torch.tensor(0.3), atol=1e-4)
    # slerp: the resampled orientation at t is the rotation by 0.5 t about z
    expected = rotvec_to_quat(torch.stack([torch.zeros_like(t), torch.zeros_like(t), 0.5 * t], -1))
    assert quat_angle(r.hands["right"].wrist_quat, expected).max() < 1e-3


def test_wrist_shift_moves_wrist_away_from_fingers():
    seq = analytic_sequence(bimanual=False, with_object=False)
    j = seq.hands["right"].joints
    s = apply_wrist_shift(seq).hands["right"]
    assert torch.allclose(s.joints[:, 0], j[:, 0] - 0.25 * (j[:, 9] - j[:, 0]), atol=1e-6)
    assert torch.equal(s.joints[:, 1:], j[:, 1:]) and torch.equal(s.wrist_pos, s.joints[:, 0])


def test_noise_has_the_requested_sigma():
    seq = analytic_sequence(T=300, bimanual=False, with_object=False)
    noisy = add_keypoint_noise(seq, 0.01, torch.Generator().manual_seed(0))
    diff = noisy.hands["right"].joints - seq.hands["right"].joints
    assert abs(float(diff.std()) - 0.01) < 5e-4


def test_wrist_frame_from_mano_hand_keypoints():
    """The palm-keypoint estimate recovers the MANO hand's own root orientation within a few degrees."""
    from maniptrans.embodiments import load_embodiment

    for side in ("right", "left"):
        hand = load_embodiment("mano").hand(side)
        g = torch.Generator().manual_seed(1)
        quat = torch.nn.functional.normalize(torch.randn(32, 4, generator=g), dim=-1)
        kp = hand.keypoints(hand.default_pose().expand(32, -1), torch.zeros(32, 3), quat)
        err = quat_angle(wrist_frame_from_keypoints(kp, side), quat)
        assert math.degrees(float(err.max())) < 8.0


def test_preprocess_chain_counts_and_distances():
    from omegaconf import OmegaConf

    from maniptrans.config import PreprocessConfig

    cfg = OmegaConf.structured(PreprocessConfig(mirror=True, max_frames=60, min_frames=30))
    out = preprocess([analytic_sequence(T=90, fps=30.0)], cfg)
    assert len(out) == 2 and all(s.num_frames == 60 and s.fps == 60.0 for s in out)
    d = out[0].hands["right"].tip_object_dist
    assert torch.isfinite(d).all() and (d > 0).all()  # the fingertips float well above the box
    too_short = OmegaConf.structured(PreprocessConfig(min_frames=1000))
    assert preprocess([analytic_sequence()], too_short) == []


def test_press_tips_moves_near_tips_into_the_surface_and_leaves_far_ones():
    """A box of half-width 3 cm at the origin, rotated 90 deg about z; tips at 8 mm, 16 mm, 5 cm off the +x face and
    one 2 mm inside it: press to 3 mm depth with reach 2 cm, full at 1.2 cm."""
    from maniptrans.config import TIPS
    from maniptrans.data.objects import object_mesh
    from maniptrans.data.preprocess import press_tips, tip_object_distances

    T, fps = 4, 60.0
    quat = rotvec_to_quat(torch.tensor([[0.0, 0.0, math.pi / 2]])).expand(T, 4)
    joints = torch.zeros(T, 21, 3)
    joints[:, :, 1] = 0.2  # everything else far away
    gaps = torch.tensor([0.008, 0.016, 0.05, -0.002, 0.008])
    for i, (tip, gap) in enumerate(zip(TIPS, gaps, strict=True)):
        joints[:, tip] = torch.tensor([0.03 + gap, 0.004 * i, 0.0])
    hand = make_hand(joints, torch.tensor([[1.0, 0, 0, 0]]).expand(T, 4), fps, "right")
    box = make_object(torch.zeros(T, 3), quat, fps, mesh_path="primitive:box:0.06,0.06,0.06", name="box")
    seq = make_sequence({"right": hand}, {"box": box}, name="press", fps=fps)
    meshes = {"box": object_mesh(box.mesh_path)}
    seq = tip_object_distances(seq, meshes)
    assert torch.allclose(seq.hands["right"].tip_object_dist[0], gaps, atol=1e-5)
    out = press_tips(seq, meshes, depth=0.003, reach=0.02, full=0.012)
    assert torch.equal(out.hands["right"].tip_object_dist, seq.hands["right"].tip_object_dist)  # the human's timing
    d = tip_object_distances(out, meshes).hands["right"].tip_object_dist[0]
    # fully pressed: 8 mm and -2 mm -> -3 mm; half way (w = 0.5): 16 mm -> 6.5 mm; 5 cm untouched
    assert torch.allclose(d, torch.tensor([-0.003, 0.0065, 0.05, -0.003, -0.003]), atol=1e-5), d
    moved = out.hands["right"].joints - seq.hands["right"].joints
    assert moved[:, [k for k in range(21) if k not in TIPS]].abs().max() == 0  # only tips move
    assert moved[:, TIPS, 1:].abs().max() < 1e-6  # along the face normal (world x)
    assert press_tips(seq, meshes, depth=0.0) is seq


def test_held_weight_ramps_up_before_a_lift_and_down_after_the_object_is_put_down():
    """At 10 fps: the object off the table (1 cm up) in frames 5-7; lead 0.3 s (3 frames), lag 0.2 s (2 frames)."""
    from maniptrans.data.preprocess import held_weight

    height = torch.zeros(12)
    height[5:8] = 0.01
    w = held_weight(height + 0.2, fps=10.0, lift=0.005, lead=0.3, lag=0.2)  # only the height above the lowest counts
    expected = torch.tensor([0, 0, 0, 1 / 3, 2 / 3, 1, 1, 1, 0.5, 0, 0, 0])
    assert torch.allclose(w, expected, atol=1e-6), w
    assert (held_weight(torch.zeros(5), fps=10.0) == 0).all()  # never lifted: never pressed


def test_press_tips_while_held_presses_only_around_the_lift():
    """A tip 8 mm off a box that is on the table in the first half and lifted 2 cm in the second: pressed in the
    lifted frames (and the lead ramp before them), left as captured in the early frames."""
    from maniptrans.config import TIPS
    from maniptrans.data.objects import object_mesh
    from maniptrans.data.preprocess import press_tips, tip_object_distances

    T, fps = 40, 60.0
    pos = torch.zeros(T, 3)
    pos[20:, 2] = 0.02
    joints = torch.zeros(T, 21, 3)
    joints[:, :, 1] = 0.2
    joints[:, TIPS[0]] = torch.tensor([0.03 + 0.008, 0.0, 0.0]) + pos
    hand = make_hand(joints, torch.tensor([[1.0, 0, 0, 0]]).expand(T, 4), fps, "right")
    box = make_object(pos, torch.tensor([[1.0, 0, 0, 0]]).expand(T, 4), fps, mesh_path="primitive:box:0.06,0.06,0.06")
    seq = make_sequence({"right": hand}, {"box": box}, name="held", fps=fps)
    meshes = {"box": object_mesh(box.mesh_path)}
    seq = tip_object_distances(seq, meshes)
    always = tip_object_distances(press_tips(seq, meshes, depth=0.003), meshes).hands["right"].tip_object_dist[:, 0]
    held = press_tips(seq, meshes, depth=0.003, while_held=True)
    d = tip_object_distances(held, meshes).hands["right"].tip_object_dist[:, 0]
    assert torch.allclose(always, torch.full((T,), -0.003), atol=1e-5)
    assert torch.allclose(d[:5], torch.full((5,), 0.008), atol=1e-5)  # more than 0.25 s before the lift
    assert torch.allclose(d[20:], torch.full((T - 20,), -0.003), atol=1e-5)  # lifted
    assert 0.0 < d[15] - -0.003 < 0.011 - 0.002  # on the ramp


def test_squeeze_hands_shifts_a_touching_hand_rigidly_towards_the_object():
    """A box at the origin; the hand's nearest tip 8 mm off its +x face in the first two frames (fully in range),
    16 mm off in the third (half way) and 5 cm off in the last (out of range): a 1 cm squeeze."""
    from maniptrans.config import TIPS
    from maniptrans.data.objects import object_mesh
    from maniptrans.data.preprocess import squeeze_hands, tip_object_distances

    T, fps = 4, 60.0
    joints = torch.zeros(T, 21, 3)
    joints[..., 0] = 0.08  # the hand beside the +x face, 5 cm out
    gaps = torch.tensor([0.008, 0.008, 0.016, 0.05])
    joints[:, TIPS[1], 0] = 0.03 + gaps  # the index tip sets the hand's distance
    hand = make_hand(joints, torch.tensor([[1.0, 0, 0, 0]]).expand(T, 4), fps, "right")
    box = make_object(
        torch.zeros(T, 3),
        torch.tensor([[1.0, 0, 0, 0]]).expand(T, 4),
        fps,
        mesh_path="primitive:box:0.06,0.06,0.06",
        name="box",
    )
    seq = tip_object_distances(
        make_sequence({"right": hand}, {"box": box}, name="squeeze", fps=fps), {"box": object_mesh(box.mesh_path)}
    )
    out = squeeze_hands(seq, depth=0.01, reach=0.02, full=0.012)
    moved = out.hands["right"].joints - seq.hands["right"].joints  # (T, 21, 3)
    assert torch.allclose(moved[..., 0], torch.tensor([-0.01, -0.01, -0.005, 0.0])[:, None].expand(T, 21), atol=1e-6)
    assert moved[..., 1:].abs().max() < 1e-6  # rigid, towards the centre (world -x)
    wrist_moved = out.hands["right"].wrist_pos - seq.hands["right"].wrist_pos
    assert torch.allclose(wrist_moved, moved[:, 0], atol=1e-6)
    assert torch.equal(out.hands["right"].tip_object_dist, seq.hands["right"].tip_object_dist)  # the human's timing
    assert squeeze_hands(seq, depth=0.0) is seq
