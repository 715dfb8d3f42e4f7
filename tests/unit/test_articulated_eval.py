"""Articulated objects in the evaluation and the export (issue #16): the recorded joint values, E_a and its success
threshold, the DexManipNet round trip, the tracking-error plot's articulation panel and the video's moving part."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import h5py
import mujoco
import numpy as np
import pytest
import torch

from maniptrans.config import SimConfig
from maniptrans.data.articulated import joint_json
from maniptrans.data.npz import load_sequence
from maniptrans.data.objects import primitive_uri
from maniptrans.data.preprocess import make_object
from maniptrans.data.schema import make_sequence
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.config import EnvConfig
from maniptrans.envs.reference import retargeted_inits
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.eval.metrics import METRICS, PAPER_CRITERIA, SuccessCriteria, score, summarize
from maniptrans.eval.rollout import HandRollout, ObjectRollout, Rollout, record_rollouts
from maniptrans.eval.table import format_markdown, to_csv
from maniptrans.export.dexmanipnet import filter_rollout, read_rollouts, read_sequence_info, unfiltered, write_rollouts
from maniptrans.export.filtering import low_pass
from maniptrans.export.frame_errors import frame_errors
from maniptrans.export.frames import episode_state, state_names
from maniptrans.export.plots import plot_tracking_errors
from tests.dexmanipnet_fixtures import make_rollout

ROOT = Path(__file__).resolve().parents[2]
FRAMES = 12  # recorded frames per rollout
HINGE = joint_json("hinge", [0, 1, 0], [-0.03, 0, 0.025], (0.0, 2.0), part_pos=[0, 0, 0.03])


def articulated_sequence():
    """The sample box sequence with a lid on a hinge opening from 0 to 1 rad."""
    seq = load_sequence(ROOT / "datasets" / "samples" / "grasp_lift_box.npz")
    o = seq.objects[seq.object_names[0]]
    ang = torch.linspace(0, 1.0, seq.num_frames)
    obj = make_object(
        o.pos,
        o.quat,
        seq.fps,
        primitive_uri("box", [0.06, 0.06, 0.05]),
        "box",
        float("nan"),
        ang,
        part_mesh_path=primitive_uri("box", [0.06, 0.06, 0.01]),
        joint=HINGE,
    )
    return seq, make_sequence({s: seq.hands[s] for s in seq.sides}, {"box": obj}, name="art", fps=seq.fps)


def make_env(emb, seq):
    inits = retargeted_inits(emb, [seq], list(seq.sides))
    cfg = EnvConfig(task="residual", num_envs=2, training=False)
    return TrackingEnv(emb, [seq], cfg, SimConfig(threads=1), list(seq.sides), inits)


@pytest.fixture(scope="module")
def recorded():
    """``(env, sequence, rollout)`` of Retarget-Only on the articulated sequence, and the rigid one's rollout."""
    emb = load_embodiment("inspire")
    rigid_seq, seq = articulated_sequence()
    env = make_env(emb, seq)
    (r, _) = record_rollouts(env, RetargetOnlyPolicy(env), "retarget_only", FRAMES, sequences=[seq])
    rigid_env = make_env(emb, rigid_seq)
    (rigid, _) = record_rollouts(rigid_env, RetargetOnlyPolicy(rigid_env), "retarget_only", FRAMES, [rigid_seq])
    return env, seq, r, rigid


# ------------------------------------------------------------------------------------------------ recording
def test_record_holds_the_joint_values(recorded):
    env, seq, r, rigid = recorded
    assert env.num_articulated == 1 and r.num_frames == FRAMES
    (o,) = r.objects
    assert o.articulated and o.joint_type == "hinge"
    assert o.articulation.shape == o.ref_articulation.shape == (FRAMES,)
    assert o.part_mesh_path == seq.objects["box"].part_mesh_path and o.joint == HINGE
    np.testing.assert_allclose(o.ref_articulation, seq.objects["box"].articulation[:FRAMES].double().numpy())
    assert o.articulation[0] == pytest.approx(o.ref_articulation[0], abs=1e-6)  # reset to the reference angle
    # the rigid scene records no articulation
    (ro,) = rigid.objects
    assert not ro.articulated and ro.ref_articulation is None and ro.joint_type == "" and ro.joint == ""


