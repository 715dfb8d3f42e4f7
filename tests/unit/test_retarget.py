"""Batched keypoint retargeting: round trip, limits, warm start, cache, and the real track."""

from __future__ import annotations

import dataclasses
import functools
import time

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.synthetic.fk_motion import fk_sequence, mano_standin, random_motion
from maniptrans.embodiments import load_embodiment
from maniptrans.geometry import quat_mul, rotvec_to_quat
from maniptrans.retarget import (
    RetargetResult,
    RetargetSettings,
    cache_key,
    keypoint_weights,
    kinematic_floor,
    retarget_keypoints,
    retarget_sequence,
)

FAST = RetargetSettings(iterations=60, first_frame_iterations=200, rescue_iterations=60)


pytestmark = pytest.mark.usefixtures("one_torch_thread")


@functools.cache
def hand(name: str, side: str = "right"):
    return load_embodiment(name).hand(side)


def test_weights_follow_reference():
    w = keypoint_weights(RetargetSettings())
    assert w[[4, 8, 12, 16, 20]].tolist() == [25.0, 20.0, 10.0, 7.0, 5.0]
    assert w.sum() == 67.0 + 16.0


def test_settings_validate():
    with pytest.raises(ValueError, match="passes"):
        RetargetSettings(passes=0)
    with pytest.raises(ValueError, match="tip_weights"):
        RetargetSettings(tip_weights=(1.0, 2.0))
    with pytest.raises(ValueError, match="dtype"):
        RetargetSettings(dtype="float16")


@pytest.mark.parametrize("name", ["mano", "shadow"])
def test_round_trip_recovers_own_fk(name):
    """Keypoints of the hand's own FK at known (root pose, q) are fitted within 2 mm at the fingertips."""
    h = hand(name)
    q, pos, quat = random_motion(h, 30, num_keys=3, seed=1)
    traj = fk_sequence(h, q, pos, quat).hands["right"]
    # start from a wrong wrist pose (2 cm, ~8 degrees off) and the default joint pose
    wrist_quat = quat_mul(traj.wrist_quat, rotvec_to_quat(torch.tensor([0.1, -0.05, 0.08]).expand(30, 3)))
    wrist_pos = traj.wrist_pos + torch.tensor([0.01, -0.015, 0.008])
    settings = dataclasses.replace(FAST, iterations=150, smoothness=0.1)
    res = retarget_keypoints(h, traj.joints, wrist_pos, wrist_quat, settings, name)
    assert res.max_fingertip_error < 2e-3, res.summary()
    assert res.mean_fingertip_error < 0.5e-3, res.summary()
    assert (res.root_pos - pos).norm(dim=-1).max() < 5e-3
    # the recovered root/joints reproduce the fitted fingertips through the public FK
    tips = h.fingertips(res.q, res.root_pos, res.root_quat)
    assert torch.allclose((tips - traj.joints[:, [4, 8, 12, 16, 20]]).norm(dim=-1), res.fingertip_error, atol=1e-5)


@pytest.mark.parametrize("name", ["inspire", "shadow", "allegro", "mano"])
def test_joint_limits_respected(name):
    """Even for keypoints the hand cannot reach (a 1.5x MANO hand), every q stays within limits."""
    seq = mano_standin(20, seed=3)
    traj = seq.hands["right"]
    joints = traj.joints[:, :1] + 1.5 * (traj.joints - traj.joints[:, :1])
    h = hand(name)
    settings = dataclasses.replace(FAST, iterations=30, first_frame_iterations=60, rescue_iterations=30)
    res = retarget_keypoints(h, joints, traj.wrist_pos, traj.wrist_quat, settings, name)
    lo, hi = h.joint_limits.unbind(-1)
    assert res.q.shape == (20, h.num_joints)
    assert bool(((res.q >= lo) & (res.q <= hi)).all())
    assert res.keypoint_error.shape == (20, 21) and res.fingertip_error.shape == (20, 5)
    assert torch.equal(torch.isnan(res.keypoint_error[0]), ~h.keypoint_mask)
    assert torch.isfinite(res.root_pos).all() and torch.allclose(res.root_quat.norm(dim=-1), torch.ones(20))


def test_warm_start_helps_and_is_smooth():
    """For the same batch iteration budget the warm start fits at least as well, and q moves smoothly."""
    seq = mano_standin(60, seed=5)
    traj = seq.hands["right"]
    h = hand("shadow")
    budget = dict(iterations=60, passes=1, first_frame_iterations=200)
    warm = retarget_keypoints(h, traj.joints, traj.wrist_pos, traj.wrist_quat, RetargetSettings(**budget))
    cold = retarget_keypoints(
        h, traj.joints, traj.wrist_pos, traj.wrist_quat, RetargetSettings(**budget, warm_start=False)
    )
    assert warm.mean_fingertip_error <= cold.mean_fingertip_error + 1e-4, (warm.summary(), cold.summary())
    assert warm.mean_keypoint_error <= cold.mean_keypoint_error + 1e-4
    dq = (warm.q[1:] - warm.q[:-1]).abs()
    assert dq.mean() < 0.03 and dq.max() < 0.5  # rad per frame at 60 fps


