"""Reward, termination, observation and curriculum terms on hand-made states with known answers."""

import functools
import math

import pytest
import torch

from maniptrans.envs import rewards as R
from maniptrans.envs import terminations as X
from maniptrans.envs.curriculum import Curriculum
from maniptrans.envs.observations import ObsContext, hand_target, object_target, proprioception
from maniptrans.envs.state import SimState
from maniptrans.envs.tasks import build_task

N, H, P, n = 3, 1, 4, 5
GROUPS = ["thumb_tip", "index_tip", "level_1"]


def full(value):
    return torch.full((N,), value, dtype=torch.float64)


#: the residual task's terms with the parameters of conf/task/*.yaml (the paper's numbers, which these tests check)
TASK = build_task("residual")
W = TASK.rewards
F = TASK.terminations


def params():
    # points: 0 = thumb tip, 1 = index tip, 2 and 3 = level-1 joints
    mask = torch.tensor([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 1.0]], dtype=torch.float64)
    return R.RewardContext(
        mask,
        torch.tensor([0.9, 0.8, 0.5], dtype=torch.float64),
        torch.tensor([100.0, 90.0, 50.0], dtype=torch.float64),
        GROUPS,
    )


def state(**kw):
    z = lambda *s: torch.zeros(*s, dtype=torch.float64)  # noqa: E731
    quat = z(N, H, 4)
    quat[..., 0] = 1
    oq = z(N, 1, 4)
    oq[..., 0] = 1
    s = SimState(
        root_pos=z(N, H, 3),
        root_quat=quat,
        root_lin_vel=z(N, H, 3),
        root_ang_vel=z(N, H, 3),
        q=z(N, H, n),
        dq=z(N, H, n),
        points=z(N, H, P, 3),
        points_vel=z(N, H, P, 3),
        tips=z(N, H, 5, 3),
        joint_torque=z(N, H, n),
        wrist_force=z(N, H, 3),
        wrist_torque=z(N, H, 3),
        contact_force=z(N, H, 5, 3),
        obj_pos=z(N, 1, 3),
        obj_quat=oq,
        obj_lin_vel=z(N, 1, 3),
        obj_ang_vel=z(N, 1, 3),
        obj_com=z(N, 1, 3),
        obj_mass=torch.tensor([0.1], dtype=torch.float64),
    )
    for k, v in kw.items():
        setattr(s, k, v)
    return s


def reference():
    s = state()
    return {
        "root_pos": s.root_pos.clone(),
        "root_quat": s.root_quat.clone(),
        "wrist_lin_vel": s.root_lin_vel.clone(),
        "wrist_ang_vel": s.root_ang_vel.clone(),
        "points": s.points.clone(),
        "points_vel": s.points_vel.clone(),
        "tip_dist": torch.full((N, H, 5), 0.1, dtype=torch.float64),
        "obj_pos": s.obj_pos.clone(),
        "obj_quat": s.obj_quat.clone(),
        "obj_lin_vel": s.obj_lin_vel.clone(),
        "obj_ang_vel": s.obj_ang_vel.clone(),
    }


def test_one_cm_thumb_offset_gives_09_exp_minus_1():
    pts = torch.zeros(N, H, P, 3, dtype=torch.float64)
    pts[:, :, 0, 2] = 0.01
    terms = R.fingers(state(points=pts), reference(), params())
    assert torch.allclose(terms["thumb_tip"], full(0.9 * math.exp(-1)))
    assert torch.allclose(terms["index_tip"], full(0.8))  # untouched groups get their full weight


def test_level_group_uses_mean_distance():
    pts = torch.zeros(N, H, P, 3, dtype=torch.float64)
    pts[:, :, 2, 0] = 0.02  # one of the two level-1 points 2 cm off -> mean 1 cm
    assert torch.allclose(R.fingers(state(points=pts), reference(), params())["level_1"], full(0.5 * math.exp(-0.5)))


def test_wrist_terms():
    s = state(root_pos=torch.tensor([0.0, 0.0, 0.025], dtype=torch.float64).expand(N, H, 3).clone())
    assert torch.allclose(W["wrist_pos"](s, reference(), params()), full(0.1 * math.exp(-1)))
    angle = 0.3
    quat = torch.tensor([math.cos(angle / 2), math.sin(angle / 2), 0, 0], dtype=torch.float64).expand(N, H, 4)
    assert torch.allclose(
        W["wrist_rot"](state(root_quat=quat.clone()), reference(), params()), full(0.6 * math.exp(-angle))
    )
    v = torch.tensor([0.3, 0.0, 0.0], dtype=torch.float64).expand(N, H, 3).clone()
    assert torch.allclose(W["wrist_vel"](state(root_lin_vel=v), reference(), params()), full(0.1 * math.exp(-0.1)))


