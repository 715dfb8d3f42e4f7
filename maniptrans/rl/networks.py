"""Actor and critic networks (REFERENCE.md section 7) as TorchRL modules.

Network: encoder MLP (3 x 512, SiLU) -> 256, then a trunk [256, 512, 128, 64] (ELU); the actor has a
state-independent log-std. Sizes are config (``algo.network``); ``algo=ppo_cpu`` uses a small network.
Observations are the concatenation of the env's ``("observation", group)`` entries, normalised by a shared
running normaliser.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.modules import IndependentNormal, ProbabilisticActor

from maniptrans.rl.normalization import RunningNorm
from maniptrans.rl.precision import full_precision


def mlp(sizes: Sequence[int], activation: type[nn.Module], last_activation: bool = True) -> nn.Sequential:
    """Linear layers between consecutive ``sizes`` with ``activation`` after each (optionally not the last)."""
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:], strict=True)):
        layers.append(nn.Linear(a, b))
        if last_activation or i < len(sizes) - 2:
            layers.append(activation())
    return nn.Sequential(*layers)


class Backbone(nn.Module):
    """Encoder (SiLU) then trunk (ELU): ``(B, obs_dim) -> (B, trunk[-1])``."""

    def __init__(self, obs_dim: int, encoder: Sequence[int], trunk: Sequence[int]):
        super().__init__()
        enc = [obs_dim, *encoder] if encoder else [obs_dim]
        self.encoder = mlp(enc, nn.SiLU) if encoder else nn.Identity()
        self.trunk = mlp([enc[-1], *trunk], nn.ELU)
        self.out_dim = trunk[-1] if trunk else enc[-1]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.trunk(self.encoder(x))


class ObsConcat(nn.Module):
    """Concatenate observation groups ``(B, d_i)`` and normalise them: ``(B, sum d_i)``."""

    def __init__(self, norm: RunningNorm):
        super().__init__()
        self.norm = norm

    def forward(self, *parts: torch.Tensor) -> torch.Tensor:
        return self.norm(torch.cat(parts, -1))


class GaussianPolicyNet(nn.Module):
    """``obs -> (loc, scale)``: backbone, linear head, state-independent log-std (a scalar or one per action)."""

    def __init__(
        self, obs_dim: int, action_dim: int, encoder, trunk, log_std_init: float = 0.0, head_gain: float = 1.0
    ):
        super().__init__()
        self.backbone = Backbone(obs_dim, encoder, trunk)
        self.head = nn.Linear(self.backbone.out_dim, action_dim)
        nn.init.xavier_uniform_(self.head.weight, gain=head_gain)
        nn.init.zeros_(self.head.bias)
        init = torch.as_tensor(log_std_init, dtype=torch.float32)
        self.log_std = nn.Parameter(init.expand(action_dim).clone() if init.dim() == 0 else init.clone())

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        loc = full_precision(self.head, self.backbone(obs))
        return loc, self.log_std.exp().expand_as(loc)


class ValueNet(nn.Module):
    """``obs -> (B, 1)`` normalised state value."""

    def __init__(self, obs_dim: int, encoder, trunk):
        super().__init__()
        self.backbone = Backbone(obs_dim, encoder, trunk)
        self.head = nn.Linear(self.backbone.out_dim, 1)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return full_precision(self.head, self.backbone(obs))


class NormalizedInput(nn.Module):
    """Wrap a network so that it takes the raw observation groups."""

    def __init__(self, concat: ObsConcat, net: nn.Module):
        super().__init__()
        self.concat, self.net = concat, net

    def forward(self, *parts: torch.Tensor):
        return self.net(self.concat(*parts))


def obs_keys(groups: Sequence[str]) -> list[tuple[str, str]]:
    """The env keys of observation groups."""
    return [("observation", g) for g in groups]


#: where a residual actor stores its base action in the tensordicts it acts on (and so in the collected batches)
BASE_ACTION_KEY = "base_action"


def _gaussian_actor(module, action_spec) -> ProbabilisticActor:
    return ProbabilisticActor(
        module,
        in_keys=["loc", "scale"],
        spec=action_spec,
        distribution_class=IndependentNormal,
        return_log_prob=True,
        default_interaction_type="random",
    )


def build_actor(net: nn.Module, groups: Sequence[str], action_spec) -> ProbabilisticActor:
    """A TorchRL Gaussian actor around ``net`` (``parts -> (loc, scale)``), storing ``loc``/``scale``/log-prob."""
    return _gaussian_actor(TensorDictModule(net, in_keys=obs_keys(groups), out_keys=["loc", "scale"]), action_spec)


def build_residual_actors(
    base_net: nn.Module, correction_net: nn.Module, groups: Sequence[str], action_spec
) -> tuple[ProbabilisticActor, ProbabilisticActor]:
    """A residual policy as two TorchRL Gaussian actors that share one correction module.

    Args:
        base_net: ``parts -> (B, A)`` the base action (no gradient).
        correction_net: ``(base action, parts) -> (loc, scale)``.
        groups: the observation groups both read.
        action_spec: the env's action spec.

    Returns:
        ``(actor, loss_actor)``: the actor acts (it writes the base action under :data:`BASE_ACTION_KEY`, then
        ``loc``/``scale``/action/log-prob); the loss actor reads the stored base action of a collected batch and
        recomputes only the correction.
    """
    base = TensorDictModule(base_net, in_keys=obs_keys(groups), out_keys=[BASE_ACTION_KEY])
    correction = TensorDictModule(
        correction_net, in_keys=[BASE_ACTION_KEY, *obs_keys(groups)], out_keys=["loc", "scale"]
    )
    return _gaussian_actor(TensorDictSequential(base, correction), action_spec), _gaussian_actor(
        correction, action_spec
    )


def build_critic(net: nn.Module, groups: Sequence[str]) -> TensorDictModule:
    """A TorchRL value module writing ``state_value`` (normalised units)."""
    return TensorDictModule(net, in_keys=obs_keys(groups), out_keys=["state_value"])
