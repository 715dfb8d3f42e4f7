"""The synthetic generator: determinism, rigid MANO skeleton, workspace, consistent grasps, task structure."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import torch
import trimesh

from maniptrans.config import TIPS, SyntheticDataConfig
from maniptrans.data.loaders import get_loader
from maniptrans.data.objects import object_mesh
from maniptrans.data.synthetic import (
    FPS,
    PALM,
    TASKS,
    WORKSPACE,
    Primitive,
    bone_lengths,
    generate,
    hand_object_sequence,
    hand_only_trajectory,
    interpolate_keyframes,
    mano_hand,
    mano_keypoints,
    min_jerk,
    sample_primitive,
    sequence_generator,
    skeleton_points,
)
from maniptrans.geometry import quat_apply, quat_conj, quat_mul, quat_to_rotvec

SECONDS = 3.0
HAND_FIELDS = ("wrist_pos", "wrist_quat", "wrist_lin_vel", "wrist_ang_vel", "joints", "joints_vel", "tip_object_dist")


def _tensors(seq) -> dict[str, torch.Tensor]:
    out = {}
    for side in seq.sides:
        h = seq.hands[side]
        for k in HAND_FIELDS:
            out[f"{side}.{k}"] = getattr(h, k)
    for name in seq.object_names:
        o = seq.objects[name]
        for k in ("pos", "quat", "lin_vel", "ang_vel"):
            out[f"{name}.{k}"] = getattr(o, k)
    return out


def _same(a, b) -> bool:
    ta, tb = _tensors(a), _tensors(b)
    return ta.keys() == tb.keys() and all(torch.equal(ta[k], tb[k]) for k in ta)


def _primitive(mesh_path: str) -> Primitive:
    kind, sizes = mesh_path.removeprefix("primitive:").split(":")
    return Primitive(kind, tuple(float(v) for v in sizes.split(",")))


def _rest_keypoints(side: str) -> torch.Tensor:
    """The embodiment's own FK at the zero pose, keypoint 0 replaced by the root (the unshifted MANO wrist)."""
    kp = mano_hand(side).keypoints(torch.zeros(1, 22))[0]
    kp[0] = 0.0
    return kp


@pytest.fixture(scope="module")
def hand_only():
    cfg = SyntheticDataConfig(kind="hand_only", num_sequences=2, seconds=SECONDS, sides=["right", "left"], seed=3)
    return generate(cfg)


@pytest.fixture(scope="module")
def tasks():
    """One sequence per task (both sides allowed), with its info and the generation time."""
    out = {}
    for i, task in enumerate(TASKS):
        start = time.perf_counter()
        seq, info = hand_object_sequence(task, sequence_generator(11, i), SECONDS, sides=("right", "left"))
        out[task] = (seq, info, time.perf_counter() - start)
    return out


# --------------------------------------------------------------------------------------------- building blocks
def test_the_synthetic_schema_names_its_loader():
    assert get_loader(SyntheticDataConfig()) is generate


def test_finger_parallel_fk_equals_the_embodiment_fk():
    for side in ("right", "left"):
        g = torch.Generator().manual_seed(0)
        lo, hi = mano_hand(side).joint_limits.unbind(-1)
        q = lo + (hi - lo) * torch.rand(64, 22, generator=g)
        pos = torch.randn(64, 3, generator=g)
        quat = torch.nn.functional.normalize(torch.randn(64, 4, generator=g), dim=-1)
        ours = mano_keypoints(side, q, pos, quat)
        theirs = mano_hand(side).keypoints(q, pos, quat)
        assert torch.allclose(ours[:, 1:], theirs[:, 1:], atol=1e-6)
        assert torch.equal(ours[:, 0], pos)


def test_min_jerk_keyframes_hit_keys_with_zero_velocity():
    assert torch.allclose(min_jerk(torch.tensor([0.0, 0.5, 1.0])), torch.tensor([0.0, 0.5, 1.0]))
    times, values = torch.tensor([0.0, 1.0, 3.0]), torch.tensor([[0.0], [1.0], [-1.0]])
    t = torch.linspace(-0.5, 3.5, 401)
    x = interpolate_keyframes(times, values, t)[:, 0]
    assert x[0] == 0 and x[-1] == -1
    assert torch.allclose(interpolate_keyframes(times, values, times), values)
    v = torch.gradient(x, spacing=float(t[1] - t[0]))[0]
    at_keys = [int((t - k).abs().argmin()) for k in times]
    assert v[at_keys].abs().max() < 0.05