def test_power_terms():
    tau = torch.full((N, H, n), 0.5, dtype=torch.float64)
    dq = torch.full((N, H, n), 0.2, dtype=torch.float64)
    assert torch.allclose(
        W["power"](state(joint_torque=tau, dq=dq), reference(), params()), full(0.5 * math.exp(-10 * 0.5))
    )
    f = torch.tensor([2.0, 0, 0], dtype=torch.float64).expand(N, H, 3).clone()
    v = torch.tensor([0.1, 0, 0], dtype=torch.float64).expand(N, H, 3).clone()
    assert torch.allclose(
        W["wrist_power"](state(wrist_force=f, root_lin_vel=v), reference(), params()), full(0.5 * math.exp(-2 * 0.2))
    )


def test_object_and_contact_terms():
    s = state(obj_pos=torch.tensor([0.01, 0, 0], dtype=torch.float64).expand(N, 1, 3).clone())
    assert torch.allclose(W["object_pos"](s, reference(), params()), full(5 * math.exp(-0.8)))
    ref = reference()
    ref["tip_dist"] = torch.tensor([0.0, 0.025, 0.05, 0.0, 0.0], dtype=torch.float64).expand(N, H, 5).clone()
    force = torch.zeros(N, H, 5, 3, dtype=torch.float64)
    force[..., 0, 2] = 2.0  # thumb: w = 1
    force[..., 1, 2] = 4.0  # index: w = 0.5
    force[..., 2, 2] = 9.0  # middle: the reference tip is 5 cm away, w = 0
    assert torch.allclose(
        W["contact"](state(contact_force=force), ref, params()), full(math.exp(-1 / (2.0 + 2.0 + 1e-5)))
    )
    assert torch.allclose(
        R.contact_weights(torch.tensor([0.0, 0.02, 0.025, 0.03, 0.04]), near=0.03, width=0.01),
        torch.tensor([1.0, 1.0, 0.5, 0.0, 0.0]),
        atol=1e-6,
    )


def tparams(scale=1.0, no_contact=None):
    """Scale relative to the end of the curriculum (1: evaluation)."""
    return X.TerminationContext(
        scale, torch.tensor([0.04, 0.045, 0.07], dtype=torch.float64), params().group_mask, no_contact
    )


def test_hand_failure_threshold_and_curriculum_scale():
    pts = torch.zeros(N, H, P, 3, dtype=torch.float64)
    pts[0, :, 0, 0] = 0.039  # thumb just inside 4 cm
    pts[1, :, 0, 0] = 0.041  # just outside
    pts[2, :, 0, 0] = 0.05  # outside at s = 0.7, inside at s = 1 (limit 5.71 cm)
    s = state(points=pts)
    assert X.hand_failure(s, reference(), tparams(1.0)).tolist() == [False, True, True]
    assert X.hand_failure(s, reference(), tparams(1.0 / 0.7)).tolist() == [False, False, False]


def test_object_contact_and_sanity_failures():
    s = state(obj_pos=torch.tensor([[0.0, 0, 0], [0.019, 0, 0], [0.021, 0, 0]], dtype=torch.float64)[:, None])
    assert F["object"](s, reference(), tparams()).tolist() == [False, False, True]
    ref = reference()
    ref["tip_dist"][:, :, 0] = torch.tensor([0.001, 0.001, 0.02], dtype=torch.float64)[:, None]
    no_contact = torch.zeros(N, H, 6, dtype=torch.long)
    no_contact[:, :, 0] = torch.tensor([3, 2, 10])[:, None]
    fingers = functools.partial(X.contact_failure, ref_distance=0.005, frames=3, scope=X.ContactScope.FINGERS)
    assert fingers(state(), ref, tparams(no_contact=no_contact)).tolist() == [True, False, False]
    # the task's scope is the whole hand: a finger without contact does not fail while another body touches
    assert F["contact"](state(), ref, tparams(no_contact=no_contact)).tolist() == [False, False, False]
    no_contact[:, :, 5] = torch.tensor([3, 2, 10])[:, None]
    assert F["contact"](state(), ref, tparams(no_contact=no_contact)).tolist() == [True, False, False]
    v = torch.zeros(N, H, 3, dtype=torch.float64)
    v[1, 0, 0] = 101.0
    assert F["sanity"](state(root_lin_vel=v), reference(), tparams()).tolist() == [False, True, False]


def test_curriculum_schedules():
    c = Curriculum(TASK.curriculum, training=True)
    assert c.value("threshold_scale") == pytest.approx(1.0) and c.scale == pytest.approx(1 / 0.7)
    assert c.value("gravity") == 0.0 and c.value("object_friction") == 3.0 and c.ramps_physics
    c.advance(960)
    assert c.value("gravity") == pytest.approx(0.5) and c.value("object_friction") == pytest.approx(2.0)
    c.advance(3200 - 960)  # s = 0.7 + 0.3 / (2e) after T = 3200 frames
    assert c.value("threshold_scale") == pytest.approx(0.7 + 0.3 / (2 * math.e))
    c.advance(10**6)
    assert c.value("threshold_scale") == pytest.approx(0.7) and c.scale == pytest.approx(1.0)
    assert c.value("gravity") == 1.0 and c.value("object_friction") == 1.0
    evaluation = Curriculum(TASK.curriculum, training=False)
    assert evaluation.scale == 1.0 and evaluation.value("gravity") == 1.0 and not evaluation.ramps_physics
    imitator = Curriculum(build_task("imitator").curriculum, training=True)
    imitator.advance(128000)
    assert imitator.value("threshold_scale") == pytest.approx(0.7 + 0.3 / (2 * math.e)) and not imitator.ramps_physics


