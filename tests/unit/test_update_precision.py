"""The PPO update's and the collector's matmul precision (``algo.update_precision``, ``algo.collect_precision``):
bfloat16 backbones, float32 heads and loss."""

import pytest
import torch

from maniptrans.config import EnvConfig, SimConfig, compose_config
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.networks import GaussianPolicyNet, ValueNet
from maniptrans.rl.precision import resolve_collect_precision, resolve_update_precision, update_autocast
from maniptrans.rl.train import TimedPolicy, build_imitator_policy, build_ppo
from tests.sequences import fk_sequence


def test_settings_resolve_and_a_bad_one_is_named():
    assert resolve_update_precision("float32", "cpu") == torch.float32
    assert resolve_update_precision("bfloat16", "cpu") == torch.bfloat16
    assert resolve_update_precision("auto", "cuda") == torch.float32  # GPUs keep float32
    assert resolve_update_precision("auto", "cpu") in (torch.float32, torch.bfloat16)
    with pytest.raises(ValueError, match=r"algo.update_precision.*auto, float32, bfloat16.*'half'"):
        resolve_update_precision("half", "cpu")


def test_collection_follows_the_update_unless_told():
    assert resolve_collect_precision("auto", torch.bfloat16) == torch.bfloat16
    assert resolve_collect_precision("auto", torch.float32) == torch.float32
    assert resolve_collect_precision("float32", torch.bfloat16) == torch.float32
    assert resolve_collect_precision("bfloat16", torch.float32) == torch.bfloat16
    with pytest.raises(ValueError, match=r"algo.collect_precision.*auto, float32, bfloat16.*'fp8'"):
        resolve_collect_precision("fp8", torch.float32)


def test_a_bfloat16_collector_logs_the_probability_of_the_action_it_took():
    """The collector's policy under bfloat16: float32 outputs near float32's, and the logged log-probability is the
    one of the sampled action under the distribution it logged (what the PPO ratio divides by)."""
    seq = fk_sequence(("right",), T=40)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="imitator", num_envs=16), SimConfig())
    torch.manual_seed(0)
    policy = build_imitator_policy(env, compose_config(["algo=ppo_cpu"]).algo.network)
    td = env.reset()
    out = {}
    for dtype in (torch.float32, torch.bfloat16):
        torch.manual_seed(2)  # the same noise
        out[dtype] = TimedPolicy(policy.actor, {}, dtype)(td.clone())
    o32, o16 = out[torch.float32], out[torch.bfloat16]
    for key in ("loc", "scale", "action", "action_log_prob"):
        assert o16.get(key).dtype == torch.float32, key
    assert not torch.equal(o32.get("loc"), o16.get("loc"))  # bfloat16 did run
    torch.testing.assert_close(o16.get("loc"), o32.get("loc"), atol=0.05, rtol=0.05)
    dist = torch.distributions.Independent(torch.distributions.Normal(o16.get("loc"), o16.get("scale")), 1)
    torch.testing.assert_close(o16.get("action_log_prob"), dist.log_prob(o16.get("action")))


def test_heads_stay_float32_inside_the_autocast_and_gradients_match_float32():
    torch.manual_seed(0)
    actor, critic = GaussianPolicyNet(300, 18, [], [256, 128]), ValueNet(300, [], [256, 128])
    obs = torch.randn(512, 300)

    def grads(dtype):
        actor.zero_grad(), critic.zero_grad()
        with update_autocast(dtype, "cpu"):
            loc, scale = actor(obs)
            value = critic(obs)
            assert loc.dtype == scale.dtype == value.dtype == torch.float32
            loss = (loc - 0.3).pow(2).mean() + scale.log().mean() + (value - 1.0).pow(2).mean()
        loss.backward()
        return torch.cat([p.grad.flatten() for p in [*actor.parameters(), *critic.parameters()]])

    g32, g16 = grads(torch.float32), grads(torch.bfloat16)
    assert all(p.dtype == torch.float32 for p in actor.parameters())  # the weights are never cast in place
    cosine = torch.nn.functional.cosine_similarity(g32, g16, dim=0)
    assert cosine > 0.999, f"bfloat16 gradients point elsewhere than float32's (cosine {float(cosine):.4f})"
    assert not torch.equal(g32, g16)  # bfloat16 did run: the matmuls rounded differently


def test_a_bfloat16_update_moves_the_policy_like_a_float32_one():
    """The same batch and starting weights: both updates change the actor, and by about the same step."""
    seq = fk_sequence(("right",), T=40)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="imitator", num_envs=8), SimConfig())
    algo = compose_config(["algo=ppo_cpu"]).algo
    torch.manual_seed(0)
    policy = build_imitator_policy(env, algo.network)
    with torch.no_grad():
        batch = env.rollout(32, policy.actor, break_when_any_done=False)
    nets = (policy.actor_net, policy.critic_net, policy.value_norm)  # the normalisers too: prepare/update move them
    starts = [{k: v.clone() for k, v in net.state_dict().items()} for net in nets]
    start = starts[0]
    steps = {}
    for dtype in (torch.float32, torch.bfloat16):
        for net, state in zip(nets, starts, strict=True):
            net.load_state_dict(state)
        ppo = build_ppo(policy, algo)
        ppo.update_dtype = dtype
        b = batch.clone()
        ppo.prepare(b)
        torch.manual_seed(1)  # the same minibatch order
        stats = ppo.update(b)
        assert all(torch.isfinite(torch.tensor(v)) for v in stats.values())
        assert ppo.skipped_steps == 0
        steps[dtype] = torch.cat(
            [(v - start[k]).flatten() for k, v in policy.actor_net.state_dict().items() if v.is_floating_point()]
        )
    s32, s16 = steps[torch.float32], steps[torch.bfloat16]
    assert s32.norm() > 0 and s16.norm() > 0
    assert 0.8 < float(s16.norm() / s32.norm()) < 1.25
    assert torch.nn.functional.cosine_similarity(s32, s16, dim=0) > 0.9