@pytest.mark.parametrize("kind", ["box", "cylinder", "sphere"])
def test_analytic_sdf_matches_the_primitive_mesh(kind):
    prim = sample_primitive(torch.Generator().manual_seed(1), kind)
    mesh = object_mesh(prim.uri)
    pts = torch.from_numpy(np.random.default_rng(0).uniform(-0.06, 0.06, (400, 3))).float()
    ours = prim.sdf(pts).numpy()
    theirs = -trimesh.proximity.signed_distance(mesh, pts.numpy())  # trimesh: positive inside
    assert np.abs(ours - theirs).max() < 1.5e-3  # tessellation of the cylinder and sphere meshes


# --------------------------------------------------------------------------------------------- hand-only
def test_hand_only_shapes_fps_duration(hand_only):
    T = round(SECONDS * FPS) + 1
    for seq in hand_only:
        assert seq.fps == FPS and seq.num_frames == T and math.isclose(seq.duration, SECONDS)
        assert seq.sides == ["right", "left"] and seq.object_names == []
        for side in seq.sides:
            h = seq.hands[side]
            assert h.side == side
            assert h.joints.shape == (T, 21, 3) and h.wrist_quat.shape == (T, 4)
            assert torch.isinf(h.tip_object_dist).all()
            assert torch.isfinite(h.joints).all() and torch.isfinite(h.joints_vel).all()
    assert not _same(hand_only[0], hand_only[1])


def test_hand_only_is_deterministic_from_the_seed():
    cfg = SyntheticDataConfig(kind="hand_only", num_sequences=2, seconds=1.0, sides=["right"], seed=7)
    a, b = generate(cfg), generate(cfg)
    assert all(_same(x, y) for x, y in zip(a, b, strict=True))
    cfg.seed = 8
    assert not _same(a[0], generate(cfg)[0])
    # sequence i does not depend on how many sequences are made
    cfg.seed, cfg.num_sequences = 7, 1
    assert _same(a[0], generate(cfg)[0])


def test_hand_only_skeleton_is_the_rigid_mano_skeleton(hand_only):
    for seq in hand_only:
        for side in seq.sides:
            h = seq.hands[side]
            bones = bone_lengths(h.joints)
            assert bones.std(0).max() < 1e-6
            assert torch.allclose(bones, bone_lengths(_rest_keypoints(side))[None].expand_as(bones), atol=1e-5)
            # keypoint 0 is the wrist, and the palm keypoints are fixed in the wrist frame (wrist_quat)
            assert torch.equal(h.joints[:, 0], h.wrist_pos)
            local = quat_apply(quat_conj(h.wrist_quat)[:, None], h.joints - h.wrist_pos[:, None])
            palm = _rest_keypoints(side)[list(PALM)]
            assert torch.allclose(local[:, list(PALM)], palm.expand(len(local), -1, -1), atol=1e-5)


def test_hand_only_stays_in_the_workspace_above_the_table(hand_only):
    for seq in hand_only:
        for side in seq.sides:
            h = seq.hands[side]
            lo = torch.tensor([WORKSPACE[side][0], WORKSPACE["y"][0], WORKSPACE["z"][0]])
            hi = torch.tensor([WORKSPACE[side][1], WORKSPACE["y"][1], WORKSPACE["z"][1]])
            assert (h.wrist_pos >= lo - 1e-6).all() and (h.wrist_pos <= hi + 1e-6).all()
            assert h.joints[..., 2].min() > 0.005
            # it really moves: position and orientation change over the sequence
            assert (h.wrist_pos.amax(0) - h.wrist_pos.amin(0)).min() > 0.02
            assert quat_to_rotvec(quat_mul(h.wrist_quat[-1], quat_conj(h.wrist_quat[0]))).norm() > 0.05


