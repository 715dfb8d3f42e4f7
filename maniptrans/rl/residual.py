"""The residual policy: a base action plus a learned correction (REFERENCE.md section 3).

The base is what the correction is added to: the frozen imitators (ManipTrans), the retargeted action
(the Retarget+Residual baseline) or nothing (the RL-Only baseline: the residual-stage rewards trained from scratch).
"""

from __future__ import annotations

import torch
from torch import nn

from maniptrans.rl.networks import GaussianPolicyNet, ObsConcat


class FrozenImitator(nn.Module):
    """One hand's imitator, frozen, fed with that hand's slice of the observation groups it reads.

    Args:
        policy: the trained imitator (:func:`~maniptrans.rl.train.load_imitator`: a ``NormalizedInput`` around a
            :class:`GaussianPolicyNet`, or a :class:`ResidualPolicyNet` for an imitator that corrects the
            retargeted action).
        hand: index of this hand in the env's sides.
        num_hands: hands in the env (each group the imitator reads holds ``num_hands`` equal slices).
        group_indices: positions, among the groups the residual policy is called with, of the groups the imitator
            reads, in its own order.
    """

    def __init__(self, policy: nn.Module, hand: int, num_hands: int, group_indices: list[int]):
        super().__init__()
        self.policy, self.hand, self.num_hands = policy, hand, num_hands
        self.group_indices = list(group_indices)
        for p in self.policy.parameters():
            p.requires_grad_(False)
        self.policy.concat.norm.frozen = True

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        """Deterministic action (the imitator's mean) ``(B, 6 + n_joints)``."""
        parts = [groups[i].reshape(groups[i].shape[0], self.num_hands, -1)[:, self.hand] for i in self.group_indices]
        loc, _ = self.policy(*parts)
        return loc

    def train(self, mode: bool = True) -> FrozenImitator:  # stays in eval mode
        super().train(False)
        return self


class ImitatorBase(nn.Module):
    """The frozen imitators' actions ``(B, A)``, hands concatenated (each reads its own groups)."""

    def __init__(self, imitators: list[FrozenImitator]):
        super().__init__()
        self.imitators = nn.ModuleList(imitators)

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        return torch.cat([im(*groups) for im in self.imitators], -1)


class ImitatorsWithGroup(nn.Module):
    """The frozen imitators and one observation group, which a subclass combines on the wrist columns.

    Args:
        imitators: the frozen imitators (:class:`ImitatorBase`).
        index: position of the group among the observation groups.
        wrist_columns: ``(H * 6,)`` the action columns of the hands' wrist commands (:func:`wrist_columns`).
    """

    def __init__(self, imitators: ImitatorBase, index: int, wrist_columns: torch.Tensor):
        super().__init__()
        self.imitators, self.index = imitators, index
        self.register_buffer("wrist_columns", wrist_columns.long().clone(), persistent=False)


class WristFeedbackBase(ImitatorsWithGroup):
    """The frozen imitators' actions plus a wrist feedback group added to every hand's wrist commands: ``(B, A)``.

    The feedback is the ``wrist_feedback`` observation group (``(B, H * 6)``: a proportional pull towards the
    retargeted root pose, :func:`maniptrans.envs.observations.wrist_feedback`); the imitators' joint commands are
    kept. An imitator trained on the hand alone never met the load of a held object; the added pull stiffens the
    wrists against it (a departure from the paper; on the transfer suite it gained nothing: README, "Measured
    departures").

    Args:
        imitators: the frozen imitators (:class:`ImitatorBase`).
        index: position of the feedback group among the observation groups.
        wrist_columns: ``(H * 6,)`` the action columns of the hands' wrist commands, in the group's order.
    """

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        return self.imitators(*groups).index_add(1, self.wrist_columns, groups[self.index])


class RetargetJointsBase(ImitatorsWithGroup):
    """The frozen imitators' wrist commands with the retargeted joint targets: ``(B, A)``.

    The joints come from the ``retarget_action`` observation group (``(B, A)``: the next frame's retargeted angles
    in action units, :func:`maniptrans.envs.observations.retarget_action`), the wrist commands from the imitators.
    An imitator drives a finger the object blocks past its limit, towards human keypoints it cannot reach, and
    keeps it there while the human lets go; the retargeted angles open as the human hand opens (a departure from
    the paper: README, "Measured departures").

    Args:
        imitators: the frozen imitators (:class:`ImitatorBase`).
        index: position of the ``retarget_action`` group among the observation groups.
        wrist_columns: ``(H * 6,)`` the action columns of the hands' wrist commands.
    """

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        wrists = self.imitators(*groups).index_select(1, self.wrist_columns)
        return groups[self.index].index_copy(1, self.wrist_columns, wrists)


