"""The rollout recorder on a short reachable reference: shapes, agreement with the env's own errors, freezing."""

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.eval.metrics import score
from maniptrans.eval.rollout import _finite_difference_velocity, record_rollouts
from maniptrans.geometry import quat_mul, rotvec_to_quat
from tests.sequences import fk_sequence

T = 40


@pytest.fixture(scope="module")
def setup():
    seq, init = fk_sequence(("right",), T=T, seed=2, return_init=True)
    env = TrackingEnv(
        load_embodiment("mano"),
        [seq],
        OmegaConf.structured(EnvConfig(num_envs=2, training=False)),
        OmegaConf.structured(SimConfig(threads=1)),
        ["right"],
        [init],
    )
    return env, seq


class PushEnvOne(torch.nn.Module):
    """Retarget-Only, except that env 1 pushes its wrist up at full force (its hand fails after the check delay)."""

    def __init__(self, env):
        super().__init__()
        self.base = RetargetOnlyPolicy(env)

    def forward(self, td):
        td = self.base(td)
        a = td["action"].clone()
        a[1, :3] = torch.tensor([0.0, 0.0, 1.0])
        td["action"] = a
        return td


def env_errors(env, policy, steps):
    """The env's own ``info`` errors along a plain TorchRL rollout: ``(N, steps)`` each, and the done flags."""
    with torch.no_grad():
        td = env.rollout(steps, policy, break_when_any_done=False)
    nxt = td["next"]
    return (
        nxt["info", "tip_error"].squeeze(-1).double().numpy(),
        nxt["info", "joint_error"].squeeze(-1).double().numpy(),
        nxt["done"].squeeze(-1).numpy(),
    )


def test_shapes_and_fields(setup):
    env, seq = setup
    rollouts = record_rollouts(env, RetargetOnlyPolicy(env), "retarget_only", sequences=[seq])
    assert len(rollouts) == 2
    hi = env.scene.hands["right"]
    n, B, P = env.n_joints, len(hi.bodies), env.reader.num_points
    for r in rollouts:
        assert (r.sequence, r.method, r.embodiment, r.seq_len, r.start_frame) == (
            seq.name,
            "retarget_only",
            "mano",
            T,
            0,
        )
        assert not r.terminated and r.failure == "" and r.num_frames == T and not r.bimanual
        assert r.fps == pytest.approx(60.0)
        h = r.hands["right"]
        assert h.q.shape == h.dq.shape == (T, n) and len(h.joint_names) == n
        assert h.state.shape == (T, 13) and h.joint_state.shape == (T, B, 13) and len(h.body_names) == B
        assert h.tip_force.shape == (T, 5, 3) and h.tips.shape == h.ref_tips.shape == (T, 5, 3)
        assert h.keypoints.shape == h.ref_keypoints.shape == (T, P, 3)
        assert h.human_keypoints.shape == (T, 21, 3)
        np.testing.assert_allclose(h.human_keypoints, seq.hands["right"].joints.double().numpy(), atol=1e-6)
        assert r.actions.shape == (T, env.action_dim) and not r.actions[0].any()
        assert r.reward.shape == (T,) and r.reward[0] == 0 and (r.reward[1:] > 0).all()
        assert r.objects == []
        # the root body's record is the root state; its finite-difference velocity is close to the simulator's
        root = list(hi.bodies).index(hi.root_body)
        assert h.body_names[root] == hi.hand.root_body
        np.testing.assert_allclose(h.joint_state[:, root, :7], h.state[:, :7], atol=1e-6)
        np.testing.assert_allclose(h.joint_state[1:, root, 7:10], h.state[1:, 7:10], atol=0.01)
        assert np.isfinite(h.joint_state).all()
    # deterministic: both envs play the same sequence the same way
    np.testing.assert_allclose(rollouts[0].hands["right"].q, rollouts[1].hands["right"].q)
    assert score(rollouts[0]).E_ft < 1.0  # cm: Retarget-Only tracks a reachable reference


