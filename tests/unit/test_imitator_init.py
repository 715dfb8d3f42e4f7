"""stage.init_from: an imitator run starts from the bundled imitator's actor (fine-tuning), or says why it cannot."""

from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import AlgoConfig, EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.train import build_imitator_policy, init_actor_from, load_imitator
from tests.sequences import fk_sequence

BUNDLED = Path(__file__).resolve().parents[2] / "embodiments" / "inspire" / "imitator_right.pt"


def inspire_policy(side: str = "right", trunk=(256, 128)):
    seq = fk_sequence((side,), T=20)
    env = TrackingEnv(load_embodiment("inspire"), [seq], OmegaConf.structured(EnvConfig(num_envs=2)), SimConfig())
    net = OmegaConf.merge(OmegaConf.structured(AlgoConfig().network), {"encoder": [], "trunk": list(trunk)})
    return env, build_imitator_policy(env, net), net


def test_the_actor_starts_as_the_bundled_imitator_and_the_critic_fresh():
    env, policy, net = inspire_policy()
    critic_before = {k: v.clone() for k, v in policy.critic_net.net.state_dict().items()}
    meta = init_actor_from(policy, BUNDLED, "right", "inspire", net)
    assert meta["side"] == "right"
    bundled, _ = load_imitator(BUNDLED)
    groups = [env.reset()["observation", g] for g in policy.groups]
    mine, theirs = policy.actor_net(*groups), bundled(*groups)
    torch.testing.assert_close(mine[0], theirs[0])  # the same action means: its weights and normaliser
    torch.testing.assert_close(mine[1], theirs[1])  # and its log-std
    for k, v in policy.critic_net.net.state_dict().items():
        assert torch.equal(v, critic_before[k]), k


def test_a_checkpoint_of_another_side_or_network_is_refused_with_the_file_and_key():
    _, policy, net = inspire_policy(side="left")
    with pytest.raises(ValueError, match=r"imitator_right\.pt: meta\['side'\]"):
        init_actor_from(policy, BUNDLED, "left", "inspire", net)
    _, policy, net = inspire_policy(trunk=(64, 64))
    with pytest.raises(ValueError, match=r"network\.trunk"):
        init_actor_from(policy, BUNDLED, "right", "inspire", net)
