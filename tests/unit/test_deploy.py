"""stage=deploy's pieces: the real hand's coupling and fit, the arm models, and the arm IK's limits."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import torch

pytest.importorskip("mink", reason="the deploy extra (pip install -e '.[deploy]') is not installed")

from maniptrans.deploy.arm import ArmError, add_arm, arm_limits, load_arm  # noqa: E402
from maniptrans.deploy.arm_ik import Placement, ik_model, solve_arm_trajectories  # noqa: E402
from maniptrans.deploy.coupling import coupling, urdf_mimics  # noqa: E402
from maniptrans.deploy.hand_fit import fit_hand  # noqa: E402
from maniptrans.embodiments import load_embodiment  # noqa: E402
from maniptrans.export.filtering import invert_low_pass_states, low_pass_states  # noqa: E402


@pytest.fixture(scope="module")
def inspire():
    return load_embodiment("inspire")


def _smooth_drives(cpl, T: int, seed: int = 0) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    lim = torch.as_tensor(cpl.limits)
    t = torch.linspace(0, 1, T, dtype=torch.float64)[:, None]
    phase = torch.rand(1, lim.shape[0], generator=g, dtype=torch.float64) * 2 * math.pi
    return lim[:, 0] + (lim[:, 1] - lim[:, 0]) * (0.5 + 0.4 * torch.sin(2 * math.pi * t + phase))


def test_inspire_couples_twelve_joints_to_six_drives_with_the_vendor_ratios(inspire, shared):
    cpl = coupling(inspire.hand("right"))
    assert cpl.actuator_names == ["pinky", "ring", "middle", "index", "thumb_bend", "thumb_rotate"]
    assert cpl.matrix.shape == (12, 6) and not cpl.is_identity
    vendor = urdf_mimics(shared / "assets/hands/inspire/inspire_hand_right.urdf")
    assert len(vendor) == 6
    for joint, (driver, mult, off) in vendor.items():
        j, d = cpl.joint_names.index(joint), cpl.joint_names.index(driver)
        col = int(np.flatnonzero(cpl.driver_joints == d)[0])
        assert cpl.matrix[j, col] == pytest.approx(mult) and cpl.offset[j] == pytest.approx(off)
    # every coupled joint stays inside its own limits over the drives' whole range
    lim = inspire.hand("right").joint_limits.double().numpy()
    for corner in (cpl.limits[:, 0], cpl.limits[:, 1]):
        q = cpl.joints(torch.as_tensor(corner)).numpy()
        assert ((q >= lim[:, 0] - 1e-9) & (q <= lim[:, 1] + 1e-9)).all()


def test_rh56_commands_run_from_1000_open_to_0_closed(inspire):
    cpl = coupling(inspire.hand("right"))
    assert np.allclose(cpl.commands(cpl.limits[:, 0]), 1000.0)
    assert np.allclose(cpl.commands(cpl.limits[:, 1]), 0.0)
    mid = cpl.commands(cpl.limits.mean(1))
    assert np.allclose(mid, 500.0)


def test_the_coupled_fit_recovers_known_drive_angles_from_fingertips(inspire):
    hand = inspire.hand("right")
    cpl = coupling(hand)
    u_true = _smooth_drives(cpl, 40)
    q = cpl.joints(u_true).numpy()  # the fingertips of these joints are the targets
    g = torch.Generator().manual_seed(1)
    start = (u_true + 0.15 * torch.randn(u_true.shape, generator=g, dtype=torch.float64)).numpy()
    start = np.clip(start, cpl.limits[:, 0], cpl.limits[:, 1])
    before = fit_hand(hand, cpl, q, iterations=0, init=start)
    fit = fit_hand(hand, cpl, q, init=start, iterations=300)
    assert before.tip_error.mean() > 0.005  # the perturbed start is centimetres off
    assert fit.tip_error.max() < 0.001  # < 1 mm at every fingertip of every frame
    assert ((fit.angles >= cpl.limits[:, 0] - 1e-12) & (fit.angles <= cpl.limits[:, 1] + 1e-12)).all()
    assert np.allclose(fit.joints, cpl.joints(torch.as_tensor(fit.angles)).numpy())


def test_an_uncoupled_hand_exports_its_joints_unchanged():
    hand = load_embodiment("allegro").hand("right")
    cpl = coupling(hand)
    assert cpl.is_identity and cpl.command_range is None and cpl.command_unit == "rad"
    lim = hand.joint_limits.double().numpy()
    q = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * np.random.default_rng(0).uniform(0.1, 0.9, (20, len(lim)))
    fit = fit_hand(hand, cpl, q)
    assert np.array_equal(fit.angles, q) and np.array_equal(fit.commands, q)
    assert fit.tip_error.max() == 0.0


@pytest.mark.parametrize(
    ("name", "zero_flange"),
    [("fr3", (0.088, 0.0, 0.926)), ("panda", (0.088, 0.0, 0.926)), ("ur5e", (-0.8172, -0.2329, 0.0628))],
)
def test_the_arm_models_put_the_flange_where_the_published_kinematics_do(name, zero_flange):
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    add_arm(spec, load_arm(name), "a/", [0, 0, 0], [1, 0, 0, 0])
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert np.allclose(d.xpos[m.body("a/flange").id], zero_flange, atol=1e-4)
    assert np.allclose(m.jnt_range, arm_limits(load_arm(name))[0])  # radians, not MjSpec's default degrees


def test_a_bad_arm_yaml_names_the_file_and_the_key(tmp_path):
    bad = tmp_path / "arm" / "bad.yaml"
    bad.parent.mkdir()
    text = (load_arm.__globals__["arm_file"]("fr3")).read_text().replace("home: [0.0,", "home: [9.0,")
    bad.write_text(text)
    with pytest.raises(ArmError, match=r"bad\.yaml: key 'home\[0\]'"):
        load_arm("bad", (tmp_path,))
    with pytest.raises(ArmError, match="no arm 'nope'.*known"):
        load_arm("nope")


def _mount_path(arm, placement, qs):
    m = ik_model({"right": (arm, placement)})
    d = mujoco.MjData(m)
    sid = m.site("right/mount").id
    pos, quat = [], []
    for q in qs:
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        pos.append(d.site_xpos[sid].copy())
        qq = np.zeros(4)
        mujoco.mju_mat2Quat(qq, d.site_xmat[sid])
        quat.append(qq)
    return np.array(pos), np.array(quat)


@pytest.mark.parametrize("name", ["fr3", "ur5e"])
def test_ik_tracks_a_reachable_hand_path_within_5_mm_and_2_deg(name):
    arm = load_arm(name)
    pl = Placement(np.array([0.3, -0.5, 0.0]), np.array([0.7071, 0, 0, 0.7071]), np.zeros(3), np.array([1.0, 0, 0, 0]))
    t = np.arange(120) / 60.0
    qs = np.array(arm.home) + 0.3 * np.sin(2 * np.pi * 0.5 * t[:, None] + np.arange(len(arm.links)))
    pos, quat = _mount_path(arm, pl, qs)
    tr = solve_arm_trajectories({"right": (arm, pl)}, {"right": (t, pos, quat)}, rate=50.0)["right"]
    assert tr.pos_error.max() < 0.005 and tr.rot_error.max() < 2.0 and tr.reachable.all()


def test_ik_output_never_exceeds_the_joint_position_and_velocity_limits():
    arm = load_arm("fr3")
    pos_lim, vel_lim = arm_limits(arm)
    pl = Placement(np.array([0.3, -0.5, 0.0]), np.array([0.7071, 0, 0, 0.7071]), np.zeros(3), np.array([1.0, 0, 0, 0]))
    t = np.arange(60) / 60.0
    # a path that jumps 30 cm every few frames and leaves the workspace: the IK must lag, never speed
    qs = np.array(arm.home) + 0.3 * np.sin(2 * np.pi * 0.5 * t[:, None] + np.arange(7))
    pos, quat = _mount_path(arm, pl, qs)
    pos[::5] += np.array([0.3, 0.0, -0.2])
    pos[30:] += np.array([0.0, 2.0, 0.0])  # out of reach
    tr = solve_arm_trajectories({"right": (arm, pl)}, {"right": (t, pos, quat)}, rate=50.0)["right"]
    assert ((tr.q >= pos_lim[:, 0]) & (tr.q <= pos_lim[:, 1])).all()
    assert (np.abs(tr.dq) <= vel_lim + 1e-9).all()
    assert not tr.reachable[-5:].any()  # reported as unreachable, not hidden


def test_the_low_pass_filter_of_published_rollouts_inverts_exactly():
    rng = np.random.default_rng(0)
    state = np.zeros((50, 13))
    state[:, :3] = np.cumsum(rng.normal(0, 0.01, (50, 3)), 0)
    rv = np.cumsum(rng.normal(0, 0.05, (50, 3)), 0)
    angle = np.linalg.norm(rv, axis=1, keepdims=True)
    state[:, 3:7] = np.concatenate([np.cos(angle / 2), np.sin(angle / 2) * rv / angle], 1)
    state[:, 7:] = rng.normal(0, 0.1, (50, 6))
    back = invert_low_pass_states(low_pass_states(state, 0.4), 0.4)
    assert np.abs(back[:, :3] - state[:, :3]).max() < 1e-9
    assert np.abs(back[:, 7:] - state[:, 7:]).max() < 1e-9
    assert np.abs(np.abs((back[:, 3:7] * state[:, 3:7]).sum(1)) - 1).max() < 1e-3  # the same rotations


def test_ik_keeps_two_arms_apart_and_off_the_table_when_their_hands_cross():
    arm = load_arm("fr3")
    down = np.array([0.0, 1.0, 0.0, 0.0])  # flange z pointing down at the table
    arms = {
        "right": (arm, Placement(np.array([0.35, -0.5, 0.0]), np.array([0.7071, 0, 0, 0.7071]), np.zeros(3), down)),
        "left": (arm, Placement(np.array([-0.35, -0.5, 0.0]), np.array([0.7071, 0, 0, 0.7071]), np.zeros(3), down)),
    }
    t = np.arange(90) / 60.0
    s = t / t[-1]
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (len(t), 1))
    targets = {  # the hands swap sides at the same height and depth, then dip to 2 cm above the table
        "right": (t, np.stack([0.2 - 0.45 * s, 0.0 * s, 0.25 - 0.23 * s], 1), quat),
        "left": (t, np.stack([-0.2 + 0.45 * s, 0.0 * s, 0.25 - 0.23 * s], 1), quat),
    }
    margin = 0.01
    out = solve_arm_trajectories(arms, targets, rate=50.0, collision_margin=margin)
    m = ik_model(arms)
    d = mujoco.MjData(m)
    geoms = {
        side: [g for g in range(m.ngeom) if m.geom(g).name.startswith(f"{side}/link")] for side in ("right", "left")
    }
    table = m.geom("table").id
    fromto = np.zeros(6)
    worst_arms, worst_table = np.inf, np.inf
    for k in range(len(out["right"].times)):
        for side in ("right", "left"):
            d.qpos[[m.joint(j).qposadr[0] for j in out[side].joint_names]] = out[side].q[k]
        mujoco.mj_forward(m, d)
        for a in geoms["right"]:
            for b in geoms["left"]:
                worst_arms = min(worst_arms, mujoco.mj_geomDistance(m, d, a, b, 1.0, fromto))
        for side in ("right", "left"):
            for g in geoms[side][2:]:  # the base and first link stand on the table
                worst_table = min(worst_table, mujoco.mj_geomDistance(m, d, g, table, 1.0, fromto))
    assert worst_arms > margin - 0.003 and worst_table > margin - 0.003
    assert not (out["right"].reachable.all() and out["left"].reachable.all())  # the crossing was given up somewhere
