"""PPO's small pieces: the KL used by the adaptive learning rate, the bounds loss and the early-stop slope."""

import math

import torch

from maniptrans.rl.ppo import bounds_loss, gaussian_kl, reward_slope, stop_early


def test_gaussian_kl_is_the_closed_form_summed_over_dimensions():
    loc0, scale0 = torch.zeros(4, 3), torch.ones(4, 3)
    assert gaussian_kl(loc0, scale0, loc0, scale0).item() == 0.0
    # per dimension: log(s1/s0) + (s0^2 + (m0 - m1)^2) / (2 s1^2) - 1/2 = log 2 + (1 + 1) / 8 - 1/2
    kl = gaussian_kl(loc0, scale0, torch.ones(4, 3), torch.full((4, 3), 2.0)).item()
    assert math.isclose(kl, 3 * (math.log(2) + 2 / 8 - 0.5), rel_tol=1e-6)


def test_bounds_loss_counts_only_the_excess():
    assert bounds_loss(torch.tensor([[0.5, -1.0, 1.0]])).item() == 0.0
    assert math.isclose(bounds_loss(torch.tensor([[1.5, -3.0]])).item(), 0.25 + 4.0)


def test_reward_slope_of_a_line():
    assert math.isclose(reward_slope([0.0, 1.0, 2.0, 3.0, 4.0], 4), 1.0, rel_tol=1e-9)


def test_a_flat_reward_stops_training_only_once_the_evaluations_stop_improving():
    assert stop_early(True, 100, None)  # no periodic evaluations: the reward decides
    assert not stop_early(False, 100, None)
    assert not stop_early(True, 100, 40)  # an evaluation improved 60 iterations ago: go on
    assert stop_early(True, 104, 40)  # 64 iterations without improvement
    assert not stop_early(False, 104, 40)


def _tiny_actor_and_loss():
    from tensordict.nn import TensorDictModule
    from torchrl.modules import IndependentNormal, ProbabilisticActor
    from torchrl.objectives import ClipPPOLoss

    class Net(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.lin = torch.nn.Linear(3, 2)
            self.calls = 0

        def forward(self, x):
            self.calls += 1
            return self.lin(x), torch.full((x.shape[0], 2), 0.5)

    net = Net()
    actor = ProbabilisticActor(
        TensorDictModule(net, ["obs"], ["loc", "scale"]),
        in_keys=["loc", "scale"],
        distribution_class=IndependentNormal,
        return_log_prob=True,
    )
    critic = TensorDictModule(torch.nn.Linear(3, 1), ["obs"], ["state_value"])
    return net, actor, ClipPPOLoss(actor, critic)


def test_the_loss_hands_over_its_distribution_so_the_actor_runs_once_per_minibatch():
    from tensordict import TensorDict

    from maniptrans.rl.ppo import DistributionCapture

    net, actor, loss = _tiny_actor_and_loss()
    capture = DistributionCapture(actor)
    td = TensorDict({"obs": torch.randn(8, 3)}, [8])
    with torch.no_grad():
        actor(td)
    td.update({"advantage": torch.randn(8, 1), "value_target": torch.randn(8, 1), "state_value": torch.randn(8, 1)})
    net.calls = 0
    with capture as captured:
        loss(td)
    assert net.calls == 1 and captured.output is not None
    loc, scale = captured.output
    assert loc.requires_grad  # the loss's own graph: the bounds loss backpropagates through it
    assert torch.allclose(loc, net.lin(td["obs"])) and torch.equal(scale, torch.full((8, 2), 0.5))
    with torch.no_grad():
        actor(td)  # outside the context nothing is kept
    assert not capture.armed and captured.output[0] is loc


def test_a_lagged_batch_is_clipped_around_the_current_policy_and_reweighted():
    from types import SimpleNamespace

    from tensordict import TensorDict

    from maniptrans.rl.ppo import PPO

    net, actor, loss = _tiny_actor_and_loss()
    td = TensorDict({"obs": torch.randn(64, 3)}, [64])
    with torch.no_grad():
        actor(td)  # the behaviour policy collects
    td.set("advantage", torch.ones(64, 1))
    tk = loss.tensor_keys
    learner = SimpleNamespace(loss=loss, actor=actor, loss_actor=actor, obs_keys=["obs"], actor_keys=["obs"])
    same = td.clone()
    PPO._decouple(learner, same)  # no lag: nothing changes
    assert torch.allclose(same[tk.sample_log_prob], td[tk.sample_log_prob], atol=1e-5)
    assert torch.allclose(same["advantage"], td["advantage"], atol=1e-5)
    with torch.no_grad():
        net.lin.weight.add_(0.3)  # one update later
    lagged = td.clone()
    PPO._decouple(learner, lagged)
    current = torch.distributions.Normal(net.lin(td["obs"]), 0.5).log_prob(td["action"]).sum(-1)
    ratio = torch.exp(current - td[tk.sample_log_prob].reshape(current.shape))
    assert torch.allclose(lagged[tk.sample_log_prob].reshape(current.shape), current, atol=1e-5)
    assert torch.allclose(lagged["advantage"].squeeze(-1), ratio.clamp(max=2.0), atol=1e-5)
    assert torch.allclose(lagged["loc"], net.lin(td["obs"]))  # the KL schedule measures from the current policy