def test_a_curriculum_pace_runs_every_schedule_in_fewer_steps():
    """``stage.env.curriculum_pace`` 4: each control step counts 4 frames of every schedule; the steps counted (what
    a checkpoint saves) stay control steps."""
    c = Curriculum(TASK.curriculum, training=True, pace=4)
    c.advance(240)
    assert c.frames == 240
    assert c.value("gravity") == pytest.approx(0.5) and c.value("object_friction") == pytest.approx(2.0)
    c.advance(800 - 240)
    assert c.value("threshold_scale") == pytest.approx(0.7 + 0.3 / (2 * math.e))
    assert Curriculum(TASK.curriculum, training=False, pace=4).value("gravity") == 1.0
    with pytest.raises(ValueError, match="curriculum_pace"):
        Curriculum(TASK.curriculum, training=True, pace=0)


def test_observation_deltas_and_sizes():
    s, ref = state(), reference()
    ref["root_pos"][:] = torch.tensor([0.1, 0.2, 0.3], dtype=torch.float64)
    target = hand_target(s, ref, ObsContext())
    assert target.shape == (N, H * (23 + 9 * P))
    assert torch.allclose(target[:, :3], torch.tensor([0.1, 0.2, 0.3], dtype=torch.float64))
    assert proprioception(s, ref, ObsContext()).shape == (N, H * (3 * n + 13))
    bps = torch.ones(1, 128, dtype=torch.float64)
    assert object_target(s, ref, ObsContext(bps=bps)).shape == (N, 23 + 128 + H * (P + 5))


def test_retarget_wrist_pd_damps_towards_the_reference_velocity():
    """A hand on its reference and moving with it needs no correction; one at rest is pushed along the reference
    velocity (a PD damping towards rest would brake the moving hand and lag ``kd v / kp`` behind)."""
    from maniptrans.envs.observations import RETARGET_WRIST_GAINS, retarget_action

    kp, kd, kr, kw = RETARGET_WRIST_GAINS
    ctx = ObsContext(joint_limits=torch.tensor([[-1.0, 1.0]] * n).expand(H, n, 2))
    ref = reference()
    ref["q"] = torch.zeros(N, H, n, dtype=torch.float64)
    ref["wrist_lin_vel"][..., 0] = 0.2  # m/s along x
    ref["wrist_ang_vel"][..., 2] = 1.0  # rad/s about z
    moving = state(root_lin_vel=ref["wrist_lin_vel"].clone(), root_ang_vel=ref["wrist_ang_vel"].clone())
    a = retarget_action(moving, ref, ctx).reshape(N, H, -1)
    assert a[..., :6].abs().max() < 1e-9
    a = retarget_action(state(), ref, ctx).reshape(N, H, -1)
    assert torch.allclose(a[..., 0], full(kd * 0.2)[:, None]) and torch.allclose(a[..., 5], full(kw * 1.0)[:, None])


def test_release_term_penalises_force_only_on_fingertips_the_human_lifted_off():
    """conf/task/residual_release.yaml: w exp(-decay sum_i |f_i| r_i), r_i from the reference tip distances."""
    release = build_task("residual_release").rewards["release"]
    ref = reference()
    ref["tip_dist"] = torch.tensor([0.0, 0.035, 0.06, 0.0, 0.0], dtype=torch.float64).expand(N, H, 5).clone()
    force = torch.zeros(N, H, 5, 3, dtype=torch.float64)
    assert torch.allclose(release(state(contact_force=force), ref, params()), full(1.0))  # nothing touches
    force[..., 0, 2] = 5.0  # thumb: its reference touches the object, r = 0
    assert torch.allclose(release(state(contact_force=force), ref, params()), full(1.0))
    force[..., 1, 2] = 2.0  # index: its reference is 3.5 cm off, r = 0.5
    force[..., 2, 2] = 1.5  # middle: 6 cm off, r = 1
    assert torch.allclose(release(state(contact_force=force), ref, params()), full(math.exp(-(1.0 + 1.5))))
    assert torch.allclose(
        R.release_weights(torch.tensor([0.0, 0.03, 0.035, 0.04, 0.1]), far=0.03, width=0.01),
        torch.tensor([0.0, 0.0, 0.5, 1.0, 1.0]),
        atol=1e-6,
    )
