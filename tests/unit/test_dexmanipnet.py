import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from maniptrans.export.dexmanipnet import (
    DatasetError,
    filter_rollout,
    read_rollouts,
    read_sequence_info,
    sequence_dir_name,
    write_rollouts,
)
from maniptrans.export.filtering import continuous_quat, low_pass, low_pass_states
from maniptrans.export.frames import FrameDataset, to_frames
from maniptrans.export.manifest import completed
from tests.dexmanipnet_fixtures import SEQUENCES, make_rollout

ROOT = Path(__file__).resolve().parents[2]


def assert_same_rollout(a, b):
    """Every field equal, every array equal bit for bit and of the same dtype."""
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "hands":
            assert list(x) == list(y)
            for side in x:
                assert_same_fields(x[side], y[side])
        elif f.name == "objects":
            assert len(x) == len(y)
            for o, p in zip(x, y, strict=True):
                assert_same_fields(o, p)
        else:
            assert_same_value(f.name, x, y)


def assert_same_fields(a, b):
    for f in dataclasses.fields(a):
        assert_same_value(f.name, getattr(a, f.name), getattr(b, f.name))


def assert_same_value(name, x, y):
    if isinstance(x, np.ndarray):
        assert isinstance(y, np.ndarray) and x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    else:
        assert x == y and type(x) is type(y), (name, x, y)


@pytest.mark.parametrize(
    ("sides", "num_objects"), [(("right",), 1), (("left",), 0), (("right", "left"), 1), (("right", "left"), 2)]
)
def test_round_trip_is_exact(tmp_path, sides, num_objects):
    rs = [make_rollout(i, sides, num_objects, terminated=i == 2) for i in range(3)]
    rs[1] = dataclasses.replace(rs[1], actions=None, reward=None)
    folder = write_rollouts(tmp_path, "seq_a", rs, [False, True, False])
    tag = {1: {"right": "rh", "left": "lh"}[sides[0]], 2: "bih"}[len(sides)]
    assert folder == tmp_path / "sequences" / f"seq_a_{tag}"
    back = read_rollouts(tmp_path, "seq_a", which="all")
    assert [s.success for s in back] == [False, True, False]
    for r, (b, _) in zip(rs, back, strict=True):
        assert_same_rollout(r, b)
    assert [s.rollout.start_frame for s in read_rollouts(folder, which="failed")] == [
        rs[0].start_frame,
        rs[2].start_frame,
    ]
    (ok,) = read_rollouts(folder / "rollouts.hdf5")
    assert_same_rollout(rs[1], ok.rollout)
    assert completed(tmp_path)[f"seq_a_{tag}"]["successful"] == 1
    assert not list(tmp_path.rglob("*.tmp"))


def test_official_keys_layout_and_seq_info(tmp_path):
    rs = [make_rollout(0, ("right", "left"), 2), make_rollout(1, ("right", "left"), 2)]
    folder = write_rollouts(tmp_path, "pour/tea 1", rs, [True, True], extra_info={"source": "synthetic"})
    assert folder.name == "pour-tea-1_bih"
    with h5py.File(folder / "rollouts.hdf5") as f:
        g = f["rollouts/successful/rollout_1"]
        for key in ("q", "dq", "state", "state_manip_obj", "joint_state", "tip_force"):
            assert f"{key}_rh" in g and f"{key}_lh" in g
        assert g["joint_state_rh"].shape == (12, 4, 13) and g["tip_force_lh"].shape == (12, 5, 3)
        # two objects, two hands: object 0 for the right hand, object 1 for the left
        np.testing.assert_array_equal(g["state_manip_obj_rh"][()], rs[1].objects[0].state)
        np.testing.assert_array_equal(g["state_manip_obj_lh"][()], rs[1].objects[1].state)
        assert g["reward"].shape == (12,) and g["actions"].shape == (12, 24)
        assert "failed" in f["rollouts"] and len(f["rollouts/failed"]) == 0
    info = read_sequence_info(folder)
    assert info["type"] == "bih" and info["dexhand"] == "inspire" and info["primitive"] == "single"
    assert info["interaction_mode"] == "bimanual_separate" and info["oid_lh"] == "obj1"
    assert info["objects"][1]["mesh_path"] == "primitive:box:0.05,0.05,0.2"
    assert info["seq_len"] == 19 and info["format_version"] == 1 and info["source"] == "synthetic"
    assert info["num_successful"] == 2 and info["filter_alpha"] is None