def test_hand_only_motion_is_smooth_and_velocities_match_finite_differences(hand_only):
    for seq in hand_only:
        for side in seq.sides:
            h = seq.hands[side]
            fd = torch.gradient(h.wrist_pos, spacing=1 / FPS, dim=0)[0]
            assert (h.wrist_lin_vel - fd).abs().max() < 0.02 * fd.abs().max() + 1e-3
            fd_j = torch.gradient(h.joints, spacing=1 / FPS, dim=0)[0]
            assert (h.joints_vel - fd_j).abs().max() < 0.05 * fd_j.abs().max() + 2e-3
            rel = quat_mul(h.wrist_quat[2:], quat_conj(h.wrist_quat[:-2]))
            fd_w = quat_to_rotvec(rel) * FPS / 2
            assert (h.wrist_ang_vel[1:-1] - fd_w).abs().max() < 0.05 * fd_w.abs().max() + 1e-2
            # human-like: wrist under 1.5 m/s, no keypoint jumps between frames
            assert h.wrist_lin_vel.norm(dim=-1).max() < 1.5
            assert (h.joints[1:] - h.joints[:-1]).norm(dim=-1).max() < 0.03


def test_hand_only_generation_speed():
    gen = sequence_generator(0, 0)
    hand_only_trajectory(gen, 60, FPS, "right")  # warm up
    T = 3000
    start = time.perf_counter()
    hand_only_trajectory(gen, T, FPS, "right")
    fps = T / (time.perf_counter() - start)
    print(f"\nhand-only generation: {fps:.0f} frames/s ({torch.get_num_threads()} threads)")
    assert fps > 200  # loose sanity bound; a few thousand frames/s on one idle core


# --------------------------------------------------------------------------------------------- hand-object
def test_hand_object_structure(tasks):
    T = round(SECONDS * FPS) + 1
    for task, (seq, info, seconds) in tasks.items():
        assert seq.fps == FPS and seq.num_frames == T
        assert seq.description.startswith(f"{task}: ")
        assert len(seq.sides) == (1 if task == "single" else 2)
        assert len(seq.object_names) == (2 if task == "bimanual_two" else 1)
        for name in seq.object_names:
            o = seq.objects[name]
            assert o.mesh_path.startswith("primitive:") and len(object_mesh(o.mesh_path).faces) > 0
            assert math.isnan(o.mass)
        for side in seq.sides:
            assert torch.isfinite(seq.hands[side].tip_object_dist).all()
            assert info.object_of[side] in seq.object_names
        frames = T * len(seq.sides)
        print(f"\n{task}: {seq.description!r}, {frames / seconds:.0f} hand-frames/s ({seconds:.2f} s)")


def test_object_sizes_are_plausible(tasks):
    for task, (seq, _, _) in tasks.items():
        for name in seq.object_names:
            prim = _primitive(seq.objects[name].mesh_path)
            width = 2 * min(prim.half_extents[:2])
            lo, hi = (0.15, 0.25) if task == "bimanual_lift" else (0.04, 0.08)
            assert lo - 1e-4 <= width <= hi + 1e-4, (task, prim)


def test_fingertips_touch_the_surface_while_holding(tasks):
    worst_gap, worst_depth = 0.0, 0.0
    for task, (seq, info, _) in tasks.items():
        for side in seq.sides:
            first, last = info.hold[side]
            assert last - first > 0.15 * seq.num_frames
            contacts = info.contacts[side]
            assert contacts[0] and contacts.sum() >= 3 if task != "bimanual_lift" else contacts.all()
            d = seq.hands[side].tip_object_dist[first : last + 1][:, contacts]
            assert d.max() < 0.005 and d.min() > -0.003, (task, side, d.min(), d.max())
            worst_gap, worst_depth = max(worst_gap, float(d.max())), min(worst_depth, float(d.min()))
            # the grasping hand moves rigidly with its object while holding
            o = seq.objects[info.object_of[side]]
            j = seq.hands[side].joints[first : last + 1]
            local = quat_apply(quat_conj(o.quat[first : last + 1])[:, None], j - o.pos[first : last + 1, None])
            assert (local - local[:1]).abs().max() < 1e-4
    print(f"\nwhile holding: tip-surface distance <= {worst_gap * 1e3:.2f} mm, depth <= {-worst_depth * 1e3:.2f} mm")


