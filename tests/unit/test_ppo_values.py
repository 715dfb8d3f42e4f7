"""PPO's value pass for the advantage estimator: one critic pass over a trajectory batch gives TorchRL's values."""

import torch

from maniptrans.config import EnvConfig, SimConfig, compose_config
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.train import build_imitator_policy, build_ppo
from tests.sequences import fk_sequence


def test_one_critic_pass_gives_the_estimators_values_and_advantages():
    torch.manual_seed(0)
    seq = fk_sequence(("right",), T=40)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="imitator", num_envs=4), SimConfig())
    algo = compose_config(["algo=ppo_cpu"]).algo
    policy = build_imitator_policy(env, algo.network)
    ppo = build_ppo(policy, algo)
    with torch.no_grad():
        policy.value_norm.update(torch.randn(64, 1) * 3 + 1)  # values in reward units differ from the critic's
        batch = env.rollout(48, policy.actor, break_when_any_done=False)  # (4, 48), episodes reset inside
    assert batch.names[-1] == "time"  # as the collectors' batches: prepare() takes the single pass
    done = batch["next", "done"].squeeze(-1)
    assert done[:, :-1].any(), "no episode ended inside the batch: the test would not cover the resets"

    rows = []
    forward = policy.critic_net.forward
    policy.critic_net.forward = lambda *x: rows.append(x[0].shape[:-1].numel()) or forward(*x)
    ours, theirs = batch.clone(), batch.clone()
    with torch.no_grad():
        ppo._set_values(ours)
        ppo.advantage_of_values(ours)
        ppo.advantage(theirs)  # TorchRL's GAE with the value network: the roots and every next observation
    # the roots, then the next observations where an episode ended inside the batch and at its last step
    assert rows[:2] == [batch.numel(), int(done[:, :-1].sum()) + 4]
    for key in ["state_value", ("next", "state_value"), "advantage", "value_target"]:
        torch.testing.assert_close(ours[key], theirs[key], atol=1e-5, rtol=1e-5)
    rows.clear()
    ppo.prepare(batch.clone())  # what training calls on each collected batch: the single pass
    assert rows == [batch.numel(), int(done[:, :-1].sum()) + 4]