def test_filtered_export_stores_the_filter_output(tmp_path):
    r = make_rollout(3, ("right", "left"), 1, T=30)
    write_rollouts(tmp_path, "seq_f", [r], [True], filter_alpha=0.4)
    (back,) = read_rollouts(tmp_path, "seq_f")
    assert_same_rollout(filter_rollout(r, 0.4), back.rollout)
    h, b = r.hands["left"], back.rollout.hands["left"]
    np.testing.assert_allclose(b.q, low_pass(h.q, 0.4))
    np.testing.assert_array_equal(b.q[0], h.q[0])
    np.testing.assert_allclose(b.q[5], 0.4 * h.q[5] + 0.6 * b.q[4])
    np.testing.assert_allclose(np.linalg.norm(b.joint_state[..., 3:7], axis=-1), 1.0, atol=1e-6)
    for kept in ("tip_force", "ref_keypoints", "ref_tips", "human_keypoints"):
        np.testing.assert_array_equal(getattr(b, kept), getattr(h, kept))
    np.testing.assert_array_equal(back.rollout.actions, r.actions)
    np.testing.assert_array_equal(back.rollout.reward, r.reward)
    assert not np.array_equal(b.tips, h.tips)
    folder = tmp_path / "sequences" / "seq_f_bih"
    with h5py.File(folder / "rollouts.hdf5") as f:
        assert bool(f.attrs["filtered"]) and f.attrs["filter_alpha"] == pytest.approx(0.4)
        assert bool(f["rollouts/successful/rollout_0"].attrs["filtered"])
    info = read_sequence_info(folder)
    assert info["filter_alpha"] == 0.4 and "state_manip_obj_lh" in info["filtered_keys"]
    assert "tip_force_rh" not in info["filtered_keys"]


def test_filter_on_states_handles_quaternion_sign_flips():
    T = 20
    s = np.zeros((T, 13))
    s[:, 3] = 1.0
    s[::2, 3:7] *= -1  # the same rotation, sign alternating
    s[:, 0] = np.arange(T)
    out = low_pass_states(s, 0.4)
    np.testing.assert_allclose(np.abs(out[:, 3]), 1.0)
    np.testing.assert_allclose(out[:, 4:7], 0.0)
    assert (continuous_quat(s[:, 3:7])[:, 0] < 0).all()
    np.testing.assert_allclose(out[:, 0], low_pass(s[:, 0], 0.4))
    with pytest.raises(ValueError, match="alpha"):
        low_pass(s, 0.0)


def test_rewriting_a_sequence_replaces_it(tmp_path):
    write_rollouts(tmp_path, "seq_a", [make_rollout(0)] * 3, [True, True, False])
    write_rollouts(tmp_path, "seq_a", [make_rollout(1)], [False])
    assert [s.success for s in read_rollouts(tmp_path, "seq_a_rh", which="all")] == [False]
    assert completed(tmp_path)["seq_a_rh"]["failed"] == 1


def test_writer_rejects_bad_shapes_naming_rollout_and_key(tmp_path):
    r = make_rollout(0)
    bad = dataclasses.replace(r, hands={"right": dataclasses.replace(r.hands["right"], tip_force=np.zeros((12, 4, 3)))})
    with pytest.raises(ValueError, match=r"rollout 1: 'tip_force_rh' has shape \(12, 4, 3\), expected \(12, 5, 3\)"):
        write_rollouts(tmp_path, "seq_a", [r, bad], [True, True])
    with pytest.raises(ValueError, match="2 rollouts but 1 success flags"):
        write_rollouts(tmp_path, "seq_a", [r, r], [True])
    assert not (tmp_path / "sequences" / "seq_a_rh" / "rollouts.hdf5").exists()


