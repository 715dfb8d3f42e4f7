import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, NetworkConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.rl.train import build_residual_policy
from tests.sequences import fk_sequence

NET = OmegaConf.structured(NetworkConfig(encoder=[], trunk=[32]))


def _env(task):
    seq, init = fk_sequence(("right",), T=30, seed=1, with_object=True, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(task=task, num_envs=3, training=False))
    return TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])


def _loc(policy, td):
    return policy.actor_net(*[td["observation", g] for g in policy.groups])[0]


def test_retarget_residual_starts_as_the_retarget_only_baseline():
    """Retarget+Residual: before training its mean action is the Retarget-Only action (zero-mean residual head)."""
    env = _env("residual_retarget")
    policy = build_residual_policy(env, NET, base="retarget")
    td = env.reset()
    expected = RetargetOnlyPolicy(env)(td.clone())["action"]
    assert torch.allclose(_loc(policy, td), expected, atol=0.05)
    assert expected.abs().max() > 0.2  # the baseline's action is not trivially zero


def test_rl_only_has_no_base_action():
    env = _env("residual")
    policy = build_residual_policy(env, NET, base="none")
    assert _loc(policy, env.reset()).abs().max() < 0.05


def test_retarget_base_needs_the_retarget_observation():
    with pytest.raises(ValueError, match="residual_retarget"):
        build_residual_policy(_env("residual"), NET, base="retarget")
    with pytest.raises(ValueError, match="expected one of"):
        build_residual_policy(_env("residual"), NET, base="oracle")


def test_a_clamped_base_lets_the_correction_act_on_joints_the_base_drives_past_their_limits():
    """A base of -1.9 on a joint: unclamped, a +0.5 correction leaves the env's clamped action at -1 (no effect);
    clamped first, the same correction moves it to -0.5. Within the bounds both agree."""
    from maniptrans.rl.residual import ResidualPolicyNet

    env = _env("residual")
    A = env.action_dim
    base_value = torch.full((A,), 0.3)
    base_value[7] = -1.9  # a joint the base drives past its lower limit

    class Constant(torch.nn.Module):
        def forward(self, *groups):
            return base_value.expand(groups[0].shape[0], -1)

    def net(clamp: bool) -> ResidualPolicyNet:
        spec = env.action_spec
        bounds = (spec.space.low[0], spec.space.high[0]) if clamp else None
        policy = build_residual_policy(env, NET, base="none")
        n = policy.actor_net
        return ResidualPolicyNet(Constant(), n.concat, n.residual, bounds=bounds)

    td = env.reset()
    groups = [td["observation", g] for g in build_residual_policy(env, NET, base="none").groups]
    correction = torch.full((A,), 0.5)
    for clamp, expected in ((False, -1.0), (True, -0.5)):
        n = net(clamp)
        applied = (n.base_action(*groups)[0] + correction).clamp(-1, 1)  # what the env does with the joints
        assert applied[7].item() == pytest.approx(expected)
        assert applied[0].item() == pytest.approx(0.8)
    assert not build_residual_policy(env, NET, base="none").actor_net.clamp_base  # the paper's, the default
    on = OmegaConf.merge(NET, {"clamp_base": True})
    assert build_residual_policy(env, on, base="none").actor_net.clamp_base
    old = OmegaConf.create({k: v for k, v in OmegaConf.to_container(NET).items() if k != "clamp_base"})
    assert not build_residual_policy(env, old, base="none").actor_net.clamp_base  # checkpoints from before it