def test_cache_round_trip(tmp_path):
    seq = mano_standin(20, seed=7)
    settings = dataclasses.replace(FAST, iterations=20, first_frame_iterations=40, rescue_iterations=20)
    emb = load_embodiment("inspire")
    t0 = time.perf_counter()
    first = retarget_sequence(seq, emb, settings, cache_root=tmp_path)["right"]
    t_solve = time.perf_counter() - t0
    assert not first.from_cache and len(list(tmp_path.glob("*.npz"))) == 1
    assert not list(tmp_path.glob("*.tmp"))
    t0 = time.perf_counter()
    second = retarget_sequence(seq, emb, settings, cache_root=tmp_path)["right"]
    t_load = time.perf_counter() - t0
    assert second.from_cache and second.cache_key == first.cache_key
    for f in ("root_pos", "root_quat", "q", "keypoint_error", "fingertip_error"):
        torch.testing.assert_close(getattr(first, f), getattr(second, f), rtol=0, atol=0, equal_nan=True)
    assert second.joint_names == first.joint_names and second.embodiment == "inspire"
    assert t_load < 0.2 * t_solve, (t_load, t_solve)
    # the key changes with the sequence, the settings and the side's model
    traj = seq.hands["right"]
    h = emb.hand("right")
    key = cache_key(h, traj.joints, traj.wrist_pos, traj.wrist_quat, settings)
    assert key == first.cache_key
    moved = traj.joints.clone()
    moved[5, 8, 0] += 1e-4
    assert cache_key(h, moved, traj.wrist_pos, traj.wrist_quat, settings) != key
    assert cache_key(h, traj.joints, traj.wrist_pos, traj.wrist_quat, dataclasses.replace(settings, lr=0.1)) != key
    assert cache_key(hand("shadow"), traj.joints, traj.wrist_pos, traj.wrist_quat, settings) != key


def test_result_save_load(tmp_path):
    res = RetargetResult(
        root_pos=torch.zeros(3, 3),
        root_quat=torch.tensor([[1.0, 0, 0, 0]]).expand(3, 4).clone(),
        q=torch.rand(3, 4),
        keypoint_error=torch.full((3, 21), float("nan")),
        fingertip_error=torch.rand(3, 5),
        embodiment="x",
        joint_names=["a", "b", "c", "d"],
    )
    back = RetargetResult.load(res.save(tmp_path / "r.npz"))
    assert torch.equal(back.q, res.q) and back.joint_names == res.joint_names and back.from_cache
    with pytest.raises(ValueError, match="r.npz"):
        (tmp_path / "bad").mkdir()
        RetargetResult.load(tmp_path / "bad" / "r.npz")


def test_nan_keypoints_are_ignored():
    traj = mano_standin(8, seed=9).hands["right"]
    joints = traj.joints.clone()
    joints[2:5, 12] = float("nan")  # middle tip lost for three frames
    settings = dataclasses.replace(FAST, iterations=20, first_frame_iterations=40, rescue_iterations=20)
    res = retarget_keypoints(hand("mano"), joints, traj.wrist_pos, traj.wrist_quat, settings)
    assert torch.isfinite(res.q).all() and torch.isfinite(res.root_pos).all()
    assert torch.isnan(res.fingertip_error[2:5, 2]).all() and torch.isfinite(res.fingertip_error[:2]).all()
    assert 0 < res.mean_fingertip_error <= res.max_fingertip_error < 0.05
    with pytest.raises(ValueError, match="21, 3"):
        retarget_keypoints(hand("mano"), joints[:, :20], traj.wrist_pos, traj.wrist_quat, settings)


def test_missing_side_raises():
    with pytest.raises(KeyError, match="left"):
        retarget_sequence(mano_standin(5), "mano", FAST, sides=["left"], cache=False)


@pytest.mark.parametrize("name", ["shadow", "mano"])
def test_real_track_fingertips_under_1cm(shared, name):
    """The real MediaPipe track (90 frames of it at 60 fps): mean fingertip error under 1 cm."""
    path = shared / "data/human/dex_retargeting_mediapipe/human_joint_right.npy"
    cfg = KeypointsDataConfig(path=str(path))
    cfg.preprocess.start_frame, cfg.preprocess.max_frames = 600, 90
    seq = load_data(OmegaConf.structured(cfg))[0]
    res = retarget_sequence(seq, name, FAST, cache=False)["right"]
    assert res.num_frames == 90
    assert res.mean_fingertip_error < 0.01, res.summary()