def test_recorded_joint_error_is_the_envs(recorded):
    env, _, r, _ = recorded
    policy = RetargetOnlyPolicy(env)
    with torch.no_grad():
        td = env.rollout(FRAMES - 1, policy, break_when_any_done=False)
    info = td["next", "info", "articulation_error"].squeeze(-1).double().numpy()  # (N, T - 1) rad
    o = r.objects[0]
    np.testing.assert_allclose(np.abs(o.articulation - o.ref_articulation)[1:], info[0], rtol=1e-5, atol=1e-6)


def test_E_a_is_the_mean_joint_error_in_degrees(recorded):
    _, _, r, _ = recorded
    o = r.objects[0]
    m = score(r)
    expected = float(np.degrees(np.abs(o.articulation - o.ref_articulation).mean()))
    assert m.E_a == pytest.approx(expected, rel=1e-12)
    assert m.per_object["box"]["E_a"] == m.E_a and m.articulated
    assert m.as_row()["E_a_box"] == m.E_a
    assert np.mean(frame_errors(r)["E_a"]) == pytest.approx(m.E_a, rel=1e-9)


def test_rigid_rollout_has_no_E_a_and_the_old_success(recorded):
    *_, rigid = recorded
    m = score(rigid)
    assert math.isnan(m.E_a) and not m.articulated
    row = m.as_row()
    assert math.isnan(row["E_a"]) and not any(k.startswith("E_a_") for k in row)
    # success by the rules without an articulation criterion
    hands_ok = all(v["E_j"] < 8.0 and v["E_ft"] < 6.0 for v in m.per_hand.values())
    objects_ok = all(v["E_r"] < 30.0 and v["E_t"] < 3.0 for v in m.per_object.values())
    assert m.success == (not rigid.terminated and hands_ok and objects_ok)
    assert "E_a" not in frame_errors(rigid)


# ------------------------------------------------------------------------------------------------ success rule
T = 20


def _hand():
    z = np.zeros
    return HandRollout(
        "right", ["j0"], ["b0"], z((T, 1)), z((T, 1)), z((T, 13)), z((T, 1, 13)), z((T, 5, 3)), z((T, 4, 3)),
        z((T, 4, 3)), z((T, 5, 3)), z((T, 5, 3)), z((T, 21, 3)),
    )  # fmt: skip


def _object(joint_type: str | None, offset: float = 0.0, name: str = "box") -> ObjectRollout:
    """An object exactly at its reference; articulated (``joint_type``) with its joint ``offset`` (rad or m) off."""
    state = np.zeros((T, 13))
    state[:, 3] = 1.0
    o = ObjectRollout(name, "primitive:box:0.05,0.05,0.05", state, np.zeros((T, 3)), state[:, 3:7].copy())
    if joint_type is not None:
        ref = np.linspace(0.0, 0.8, T)
        o.articulation, o.ref_articulation, o.joint_type = ref + offset, ref, joint_type
    return o


def _rollout(*objects: ObjectRollout) -> Rollout:
    return Rollout("s", "inspire", "m", 60.0, 0, T, False, {"right": _hand()}, list(objects))


@pytest.mark.parametrize(
    ("joint_type", "bad", "good", "expected_bad"),
    [("hinge", math.radians(16.0), math.radians(14.0), 16.0), ("slide", 0.031, 0.029, 3.1)],
)
def test_articulation_threshold_decides_success(joint_type, bad, good, expected_bad):
    failing, passing = score(_rollout(_object(joint_type, bad))), score(_rollout(_object(joint_type, good)))
    assert failing.E_a == pytest.approx(expected_bad) and not failing.success
    assert passing.success and failing.E_r == passing.E_r == 0.0
    # a sign-flipped error counts the same; a looser criterion lets the bad one pass
    assert not score(_rollout(_object(joint_type, -bad))).success
    loose = SuccessCriteria(max_articulation_deg=20.0, max_articulation_cm=4.0)
    assert score(_rollout(_object(joint_type, bad)), loose).success
    assert PAPER_CRITERIA.max_articulation_deg == 15.0 and PAPER_CRITERIA.max_articulation_cm == 3.0


