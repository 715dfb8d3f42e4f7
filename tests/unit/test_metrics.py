"""The paper's metrics and success rule on constructed rollouts with known answers."""

import math

import numpy as np
import pytest

from maniptrans.eval.metrics import PAPER_CRITERIA, quat_angle_deg, score, summarize
from maniptrans.eval.rollout import HandRollout, ObjectRollout, Rollout
from maniptrans.eval.table import format_markdown, to_csv, write_text_atomic

T, P, B, N_J = 20, 12, 7, 6


def hand(side="right", tip_offset=0.0, kp_offset=0.0, seed=0):
    """A hand whose simulated tips/keypoints sit ``tip_offset``/``kp_offset`` (m) along z from the reference."""
    rng = np.random.default_rng(seed)
    ref_kp = rng.normal(size=(T, P, 3)) * 0.05
    ref_tips = rng.normal(size=(T, 5, 3)) * 0.05
    z = np.array([0.0, 0.0, 1.0])
    return HandRollout(
        side=side,
        joint_names=[f"j{i}" for i in range(N_J)],
        body_names=[f"b{i}" for i in range(B)],
        q=np.zeros((T, N_J)),
        dq=np.zeros((T, N_J)),
        state=np.zeros((T, 13)),
        joint_state=np.zeros((T, B, 13)),
        tip_force=np.zeros((T, 5, 3)),
        keypoints=ref_kp + kp_offset * z,
        ref_keypoints=ref_kp,
        tips=ref_tips + tip_offset * z,
        ref_tips=ref_tips,
        human_keypoints=np.zeros((T, 21, 3)),
    )


def quat_z(deg):
    h = math.radians(deg) / 2
    return np.array([math.cos(h), 0.0, 0.0, math.sin(h)])


def obj(rot_deg=0.0, pos_offset=0.0, name="object"):
    rng = np.random.default_rng(1)
    ref_pos = rng.normal(size=(T, 3)) * 0.1
    # reference: a varying orientation; simulated: the same turned by rot_deg about a fixed axis
    angles = np.linspace(0, 90, T)
    ref_quat = np.stack([quat_z(a) for a in angles])
    sim_quat = np.stack([quat_z(a + rot_deg) for a in angles])
    state = np.zeros((T, 13))
    state[:, :3] = ref_pos + np.array([pos_offset, 0.0, 0.0])
    state[:, 3:7] = sim_quat
    return ObjectRollout(
        name=name, mesh_path="primitive:box:0.05,0.05,0.05", state=state, ref_pos=ref_pos, ref_quat=ref_quat
    )


def rollout(hands, objects=(), terminated=False, method="m", sequence="s"):
    return Rollout(
        sequence=sequence,
        embodiment="mano",
        method=method,
        fps=60.0,
        start_frame=0,
        seq_len=T,
        terminated=terminated,
        hands={h.side: h for h in hands},
        objects=list(objects),
    )


def test_constant_rotation_offset_gives_that_angle():
    m = score(rollout([hand()], [obj(rot_deg=10.0)]))
    assert m.E_r == pytest.approx(10.0, abs=1e-9)
    assert m.E_t == pytest.approx(0.0, abs=1e-12)


def test_quat_angle_is_sign_invariant_and_accurate_for_tiny_angles():
    q = quat_z(0.001)
    assert quat_angle_deg(q, np.array([1.0, 0, 0, 0])) == pytest.approx(0.001, rel=1e-6)
    assert quat_angle_deg(-q, np.array([1.0, 0, 0, 0])) == pytest.approx(0.001, rel=1e-6)


def test_fingertip_and_keypoint_offsets_in_cm():
    m = score(rollout([hand(tip_offset=0.02, kp_offset=0.05)], [obj(pos_offset=0.01)]))
    assert m.E_ft == pytest.approx(2.0)
    assert m.E_j == pytest.approx(5.0)
    assert m.E_t == pytest.approx(1.0)
    assert m.success  # 5 < 8 cm, 2 < 6 cm, 1 < 3 cm, 0 < 30 deg