def test_tip_distances_agree_with_the_object_mesh(tasks):
    seq, info, _ = tasks["single"]
    side = seq.sides[0]
    o = seq.objects[info.object_of[side]]
    mesh = object_mesh(o.mesh_path)
    for f in (0, info.hold[side][0], seq.num_frames // 2, seq.num_frames - 1):
        tips = seq.hands[side].joints[f, list(TIPS)]
        local = quat_apply(quat_conj(o.quat[f])[None], tips - o.pos[f])
        ref = -trimesh.proximity.signed_distance(mesh, local.double().numpy())
        assert np.abs(seq.hands[side].tip_object_dist[f].numpy() - ref).max() < 1.5e-3


def test_no_penetration_at_any_time(tasks):
    for task, (seq, _, _) in tasks.items():
        for side in seq.sides:
            h = seq.hands[side]
            assert h.tip_object_dist.min() > -0.003, task
            assert h.joints[..., 2].min() > 0.0, task  # above the table
            pts = skeleton_points(h.joints)
            for name in seq.object_names:
                o = seq.objects[name]
                sd = _primitive(o.mesh_path).world_sdf(pts, o.pos, o.quat)
                others = [i for i in range(pts.shape[1]) if i not in TIPS]
                assert sd[:, others].min() > 0.002, (task, side, name)  # bone axes stay outside


def test_objects_rest_on_or_above_the_table(tasks):
    for task, (seq, _, _) in tasks.items():
        for name in seq.object_names:
            o = seq.objects[name]
            low = _primitive(o.mesh_path).lowest_z(o.pos, o.quat)
            assert low.min() > -1e-4, task
            assert low[0].abs() < 1e-4 and low[-1].abs() < 1e-4, task  # starts and ends resting
            assert o.pos[:, 2].max() > o.pos[0, 2] + 0.05, task  # lifted


def test_handover_passes_the_object(tasks):
    seq, info, _ = tasks["handover"]
    giver = [s for s in seq.sides if s != info.receiver][0]
    (g0, g1), (r0, r1) = info.hold[giver], info.hold[info.receiver]
    assert g0 < r0 <= g1 < r1  # both hold for a moment, the receiver keeps it
    end = seq.objects[info.object_of[giver]].pos[-1]
    d_recv = (seq.hands[info.receiver].wrist_pos - end).norm(dim=-1).min()
    d_give = (seq.hands[giver].wrist_pos - end).norm(dim=-1).min()
    assert d_recv < d_give
    start = seq.objects[info.object_of[giver]].pos[0]
    assert start[0] * end[0] < 0  # from the giver's side of the table to the receiver's


def test_bimanual_tasks_use_both_hands(tasks):
    seq, info, _ = tasks["bimanual_lift"]
    assert info.object_of["right"] == info.object_of["left"]
    assert info.hold["right"] == info.hold["left"]
    seq, info, _ = tasks["bimanual_two"]
    assert info.object_of["right"] != info.object_of["left"]
    for side in ("right", "left"):
        assert seq.objects[info.object_of[side]].pos[0, 0] * (1 if side == "right" else -1) > 0


def test_hand_object_is_deterministic_from_the_seed():
    cfg = SyntheticDataConfig(kind="hand_object", num_sequences=1, seconds=1.0, tasks=["single"], seed=5)
    a, b = generate(cfg)[0], generate(cfg)[0]
    assert _same(a, b) and a.description == b.description
    cfg.seed = 6
    assert not _same(a, generate(cfg)[0])


def test_bad_config_raises():
    with pytest.raises(ValueError, match="kind"):
        generate(SyntheticDataConfig(kind="hands"))
    with pytest.raises(ValueError, match="task"):
        generate(SyntheticDataConfig(tasks=["juggle"]))
    with pytest.raises(ValueError, match="shape"):
        generate(SyntheticDataConfig(shapes=["torus"]))
    with pytest.raises(ValueError, match="side"):
        generate(SyntheticDataConfig(kind="hand_only", sides=["middle"]))