@pytest.mark.parametrize("damage", ["empty", "truncated"])
def test_damaged_cache_entry_is_a_miss_that_is_recomputed(tmp_path, caplog, damage):
    """A 0-byte or truncated cache file (a killed writer, a full disk) warns with its path and is rewritten."""
    seq = mano_standin(12, seed=3)
    settings = dataclasses.replace(FAST, iterations=10, first_frame_iterations=20, rescue_iterations=10)
    emb = load_embodiment("inspire")
    first = retarget_sequence(seq, emb, settings, cache_root=tmp_path)["right"]
    (path,) = tmp_path.glob("*.npz")
    good = path.read_bytes()
    path.write_bytes(b"" if damage == "empty" else good[: len(good) // 2])
    with caplog.at_level("WARNING"):
        again = retarget_sequence(seq, emb, settings, cache_root=tmp_path)["right"]
    assert not again.from_cache and str(path) in caplog.text
    torch.testing.assert_close(again.q, first.q)
    assert RetargetResult.load(path).from_cache  # rewritten whole


def test_nan_retarget_result_is_refused_and_not_cached(tmp_path, monkeypatch):
    import maniptrans.retarget.sequence as rs

    seq = mano_standin(6, seed=4)
    real = rs.retarget_keypoints

    def poisoned(*a, **k):
        res = real(*a, **k)
        res.q[2] = float("nan")
        return res

    monkeypatch.setattr(rs, "retarget_keypoints", poisoned)
    settings = dataclasses.replace(FAST, iterations=5, first_frame_iterations=10, rescue_iterations=5)
    with pytest.raises(ValueError, match=r"'mano_standin_right_4'.*right hand.*NaN.*first: \[2\]"):
        retarget_sequence(seq, load_embodiment("inspire"), settings, cache_root=tmp_path)
    assert not list(tmp_path.glob("*.npz"))


def test_retargeting_many_sequences_shows_progress(tmp_path, monkeypatch, capsys):
    """Retargeting 32 clips for a new hand used to run for minutes without a word."""
    from maniptrans.envs.reference import retargeted_inits

    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path))
    settings = dataclasses.replace(FAST, iterations=5, first_frame_iterations=10, rescue_iterations=5)
    seqs = [mano_standin(6, seed=s) for s in (1, 2, 3)]
    inits = retargeted_inits(load_embodiment("inspire"), seqs, ["right"], settings)
    err = capsys.readouterr().err
    # the bar is transient and tqdm skips updates closer than 0.1 s apart: its total shows, the last count may not
    assert len(inits) == 3 and "retarget (inspire)" in err and "0/3" in err and "seq" in err


def _result(keypoint: float, tips: list[float], frames: int = 4) -> RetargetResult:
    kp = torch.full((frames, 21), keypoint)
    kp[:, 20] = float("nan")  # a keypoint with no robot body
    return RetargetResult(
        root_pos=torch.zeros(frames, 3),
        root_quat=torch.tensor([[1.0, 0, 0, 0]]).expand(frames, 4).clone(),
        q=torch.zeros(frames, 2),
        keypoint_error=kp,
        fingertip_error=torch.tensor(tips).expand(frames, 5).clone(),
    )


def test_kinematic_floor_averages_every_hand_in_cm():
    right = _result(0.01, [0.0, 0.01, 0.01, 0.01, 0.02])
    left = _result(0.02, [0.0, 0.01, 0.01, 0.01, 0.04])
    floor = kinematic_floor({"right": right, "left": left})
    assert floor["E_j_cm"] == pytest.approx(1.5) and floor["E_ft_cm"] == pytest.approx(1.2)
    assert floor["E_ft_cm_per_finger"] == pytest.approx([0.0, 1.0, 1.0, 1.0, 3.0])
    assert kinematic_floor({"right": right})["E_ft_cm"] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="at least one hand"):
        kinematic_floor({})


def test_coupling_term_keeps_mimic_joints_near_their_ratio():
    """``coupling_weight``: the Inspire's intermediate joints follow their proximal drives (the RH56's 1:1 mimic
    and the thumb's 1.6 / 2.4) far more closely than the free fit, for a modest keypoint cost."""
    from maniptrans.deploy.coupling import coupling

    seq = mano_standin(40, seed=3)
    traj = seq.hands["right"]
    h = hand("inspire")
    c = coupling(h)
    drivers, matrix, offset = (torch.as_tensor(x) for x in (c.driver_joints, c.matrix, c.offset))

    def fit(weight):
        s = dataclasses.replace(FAST, passes=1, coupling_weight=weight)
        r = retarget_keypoints(h, traj.joints, traj.wrist_pos, traj.wrist_quat, s)
        q = r.q.double()
        return r, (q - (q[:, drivers] @ matrix.T + offset)).abs().max(-1).values.mean()

    free, free_dev = fit(0.0)
    coupled, coupled_dev = fit(100.0)
    assert coupled_dev < 0.5 * free_dev, (float(free_dev), float(coupled_dev))
    assert coupled.mean_keypoint_error < free.mean_keypoint_error + 0.01  # m
    assert "coupling_weight" not in RetargetSettings().to_dict()  # off: the cache keys of the fit without it
    assert RetargetSettings(coupling_weight=1.0).to_dict()["coupling_weight"] == 1.0