def test_recorded_errors_are_the_envs(setup):
    env, _ = setup
    policy = RetargetOnlyPolicy(env)
    r = record_rollouts(env, policy, "retarget_only")[0]
    tip, joint, _ = env_errors(env, policy, T - 1)
    h = r.hands["right"]
    mine_tip = np.linalg.norm(h.tips - h.ref_tips, axis=-1).mean(-1)[1:]
    mine_joint = np.linalg.norm(h.keypoints - h.ref_keypoints, axis=-1).mean(-1)[1:]
    np.testing.assert_allclose(mine_tip, tip[0], rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(mine_joint, joint[0], rtol=1e-5, atol=1e-7)


def test_an_env_stops_at_its_first_done(setup):
    env, _ = setup
    policy = PushEnvOne(env)
    kept, pushed = record_rollouts(env, policy, "pushed")
    tip, _, done = env_errors(env, policy, T - 1)
    first = int(np.flatnonzero(done[1])[0]) + 1  # frame of the first done (frame 0 is the reset)
    assert first < T - 1
    assert pushed.terminated and "hand" in pushed.failure
    assert pushed.num_frames == first + 1
    h = pushed.hands["right"]
    # the frames recorded are the env's up to and including the failing one, nothing after it
    np.testing.assert_allclose(np.linalg.norm(h.tips - h.ref_tips, axis=-1).mean(-1)[1:], tip[1, :first], rtol=1e-5)
    assert not score(pushed).success
    assert not kept.terminated and kept.num_frames == T


class PushLate(torch.nn.Module):
    """Retarget-Only, except that every env throws its wrist up at full force from frame ``start`` on."""

    def __init__(self, env, start: int):
        super().__init__()
        self.env, self.start, self.base = env, start, RetargetOnlyPolicy(env)

    def forward(self, td):
        td = self.base(td)
        if int(self.env.t[0]) >= self.start:
            a = td["action"].clone()
            a[:, :3] = torch.tensor([0.0, 0.0, 1.0])
            td["action"] = a
        return td


def test_a_termination_after_the_success_frame_is_not_a_failure(setup):
    """The official episodes end as successes ``success_margin`` (4) frames before the last: a rollout whose only
    termination comes later is not terminated, and its record ends at that frame. Earlier, it is a failure."""
    env, _ = setup
    success_frame = T - 1 - env.cfg.success_margin
    probe = 22  # past the imitator task's 20 frames before terminations apply
    _, _, done = env_errors(env, PushLate(env, probe), T - 1)
    delay = int(np.flatnonzero(done[0])[0]) + 1 - probe  # frames from the push to the termination it causes
    assert 0 < delay < 8
    late = record_rollouts(env, PushLate(env, success_frame + 1 - delay + 1), "late")[0]
    assert not late.terminated and late.failure == "" and late.num_frames == success_frame + 1
    early = record_rollouts(env, PushLate(env, success_frame - delay - 2), "early")[0]
    assert early.terminated and "hand" in early.failure and early.num_frames <= success_frame + 1


def test_max_frames(setup):
    env, _ = setup
    rollouts = record_rollouts(env, RetargetOnlyPolicy(env), "retarget_only", max_frames=5)
    assert [r.num_frames for r in rollouts] == [5, 5]
    assert not any(r.terminated for r in rollouts)


def test_training_env_is_refused():
    seq, init = fk_sequence(("right",), T=30, seed=2, return_init=True)
    env = TrackingEnv(
        load_embodiment("mano"),
        [seq],
        OmegaConf.structured(EnvConfig(num_envs=1, training=True)),
        OmegaConf.structured(SimConfig(threads=1)),
        ["right"],
        [init],
    )
    with pytest.raises(ValueError, match="training=False"):
        record_rollouts(env, RetargetOnlyPolicy(env), "x")


def test_finite_difference_velocities_of_a_constant_twist():
    """Body velocities in ``joint_state``: a pose moving at constant (v, w) gives exactly (v, w), world frame."""
    v, w, dt = torch.tensor([1.0, 2.0, 3.0]), torch.tensor([0.3, -1.2, 2.0], dtype=torch.float64), 1 / 60
    q0 = rotvec_to_quat(torch.tensor([0.5, 0.2, -0.3], dtype=torch.float64))
    quat = torch.stack([quat_mul(rotvec_to_quat(w * k * dt), q0) for k in range(6)]).numpy()
    pos = torch.stack([v * k * dt for k in range(6)]).double().numpy()
    lin, ang = _finite_difference_velocity(pos[:, None], quat[:, None], dt)  # one body
    np.testing.assert_allclose(lin[:, 0], np.broadcast_to(v.numpy(), (6, 3)), atol=1e-6)
    np.testing.assert_allclose(ang[:, 0], np.broadcast_to(w.numpy(), (6, 3)), atol=1e-9)