def test_bimanual_fingertips_average_over_ten_and_fail_when_one_hand_fails():
    both_ok = score(rollout([hand("right", 0.02), hand("left", 0.04, seed=1)], [obj()]))
    assert both_ok.E_ft == pytest.approx(3.0)  # mean over the 10 fingertips
    assert both_ok.per_hand["left"]["E_ft"] == pytest.approx(4.0)
    assert both_ok.success and both_ok.bimanual
    # the mean over both hands (3.5 cm) is under 6 cm, but the left hand alone (7 cm) is not
    one_bad = score(rollout([hand("right", 0.0), hand("left", 0.07, seed=1)], [obj()]))
    assert one_bad.E_ft == pytest.approx(3.5)
    assert not one_bad.success


@pytest.mark.parametrize(
    "kwargs",
    [
        {"rot_deg": 31.0},
        {"pos_offset": 0.031},
    ],
)
def test_object_thresholds(kwargs):
    assert not score(rollout([hand()], [obj(**kwargs)])).success
    lower = {k: v * 0.9 for k, v in kwargs.items()}
    assert score(rollout([hand()], [obj(**lower)])).success


def test_hand_thresholds():
    assert not score(rollout([hand(tip_offset=0.061)], [obj()])).success
    assert not score(rollout([hand(kp_offset=0.081)], [obj()])).success
    assert score(rollout([hand(tip_offset=0.059, kp_offset=0.079)], [obj()])).success


def test_early_termination_fails_even_with_small_errors():
    m = score(rollout([hand()], [obj()], terminated=True))
    assert m.E_ft == pytest.approx(0.0) and not m.success


def test_hand_only_has_no_object_errors_and_uses_hand_criteria():
    m = score(rollout([hand(tip_offset=0.01)]))
    assert math.isnan(m.E_r) and math.isnan(m.E_t)
    assert m.success
    assert not score(rollout([hand(tip_offset=0.07)])).success


def test_non_finite_keypoint_rows_are_left_out():
    h = hand(kp_offset=0.02)
    h.ref_keypoints[:, 3] = np.nan
    assert score(rollout([h])).E_j == pytest.approx(2.0)


def test_summary_averages_successful_rollouts_and_splits_success_rates():
    ms = [
        score(rollout([hand(tip_offset=0.01)], [obj()])),  # single, success, E_ft 1
        score(rollout([hand(tip_offset=0.03)], [obj()])),  # single, success, E_ft 3
        score(rollout([hand(tip_offset=0.50)], [obj()])),  # single, failure, E_ft 50
        score(rollout([hand(tip_offset=0.01)], [obj()], terminated=True)),  # single, failure
        score(rollout([hand("right", 0.2), hand("left", 0.2, seed=1)], [obj()])),  # bimanual failure
    ]
    row = summarize(ms, "m")
    assert row["E_ft"] == pytest.approx(2.0)  # over the two successful rollouts only
    assert row["SR_single"] == pytest.approx(50.0)
    assert row["SR_bimanual"] == pytest.approx(0.0)
    assert (row["rollouts"], row["single"], row["bimanual"]) == (5, 4, 1)
    every = summarize(ms, "m", successful_only=False)
    assert every["E_ft"] == pytest.approx((1 + 3 + 50 + 1 + 20) / 5)


def test_summary_without_successes_or_bimanual_rollouts_is_nan():
    row = summarize([score(rollout([hand(tip_offset=0.5)], [obj()]))], "m")
    assert all(math.isnan(row[k]) for k in ("E_r", "E_t", "E_j", "E_ft", "SR_bimanual"))
    assert row["SR_single"] == 0.0
    md = format_markdown([row])
    assert "| m | - | - | - | - | 0.0 | - | 1 |" in md


def test_criteria_are_the_papers():
    c = PAPER_CRITERIA
    assert (c.max_rot_deg, c.max_pos_cm, c.max_joint_cm, c.max_tip_cm) == (30.0, 3.0, 8.0, 6.0)


def test_csv_and_atomic_write(tmp_path):
    row = summarize([score(rollout([hand(tip_offset=0.01)], [obj()]))], "m")
    path = write_text_atomic(tmp_path / "t.csv", to_csv([row]))
    lines = path.read_text().splitlines()
    assert lines[0].split(",")[:5] == ["method", "E_r", "E_t", "E_j", "E_ft"]
    assert lines[1].startswith("m,")
    assert not list(tmp_path.glob("*.tmp"))
