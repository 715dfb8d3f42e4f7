"""The residual policy: a frozen imitator per hand plus a learned correction (REFERENCE.md section 3)."""

from __future__ import annotations

import torch
from torch import nn

from maniptrans.rl.networks import GaussianPolicyNet, NormalizedInput, ObsConcat


class FrozenImitator(nn.Module):
    """One hand's imitator (normaliser + policy), frozen, fed with that hand's slice of each imitator group.

    Args:
        policy: the trained imitator (``NormalizedInput`` around a :class:`GaussianPolicyNet`).
        hand: index of this hand in the env's sides.
        num_hands: hands in the env (the imitator groups hold ``num_hands`` equal slices).
    """

    def __init__(self, policy: NormalizedInput, hand: int, num_hands: int):
        super().__init__()
        self.policy, self.hand, self.num_hands = policy, hand, num_hands
        for p in self.policy.parameters():
            p.requires_grad_(False)
        self.policy.concat.norm.frozen = True

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        """Deterministic action (the imitator's mean) ``(B, 6 + n_joints)``."""
        parts = [g.reshape(g.shape[0], self.num_hands, -1)[:, self.hand] for g in groups]
        loc, _ = self.policy(*parts)
        return loc

    def train(self, mode: bool = True) -> FrozenImitator:  # stays in eval mode
        super().train(False)
        return self


class ResidualPolicyNet(nn.Module):
    """``(imitator groups..., residual groups...) -> (loc, scale)`` with ``loc = imitator + 2 tanh(residual)``.

    The residual network sees every observation group (normalised) and the imitator's action; its head starts
    near zero (gain ``head_gain``, e.g. 0.01) and its log-std at ``log_std_init`` (-1). The environment clamps the
    joint part of the sum to [-1, 1]; the wrist parts add up.

    Args:
        imitators: one :class:`FrozenImitator` per hand, in the env's side order.
        n_imitator_groups: how many of the input groups are the imitator's (they come first).
        concat: normaliser over all groups.
        residual: the correction network (obs + imitator action -> residual loc).
        scale: residual bound (2).
    """

    def __init__(
        self,
        imitators: list[FrozenImitator],
        n_imitator_groups: int,
        concat: ObsConcat,
        residual: GaussianPolicyNet,
        scale: float = 2.0,
    ):
        super().__init__()
        self.imitators = nn.ModuleList(imitators)
        self.n_imitator_groups, self.concat, self.residual, self.scale = n_imitator_groups, concat, residual, scale

    def imitator_action(self, *groups: torch.Tensor) -> torch.Tensor:
        """``(B, A)`` the frozen imitators' actions, hands concatenated."""
        with torch.no_grad():
            return torch.cat([im(*groups[: self.n_imitator_groups]) for im in self.imitators], -1)

    def forward(self, *groups: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        base = self.imitator_action(*groups)
        obs = torch.cat([self.concat(*groups), base], -1)
        res, scale = self.residual(obs)
        return base + self.scale * torch.tanh(res / self.scale), scale
