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