def wrist_columns(action_dim: int, num_hands: int) -> torch.Tensor:
    """``(H * 6,)`` the columns of each hand's six wrist commands (actions are ``[wrist (6), joints (n)]`` per
    hand, hands concatenated)."""
    per_hand = action_dim // num_hands
    return (torch.arange(num_hands)[:, None] * per_hand + torch.arange(6)).flatten()


class GroupBase(nn.Module):
    """An observation group used as the base action as it is (e.g. ``retarget_action``, ``(B, A)``)."""

    def __init__(self, index: int):
        super().__init__()
        self.index = index

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        return groups[self.index]


class ZeroBase(nn.Module):
    """No base: zeros ``(B, A)``."""

    def __init__(self, action_dim: int):
        super().__init__()
        self.action_dim = action_dim

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        return groups[0].new_zeros(groups[0].shape[0], self.action_dim)


class ResidualPolicyNet(nn.Module):
    """``(observation groups...) -> (loc, scale)`` with ``loc = base + 2 tanh(residual / 2)``.

    The residual network sees every observation group (normalised) and the base action; its head starts
    near zero (gain ``head_gain``, e.g. 0.01) and its log-std at ``log_std_init`` (-1). The environment clamps the
    joint part of the sum to [-1, 1]; the wrist parts add up.

    With ``bounds`` the base action is first clamped to them (the env's action bounds), which does not change what
    the base alone does: a frozen imitator often asks for joint actions beyond [-1, 1] (a finger fully open or
    closed), and a correction added to such a value is clamped away by the env until it outgrows the excess, so the
    residual cannot explore that joint at all. The paper adds the unclamped base.

    Args:
        base: groups -> ``(B, A)`` base action (:class:`ImitatorBase`, :class:`GroupBase`, :class:`ZeroBase`).
        concat: normaliser over all groups.
        residual: the correction network (obs + base action -> residual loc).
        scale: residual bound (2).
        bounds: ``(low, high)`` ``(A,)`` each, or None (the paper: no clamp).
    """

    def __init__(
        self,
        base: nn.Module,
        concat: ObsConcat,
        residual: GaussianPolicyNet,
        scale: float = 2.0,
        bounds: tuple[torch.Tensor, torch.Tensor] | None = None,
    ):
        super().__init__()
        self.base, self.concat, self.residual, self.scale = base, concat, residual, scale
        self.clamp_base = bounds is not None
        low, high = bounds if bounds is not None else (torch.zeros(0), torch.zeros(0))
        self.register_buffer("low", low.float().clone(), persistent=False)  # from the env, not the checkpoint
        self.register_buffer("high", high.float().clone(), persistent=False)

    def base_action(self, *groups: torch.Tensor) -> torch.Tensor:
        """``(B, A)`` the base action (no gradient), clamped to ``bounds`` when given."""
        with torch.no_grad():
            base = self.base(*groups)
            return torch.maximum(torch.minimum(base, self.high), self.low) if self.clamp_base else base

    def correct(self, base: torch.Tensor, *groups: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(loc, scale)`` ``(B, A)`` each: the correction of a given base action ``(B, A)`` (:meth:`base_action`
        of the same groups)."""
        obs = torch.cat([self.concat(*groups), base], -1)
        res, scale = self.residual(obs)
        return base + self.scale * torch.tanh(res / self.scale), scale

    def forward(self, *groups: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.correct(self.base_action(*groups), *groups)


class BaseActionNet(nn.Module):
    """``groups -> (B, A)``: a residual policy's base action alone (no gradient)."""

    def __init__(self, policy: ResidualPolicyNet):
        super().__init__()
        self.policy = policy

    def forward(self, *groups: torch.Tensor) -> torch.Tensor:
        return self.policy.base_action(*groups)


class CorrectionNet(nn.Module):
    """``(base action, groups) -> (loc, scale)``: a residual policy on a base action computed before.

    The PPO loss reads the base action its batch collected instead of running the frozen imitators again on every
    minibatch (5 ms per 1024-frame minibatch of one Inspire imitator on 2 CPU cores, a sixth of the step): the base
    is a fixed function of the observation, so the result is the same.
    """

    def __init__(self, policy: ResidualPolicyNet):
        super().__init__()
        self.policy = policy

    def forward(self, base: torch.Tensor, *groups: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.policy.correct(base, *groups)