def test_E_a_averages_the_articulated_objects_and_rigid_ones_are_unchanged():
    m = score(_rollout(_object("hinge", math.radians(10.0)), _object(None, name="cup")))
    assert m.E_a == pytest.approx(10.0) and m.success
    assert "E_a" in m.per_object["box"] and "E_a" not in m.per_object["cup"]
    both = score(_rollout(_object("hinge", math.radians(10.0)), _object("hinge", math.radians(20.0), "cup")))
    assert both.E_a == pytest.approx(15.0) and not both.success  # the second object fails on its own
    # a non-finite reference frame is left out
    o = _object("hinge", math.radians(10.0))
    o.ref_articulation[3] = np.nan
    assert score(_rollout(o)).E_a == pytest.approx(10.0)
    rigid = score(_rollout(_object(None)))
    assert math.isnan(rigid.E_a) and rigid.success


def test_summary_and_table_show_E_a_only_with_articulation():
    rigid = [score(_rollout(_object(None)))]
    row = summarize(rigid, "m")
    assert set(METRICS) <= set(row) and math.isnan(row["E_a"]) and row["SR_single"] == 100.0
    md = format_markdown([row])
    assert "E_a" not in md and md.splitlines()[0].count("|") == 9  # the rigid table as before
    assert "| - |" in format_markdown([row], articulation=True).splitlines()[-1]
    assert to_csv([row]).splitlines()[1].split(",")[5] == ""  # E_a column, empty for NaN
    art = summarize([score(_rollout(_object("hinge", math.radians(5.0))))], "m")
    md = format_markdown([art])
    assert "E_a (deg/cm)" in md.splitlines()[0] and "| 5.00 |" in md.splitlines()[-1]


# ------------------------------------------------------------------------------------------------ export
def test_export_round_trip_of_the_joint_values_is_exact(recorded, tmp_path):
    _, seq, r, _ = recorded
    failed = dataclasses.replace(r, terminated=True)
    write_rollouts(tmp_path, seq.name, [r, failed], [True, False])
    back = read_rollouts(tmp_path, seq.name, which="all")
    for original, (stored, _) in zip([r, failed], back, strict=True):
        o, b = original.objects[0], stored.objects[0]
        for key in ("articulation", "ref_articulation", "state", "ref_pos", "ref_quat"):
            x, y = getattr(o, key), getattr(b, key)
            assert x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y), key
        assert (b.joint_type, b.part_mesh_path, b.joint) == (o.joint_type, o.part_mesh_path, o.joint)
    info = read_sequence_info(tmp_path / "sequences" / f"{seq.name}_rh")
    assert info["objects"][0]["joint_type"] == "hinge" and info["objects"][0]["joint"] == HINGE
    # the per-frame view appends the joint value to the object's state
    assert state_names(r)[-1] == "box.joint"
    np.testing.assert_array_equal(episode_state(r)[:, -1], r.objects[0].articulation.astype(np.float32))


def test_filtered_export_filters_the_joint_like_the_state_and_inverts(recorded, tmp_path):
    _, seq, r, _ = recorded
    write_rollouts(tmp_path, seq.name, [r], [True], filter_alpha=0.4)
    ((stored, _),) = read_rollouts(tmp_path, seq.name)
    o, b = r.objects[0], stored.objects[0]
    np.testing.assert_array_equal(b.articulation, filter_rollout(r, 0.4).objects[0].articulation)
    np.testing.assert_allclose(b.articulation, low_pass(o.articulation, 0.4))
    np.testing.assert_array_equal(b.ref_articulation, o.ref_articulation)  # references are never filtered
    raw = unfiltered(stored, 0.4).objects[0]
    np.testing.assert_allclose(raw.articulation, o.articulation, rtol=0, atol=1e-12)
    np.testing.assert_allclose(raw.state[:, :3], o.state[:, :3], rtol=0, atol=1e-12)
    info = read_sequence_info(tmp_path / "sequences" / f"{seq.name}_rh")
    assert "object0_articulation" in info["filtered_keys"] and "object0_ref_articulation" not in info["filtered_keys"]


def test_rigid_export_has_no_articulation_keys(tmp_path):
    r = make_rollout(0, ("right",), 1)
    folder = write_rollouts(tmp_path, "seq_a", [r], [True])
    with h5py.File(folder / "rollouts.hdf5") as f:
        g = f["rollouts/successful/rollout_0"]
        assert not [k for k in g if "articulation" in k]
        assert not {"object_joint_types", "object_part_mesh_paths", "object_joints"} & set(g.attrs)
    assert set(read_sequence_info(folder)["objects"][0]) == {"name", "mesh_path"}
    ((back, _),) = read_rollouts(folder)
    assert not back.objects[0].articulated and back.objects[0].joint_type == ""