def test_missing_and_corrupt_files_name_file_and_key(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"sequences/seq_a_rh/rollouts.hdf5: file not found"):
        read_rollouts(tmp_path / "sequences" / "seq_a_rh")
    folder = write_rollouts(tmp_path, "seq_a", [make_rollout(0)], [True])
    path = folder / "rollouts.hdf5"
    with h5py.File(path, "a") as f:
        del f["rollouts/successful/rollout_0/dq_rh"]
    with pytest.raises(DatasetError, match=r"rollouts.hdf5: group 'rollouts/successful/rollout_0': dataset 'dq_rh'"):
        read_rollouts(folder)
    with h5py.File(path, "a") as f:
        del f["rollouts/failed"]
    with pytest.raises(DatasetError, match=r"rollouts.hdf5: group 'rollouts/failed' missing"):
        read_rollouts(path, which="failed")
    path.write_bytes(b"not hdf5 at all")
    with pytest.raises(DatasetError, match=r"rollouts.hdf5: not a readable HDF5 file"):
        read_rollouts(path)
    (folder / "seq_info.json").write_text("{broken")
    with pytest.raises(ValueError, match=r"seq_info.json: not valid JSON"):
        read_sequence_info(folder)
    with pytest.raises(FileNotFoundError, match="no sequence folder 'nope'"):
        read_rollouts(tmp_path, "nope")


def test_frames_view(tmp_path):
    rs = [make_rollout(i, ("right",), 1, T=10 + i) for i in range(3)]
    write_rollouts(tmp_path, "seq_a", rs, [True, False, True])
    write_rollouts(tmp_path, "seq_d", [make_rollout(7, ("right",), 1, T=5, sequence="seq_d")], [True])
    ds = FrameDataset(tmp_path)
    fr = ds.frames
    assert len(ds) == 9 + 11 + 4 and [e["length"] for e in ds.episodes] == [9, 11, 4]
    assert fr["observation.state"].shape == (24, 6 + 13 + 13) and fr["observation.state"].dtype == np.float32
    assert len(ds.state_names) == 32 and ds.state_names[6] == "right.root.x" and ds.state_names[-1] == "obj0.wz"
    ep1 = fr["episode_index"] == 1
    r = rs[2]
    np.testing.assert_allclose(fr["observation.state"][ep1][:, :6], r.hands["right"].q[:-1], rtol=1e-6)
    np.testing.assert_array_equal(fr["action"][ep1], r.actions[1:])
    np.testing.assert_array_equal(fr["next.reward"][ep1], r.reward[1:])
    assert fr["next.done"].sum() == 3 and fr["next.done"][ep1][-1] and not fr["next.done"][ep1][:-1].any()
    np.testing.assert_array_equal(fr["frame_index"][ep1], np.arange(11))
    np.testing.assert_array_equal(fr["index"], np.arange(24))
    assert fr["timestamp"][ep1][3] == pytest.approx(3 / 60)
    assert set(ds[5]) == set(fr) and ds[5]["observation.state"].shape == (32,)
    assert to_frames(tmp_path, which="failed")["observation.state"].shape == (10, 32)
    write_rollouts(tmp_path, "seq_b", [make_rollout(0, ("left",), 0, sequence="seq_b")], [True])
    with pytest.raises(ValueError, match="different state or action layout"):
        to_frames(tmp_path)


def test_sequence_dir_name_keeps_underscores():
    assert sequence_dir_name("grasp_lift_box", ["right"]) == "grasp_lift_box_rh"
    assert sequence_dir_name("a", ["right", "left"]) == "a_bih"
    with pytest.raises(ValueError, match="sides"):
        sequence_dir_name("a", ["up"])


@pytest.mark.parametrize("die_at", [5, 6, 7, 8])
def test_killed_export_resumes(tmp_path, die_at):
    """The writer dies at each of its four renames for the second sequence; a rerun completes the dataset.

    Renames per sequence: manifest (entry removed), rollouts.hdf5, seq_info.json, manifest (entry added).
    """
    root = tmp_path / "ds"
    cmd = [sys.executable, "-m", "tests.dexmanipnet_fixtures", str(root)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    killed = subprocess.run([*cmd, str(die_at)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert killed.returncode == 137, killed.stderr
    first = sequence_dir_name(*SEQUENCES[0][:2])
    assert list(json.loads((root / "manifest.json").read_text())["sequences"]) == [first]
    assert list(root.rglob("*.tmp"))  # the killed run left its temporary file behind
    rerun = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert rerun.returncode == 0, rerun.stderr
    names = sorted(sequence_dir_name(n, s) for n, s, _ in SEQUENCES)
    assert sorted(completed(root)) == names
    assert not list(root.rglob("*.tmp"))
    for n in names:
        back = read_rollouts(root, n, which="all")
        assert [s.success for s in back] == [True, False]
        assert back[0].rollout.num_frames == 40
    (r,) = read_rollouts(root, first)
    assert_same_rollout(filter_rollout(make_rollout(0, ("right",), 1, T=40, sequence="seq_a"), 0.4), r.rollout)
