import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torchrl.objectives import ClipPPOLoss

from maniptrans.rl.networks import NormalizedInput, ObsConcat, ValueNet
from maniptrans.rl.normalization import RunningNorm


def test_running_norm_matches_batch_statistics():
    """Folding batches one at a time gives the mean and (biased) variance of all of them together."""
    g = torch.Generator().manual_seed(0)
    x = torch.randn(3000, 4, generator=g) * torch.tensor([1.0, 2.0, 0.5, 10.0]) + torch.tensor([0.0, 1.0, -3.0, 5.0])
    norm = RunningNorm(4)
    for part in x.split(700):
        norm.update(part)
    torch.testing.assert_close(norm.mean, x.mean(0), rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(norm.var, x.var(0, unbiased=False), rtol=1e-3, atol=1e-4)


def test_updates_reach_a_torchrl_loss_holding_the_buffers():
    """A TorchRL loss keeps the networks' buffers by reference; the statistics must change in place, or the loss
    normalises with stale statistics (the critic then fits the wrong inputs and diverges)."""
    norm = RunningNorm(3)
    critic_net = NormalizedInput(ObsConcat(norm), ValueNet(3, [], [8]))
    critic = TensorDictModule(critic_net, in_keys=["obs"], out_keys=["state_value"])
    actor = TensorDictModule(torch.nn.Linear(3, 1), in_keys=["obs"], out_keys=["loc"])  # not used here
    loss = ClipPPOLoss(actor_network=_gaussian(actor), critic_network=critic)
    norm.update(torch.randn(500, 3) * 7.0 + 2.0)
    td = TensorDict({"obs": torch.randn(16, 3) * 7.0 + 2.0}, batch_size=[16])
    with loss.critic_network_params.to_module(loss.critic_network):
        in_loss = loss.critic_network(td.clone())["state_value"]
    torch.testing.assert_close(in_loss, critic(td.clone())["state_value"])


def _gaussian(module):
    from torchrl.modules import NormalParamExtractor, ProbabilisticActor, TanhNormal

    net = TensorDictModule(
        torch.nn.Sequential(torch.nn.Linear(3, 2), NormalParamExtractor()), in_keys=["obs"], out_keys=["loc", "scale"]
    )
    return ProbabilisticActor(net, in_keys=["loc", "scale"], distribution_class=TanhNormal, return_log_prob=True)