# ------------------------------------------------------------------------------------------------ views
def test_tracking_error_plot_gets_an_articulation_panel(recorded, tmp_path):
    from PIL import Image

    _, _, r, rigid = recorded
    art = plot_tracking_errors([r, dataclasses.replace(r, method="other")], tmp_path / "art.png", panel=(200, 100))
    plain = plot_tracking_errors(rigid, tmp_path / "rigid.png", panel=(200, 100))
    assert Image.open(art).size == (400, 300)  # 5 panels: three rows
    assert Image.open(plain).size == (400, 200)  # 4 panels: as before


def test_video_moves_the_part_and_its_ghost(recorded):
    from maniptrans.export.video import build_render_model, rollout_objects, set_frame

    env, _, r, _ = recorded
    o = r.objects[0]
    opened = dataclasses.replace(
        r, objects=[dataclasses.replace(o, articulation=np.linspace(0, 1.5, FRAMES), ref_articulation=o.articulation)]
    )
    rm = build_render_model(load_embodiment("inspire"), ["right"], rollout_objects(opened))
    obj = rm.articulated["box"]
    assert rm.qpos_articulation["box"] == rm.model.joint("box/joint").qposadr[0] == env.scene.objects["box"].joint_qpos
    part = rm.model.body("box/part").id
    for i in (0, FRAMES - 1):
        set_frame(rm, opened, i)
        assert rm.data.qpos[rm.qpos_articulation["box"]] == opened.objects[0].articulation[i]
        base_rot = rm.data.xmat[rm.model.body("box").id].reshape(3, 3)
        pos, rot = obj.part_pose(opened.objects[0].state[i, :3], base_rot, opened.objects[0].articulation[i])
        np.testing.assert_allclose(rm.data.xpos[part], pos, atol=1e-6)
        np.testing.assert_allclose(rm.data.xmat[part].reshape(3, 3), rot, atol=1e-6)
        # the part's ghost sits at the reference joint value on the base's reference pose
        ref_rot = np.zeros(9)
        mujoco.mju_quat2Mat(ref_rot, opened.objects[0].ref_quat[i] / np.linalg.norm(opened.objects[0].ref_quat[i]))
        ref_pos, ref_part = obj.part_pose(o.ref_pos[i], ref_rot.reshape(3, 3), o.articulation[i])
        ghost = rm.ghost_part_body["box"]
        np.testing.assert_allclose(rm.data.xpos[ghost], ref_pos, atol=1e-6)
        np.testing.assert_allclose(rm.data.xmat[ghost].reshape(3, 3), ref_part, atol=1e-6)
    # the lid's geoms, in the base frame, swing about the hinge: opened by 1.5 rad they moved by centimetres
    base, geoms = rm.model.body("box").id, np.flatnonzero(rm.model.geom_bodyid == part)

    def lid_in_base(i):
        set_frame(rm, opened, i)
        rel = rm.data.geom_xpos[geoms] - rm.data.xpos[base]
        return rel @ rm.data.xmat[base].reshape(3, 3)

    assert np.linalg.norm(lid_in_base(FRAMES - 1) - lid_in_base(0), axis=-1).min() > 0.02


def test_video_renders_an_articulated_rollout(gl, recorded):
    from maniptrans.export.video import _overlay_lines, build_render_model, render_frames, rollout_objects

    _, _, r, _ = recorded
    rm = build_render_model(load_embodiment("inspire"), ["right"], rollout_objects(r))
    frames = list(render_frames(r, rm, width=96, height=64, max_frames=2))
    assert len(frames) == 2 and frames[0].shape == (64, 96, 3)
    errors = {k: np.zeros(FRAMES) for k in frame_errors(r)}
    assert "E_a 0.0 deg" in _overlay_lines(r, 0, FRAMES, errors)[-1]


def test_video_needs_the_part_and_joint_of_an_articulated_record(recorded):
    from maniptrans.export.video import rollout_objects

    _, _, r, _ = recorded
    bare = dataclasses.replace(r, objects=[dataclasses.replace(r.objects[0], joint="")])
    with pytest.raises(ValueError, match="part_mesh_path or joint"):
        rollout_objects(bare)
