import pickle

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders import load_data, load_raw
from maniptrans.data.loaders.keypoints import MANO_TO_OPENPOSE

#: (parent, child) keypoint pairs of the 21-keypoint skeleton
BONES = [(0, 1), (1, 2), (2, 3), (3, 4)] + [
    (0 if k == 0 else b + k - 1, b + k) for b in (5, 9, 13, 17) for k in range(4)
]


def cfg(path, **kw):
    return OmegaConf.structured(KeypointsDataConfig(path=str(path), **kw))


def bone_lengths(joints: torch.Tensor) -> torch.Tensor:
    """``(T, 20)`` bone lengths (m)."""
    return torch.stack([(joints[:, c] - joints[:, p]).norm(dim=-1) for p, c in BONES], -1)


def test_real_mediapipe_track_loads_at_60fps(shared):
    track = shared / "data/human/dex_retargeting_mediapipe/human_joint_right.npy"
    seqs = load_data(cfg(track))
    assert len(seqs) == 1
    seq = seqs[0]
    assert seq.fps == 60.0 and seq.sides == ["right"]
    assert seq.num_frames == 2 * 621 - 1  # 30 fps -> 60 fps over the same duration
    j = seq.hands["right"].joints
    raw = torch.as_tensor(np.load(track))
    lengths = bone_lengths(raw).mean(0)
    print("bone lengths (mm):", [round(float(x) * 1000, 1) for x in lengths])
    # plausible human bones: wrist->middle MCP 7-11 cm, phalanges 1.2-6 cm, near-rigid over time (MediaPipe noise)
    assert 0.07 < float((raw[:, 9] - raw[:, 0]).norm(dim=-1).mean()) < 0.11
    phalanges = [i for i, (p, _) in enumerate(BONES) if p != 0]
    assert ((lengths[phalanges] > 0.012) & (lengths[phalanges] < 0.06)).all()
    assert (bone_lengths(raw).std(0) / lengths < 0.2).all()
    # resampling keeps the bones: 60 fps bone lengths match the 30 fps ones
    assert (bone_lengths(j)[:, phalanges].mean(0) - lengths[phalanges]).abs().max() < 1e-3
    # no global motion in the file: the wrist is lifted above the table, the shifted wrist keypoint moves with it
    assert (j[:, 1:, 2] > 0.02).all()
    assert torch.isfinite(seq.hands["right"].wrist_quat).all()


def test_pkl_list_and_mano_order(tmp_path):
    g = np.random.default_rng(0)
    arr = g.normal(0, 0.05, (40, 21, 3))
    with open(tmp_path / "t.pkl", "wb") as fh:
        pickle.dump(list(arr), fh)
    a = load_raw(cfg(tmp_path / "t.pkl"))[0]
    np.save(tmp_path / "m.npy", arr)
    b = load_raw(cfg(tmp_path / "m.npy", order="mano"))[0]
    assert torch.allclose(b.hands["right"].joints, a.hands["right"].joints[:, MANO_TO_OPENPOSE])
    np.savez(tmp_path / "z.npz", joints=arr, other=np.zeros(3))
    c = load_raw(cfg(tmp_path / "z.npz"))[0]
    assert torch.allclose(c.hands["right"].joints, a.hands["right"].joints)


@pytest.mark.parametrize(
    "writer,message",
    [
        (lambda p: np.save(p / "bad.npy", np.zeros((10, 20, 3))), r"expected a \(T, 21, 3\) keypoint array"),
        (lambda p: np.save(p / "bad.npy", np.full((10, 21, 3), np.nan)), "NaN or inf keypoints in 10 frames"),
        (lambda p: np.savez(p / "bad.npz", a=np.zeros((5, 21, 3)), b=np.zeros((5, 21, 3))), "several arrays"),
        (lambda p: (p / "bad.pkl").write_bytes(b"not a pickle"), "cannot be read"),
    ],
)
def test_bad_track_files_name_the_file(tmp_path, writer, message):
    writer(tmp_path)
    with pytest.raises(ValueError, match=message) as err:
        load_raw(cfg(tmp_path))
    assert str(tmp_path / "bad") in str(err.value)


def test_missing_key_and_unknown_order(tmp_path):
    np.savez(tmp_path / "k.npz", joints=np.zeros((5, 21, 3)))
    with pytest.raises(ValueError, match="missing key 'kp'"):
        load_raw(cfg(tmp_path / "k.npz", key="kp"))
    # an unknown order fails when the config is built, with the choices (an Enum field)
    with pytest.raises(ValueError, match=r"Invalid value 'coco', expected one of \[openpose, mediapipe, mano\]"):
        load_raw(cfg(tmp_path / "k.npz", order="coco"))


def test_missing_path_is_clear(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_raw(cfg(tmp_path / "nowhere"))
    with pytest.raises(FileNotFoundError, match="no .*files in"):
        load_raw(cfg(tmp_path))


def test_degenerate_inputs_are_named(tmp_path, caplog):
    """A 0-frame track, an empty mesh path and a clip too short for min_frames each say which file and why."""
    from maniptrans.data.objects import object_mesh

    empty = tmp_path / "empty.npy"
    np.save(empty, np.zeros((0, 21, 3)))
    with pytest.raises(ValueError, match="empty.npy: the keypoint track has 0 frames"):
        load_data(cfg(empty))
    with pytest.raises(ValueError, match="empty mesh path"):
        object_mesh("")
    short = tmp_path / "short.npy"
    hand = 0.05 * np.random.default_rng(0).random((10, 21, 3)) + np.array([0, 0, 0.1])
    hand[:, 9] = hand[:, 0] + [0.09, 0.0, 0.0]  # a human-sized palm
    np.save(short, hand)
    with caplog.at_level("WARNING"):
        assert load_data(cfg(short)) == []
    assert "short: dropped, 19 frames" in caplog.text and "min_frames=30" in caplog.text


def test_millimetre_track_is_refused_naming_the_unit_key(tmp_path, shared):
    """Millimetre input used to train "successfully" with errors of about 100 m."""
    track = shared / "data/human/dex_retargeting_mediapipe/human_joint_right.npy"
    mm = tmp_path / "mm.npy"
    np.save(mm, np.load(track) * 1000.0)
    with pytest.raises(
        ValueError, match=r"mm.npy: the wrist-to-middle-knuckle \(MCP\) length is .* set data.scale=0.001"
    ):
        load_data(cfg(mm))
    assert load_data(cfg(mm, scale=0.001))[0].num_frames > 0
