"""PPO training loop, shaped like TorchRL's PPO example: collect, estimate advantages, several epochs of
minibatch updates; ClipPPOLoss and GAE come from TorchRL (instantiated from ``conf/algo``).

Additions from REFERENCE.md section 7: running observation and value normalisation, advantage normalisation,
an adaptive-KL learning rate (target 0.008, lr / 1.5 or * 1.5), a linear learning-rate warm-up (residual), a
bounds loss on the action mean, gradient-norm clipping, value bootstrap on truncation (GAE uses ``terminated``),
and an early stop when the mean reward stops rising.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule
from torch import nn

from maniptrans.rl.normalization import RunningNorm
from maniptrans.rl.precision import resolve_collect_precision, resolve_update_precision, update_autocast

log = logging.getLogger(__name__)


def gaussian_kl(loc0: torch.Tensor, scale0: torch.Tensor, loc1: torch.Tensor, scale1: torch.Tensor) -> torch.Tensor:
    """Mean over the batch of KL(old || new) of diagonal Gaussians ``(B, A)`` (summed over the A dimensions)."""
    Normal = torch.distributions.Normal
    old, new = Normal(loc0, scale0, validate_args=False), Normal(loc1, scale1, validate_args=False)
    return torch.distributions.kl_divergence(old, new).sum(-1).mean()


def bounds_loss(loc: torch.Tensor, bound: float = 1.0) -> torch.Tensor:
    """Mean squared excess of the action mean beyond ``[-bound, bound]``."""
    return ((loc - bound).clamp(min=0) ** 2 + (loc + bound).clamp(max=0) ** 2).sum(-1).mean()


#: iterations over which the early stop measures the reward's slope (all must be flat)
SLOPE_WINDOWS = (8, 32, 64)


def reward_slope(history: list[float], window: int) -> float:
    """Least-squares slope of the last ``window`` entries (per iteration)."""
    y = torch.tensor(history[-window:], dtype=torch.float64)
    x = torch.arange(len(y), dtype=torch.float64)
    x = x - x.mean()
    return float((x * (y - y.mean())).sum() / (x * x).sum().clamp_min(1e-12))


class DistributionCapture:
    """The ``(loc, scale)`` the actor's network returned in its last forward while armed (a forward hook).

    The PPO loss runs the actor on each minibatch; the bounds loss and the KL need the same distribution parameters,
    which the hook hands over instead of a second forward of the actor (with a residual, also of the frozen
    imitators) on the same minibatch.
    """

    def __init__(self, actor):
        # the innermost module writing "loc" (the actor itself lists it among its outputs too)
        nets = [m.module for m in actor.modules() if isinstance(m, TensorDictModule) and "loc" in m.out_keys]
        self.armed, self.output = False, None
        self._handle = nets[-1].register_forward_hook(self._keep) if nets else None

    def _keep(self, module, args, output) -> None:
        if self.armed:
            self.output = output

    def __enter__(self) -> DistributionCapture:
        self.armed, self.output = self._handle is not None, None
        return self

    def __exit__(self, *exc) -> None:
        self.armed = False


class DenormalizedValue(nn.Module):
    """Critic in reward units for the advantage estimator: ``denorm(critic(obs))``."""

    def __init__(self, critic: nn.Module, value_norm: RunningNorm):
        super().__init__()
        self.critic, self.value_norm = critic, value_norm

    def forward(self, *obs: torch.Tensor) -> torch.Tensor:
        return self.value_norm.denormalize(self.critic(*obs))


@dataclass
class PPOState:
    """What a checkpoint restores besides the networks."""

    iteration: int = 0
    frames: int = 0
    lr: float = 5e-4
    reward_history: list[float] = field(default_factory=list)


class PPO:
    """One PPO learner.

    Args:
        actor: TorchRL probabilistic actor writing ``loc``, ``scale``, ``action`` and the log-prob.
        critic: value module writing ``state_value`` in normalised units.
        critic_net: the critic's ``nn.Module`` (in_keys as ``critic``), wrapped for the advantage estimator.
        obs_norm: the shared observation normaliser (updated from each batch).
        value_norm: running statistics of the value targets.
        loss_factory: ``callable(actor_network=, critic_network=) -> ClipPPOLoss``.
        advantage_factory: ``callable(value_network=) -> GAE``.
        cfg: an ``AlgoConfig``.
        obs_keys: the observation keys, to update ``obs_norm``.
        params: the parameters to optimise (default: actor and critic, without frozen ones).
        loss_actor: the actor the loss runs on collected batches (default: ``actor``); it shares ``actor``'s
            trainable modules and may read entries ``actor`` stored in the batch (a residual's base action).
    """

    def __init__(
        self,
        actor,
        critic: TensorDictModule,
        critic_net: nn.Module,
        obs_norm: RunningNorm,
        value_norm: RunningNorm,
        loss_factory: Callable,
        advantage_factory: Callable,
        cfg,
        obs_keys,
        params=None,
        loss_actor=None,
    ):
        self.actor, self.critic, self.cfg = actor, critic, cfg
        self.loss_actor = loss_actor if loss_actor is not None else actor
        self.obs_norm, self.value_norm, self.obs_keys = obs_norm, value_norm, list(obs_keys)
        #: the loss actor's inputs: the observations, and what the acting actor stored for it
        self.actor_keys = [*self.obs_keys, *(k for k in self.loss_actor.in_keys if k not in self.obs_keys)]
        self.loss = loss_factory(actor_network=self.loss_actor, critic_network=critic)
        self.value_module = TensorDictModule(
            DenormalizedValue(critic_net, value_norm), in_keys=critic.in_keys, out_keys=["state_value"]
        )
        self.advantage = advantage_factory(value_network=self.value_module)
        #: the same estimator reading the values :meth:`_set_values` wrote (a trajectory batch, time last)
        self.advantage_of_values = advantage_factory(value_network=None)
        params = params if params is not None else [p for p in self.loss.parameters() if p.requires_grad]
        self.params = list({id(p): p for p in params}.values())
        self.state = PPOState(lr=cfg.lr)
        self.skipped_steps = 0
        self.optim = torch.optim.Adam(self.params, lr=self._current_lr(), fused=bool(getattr(cfg, "fused_adam", False)))
        self._dist = DistributionCapture(self.loss_actor)
        self.device = self.params[0].device if self.params else torch.device("cpu")
        #: the dtype of the update's backbone matmuls (``algo.update_precision``)
        self.update_dtype = resolve_update_precision(getattr(cfg, "update_precision", "float32"), self.device)
        #: the dtype of the collector's policy forward (``algo.collect_precision``; auto: :attr:`update_dtype`)
        self.collect_dtype = resolve_collect_precision(getattr(cfg, "collect_precision", "auto"), self.update_dtype)

    def _current_lr(self) -> float:
        c = self.cfg
        if self.state.iteration < c.warmup_epochs:
            a = self.state.iteration / max(c.warmup_epochs, 1)
            return c.warmup_lr_start + (self.state.lr - c.warmup_lr_start) * a
        return self.state.lr

    def _set_lr(self) -> None:
        for g in self.optim.param_groups:
            g["lr"] = self._current_lr()

    @torch.no_grad()
    def warm_up_normalizer(self, env, steps: int) -> None:
        """Initialise the observation statistics from a short rollout of the initial policy (so that the first
        update does not see the normaliser jump from its identity start)."""
        td = env.rollout(steps, self.actor, break_when_any_done=False)
        self.obs_norm.update(torch.cat([td.get(k) for k in self.obs_keys], -1))

    @torch.no_grad()
    def prepare(self, batch: TensorDictBase) -> TensorDictBase:
        """Compute advantages and normalised value targets in place.

        The observation statistics are updated after the update (:meth:`update`), so that the policy is
        optimised with the same input normalisation it collected the batch with.
        """
        if batch.ndim == 2 and batch.names[-1] == "time":  # (envs, time), as the collectors give: _set_values
            self._set_values(batch)
            self.advantage_of_values(batch)
        else:
            self.advantage(batch)
        target = batch.get("value_target")
        self.value_norm.update(target)
        batch.set("value_target", self.value_norm(target))
        batch.set("state_value", self.value_norm(batch.get("state_value")))
        return batch

    def _set_values(self, batch: TensorDictBase) -> None:
        """Write ``state_value`` and ``("next", "state_value")`` ``(N, T, 1)`` (reward units) into a trajectory
        batch ``(N, T)``: the values the estimator would compute from the root and the next observations, with one
        critic pass over the roots and one over the few next observations that are not the following step's root.

        Within an env's row, step ``t + 1``'s root observation is step ``t``'s next one unless the episode ended at
        ``t`` (the env reset): so the next value is the following step's value except where ``("next", "done")``
        and at the last step, where the critic runs on the next observation itself. The same values as the
        estimator's two passes over ``2 N T`` rows (``tests/unit/test_ppo_values.py``), for about half the work.
        """
        keys = self.value_module.in_keys
        N, T = batch.shape
        value = self.value_module(batch.select(*keys).reshape(-1)).get("state_value").reshape(N, T, -1)
        next_value = torch.empty_like(value)
        next_value[:, :-1] = value[:, 1:]
        cut = batch.get(("next", "done")).reshape(N, T).clone()
        cut[:, -1] = True
        next_value[cut] = self.value_module(batch.get("next").select(*keys)[cut]).get("state_value")
        batch.set("state_value", value)
        batch.set(("next", "state_value"), next_value)

    def update(self, batch: TensorDictBase, lagged: bool = False) -> dict[str, float]:
        """Epochs of minibatch updates on a prepared batch ``(N, T)``; returns mean losses and the KL.

        ``lagged``: the batch was collected by the policy of one update ago (``collector=overlap``); see
        :meth:`_decouple`.
        """
        c = self.cfg
        flat = batch.reshape(-1).select(*self._update_keys(batch), strict=False)  # what the loss reads, only
        if lagged:
            self._decouple(flat)
        n = flat.shape[0]
        mb = min(c.minibatch_size, n)
        stats: dict[str, list[float]] = {"loss_objective": [], "loss_critic": [], "loss_bounds": [], "kl": []}
        self._set_lr()
        for _ in range(c.epochs):
            perm = torch.randperm(n)
            for start in range(0, n - mb + 1, mb):
                sub = flat[perm[start : start + mb]]
                old_loc, old_scale = sub.get("loc").clone(), sub.get("scale").clone()
                with self._dist as captured, update_autocast(self.update_dtype, self.device):
                    losses = self.loss(sub)
                    if captured.output is not None:  # the loss's own forward of the actor
                        loc, scale = captured.output
                    else:
                        params = self.loss_actor.get_dist_params(sub.select(*self.actor_keys).clone())
                        loc, scale = params.get("loc"), params.get("scale")
                b = bounds_loss(loc)
                total = losses["loss_objective"] + losses["loss_critic"] + c.bounds_loss_coeff * b
                if "loss_entropy" in losses.keys():
                    total = total + losses["loss_entropy"]
                self.optim.zero_grad(set_to_none=True)
                total.backward()
                grad_norm = torch.nn.utils.clip_grad_norm_(self.params, c.max_grad_norm)
                if not (torch.isfinite(total) and torch.isfinite(grad_norm)):
                    self.skipped_steps += 1  # a non-finite loss or gradient never reaches the weights
                    continue
                self.optim.step()
                with torch.no_grad():
                    kl = float(gaussian_kl(old_loc, old_scale, loc.detach(), scale.detach()))
                stats["loss_objective"].append(float(losses["loss_objective"].detach()))
                stats["loss_critic"].append(float(losses["loss_critic"].detach()))
                stats["loss_bounds"].append(float(b.detach()))
                stats["kl"].append(kl)
            recent = [k for k in stats["kl"][-max(1, n // mb) :] if math.isfinite(k)]
            if recent:
                self._adapt_lr(sum(recent) / len(recent))
        self.state.iteration += 1
        self.obs_norm.update(torch.cat([batch.get(k) for k in self.obs_keys], -1))
        out = {k: sum(v) / max(len(v), 1) for k, v in stats.items()}
        out["lr"] = self._current_lr()
        out["skipped_steps"] = self.skipped_steps
        return out

    @torch.no_grad()
    def _decouple(self, flat: TensorDictBase, max_weight: float = 2.0) -> None:
        """Decoupled PPO (Hilton et al., 2021) for a batch collected by an older (behaviour) policy.

        The clip and the adaptive-KL schedule are taken around the *proximal* policy, the actor as it is before
        this update, rather than around the behaviour policy, whose distance from the actor is last update's
        step and would otherwise be clipped away and read as too large a KL; the advantages are weighted by
        ``pi_prox(a) / pi_behaviour(a)`` (at most ``max_weight``) for the change of sampling distribution.
        """
        tk = self.loss.tensor_keys
        params = self.loss_actor.get_dist_params(flat.select(*self.actor_keys).clone())
        loc, scale = params.get("loc"), params.get("scale")
        logp = torch.distributions.Normal(loc, scale).log_prob(flat.get(tk.action)).sum(-1)
        old = flat.get(tk.sample_log_prob)
        weight = torch.exp(logp - old.reshape(logp.shape)).clamp(max=max_weight)
        adv = flat.get(tk.advantage)
        flat.set(tk.advantage, adv * weight.reshape(adv.shape))
        flat.set(tk.sample_log_prob, logp.reshape(old.shape))
        flat.set("loc", loc)
        flat.set("scale", scale)

    def _update_keys(self, batch: TensorDictBase) -> list:
        """The entries of a batch the minibatch loop reads: the actor's and the critic's inputs, the loss's own
        keys (action, its log-prob, advantage, value target, value) and the collected ``loc``/``scale``. Indexing
        only these, rather than the whole batch with its ``next`` entries, is most of what a minibatch costs in
        TensorDict work."""
        keys = {*self.actor_keys, *self.critic.in_keys, "loc", "scale"}
        tk = self.loss.tensor_keys
        keys |= {tk.action, tk.sample_log_prob, tk.advantage, tk.value_target, tk.value}
        return [k for k in keys if k in batch.keys(include_nested=True)]

    def _adapt_lr(self, kl: float) -> None:
        c = self.cfg
        if self.state.iteration < c.warmup_epochs or not math.isfinite(kl):
            return
        if kl > 2.0 * c.kl_target:
            self.state.lr = max(self.state.lr / c.lr_factor, c.lr_min)
        elif kl < 0.5 * c.kl_target:
            self.state.lr = min(self.state.lr * c.lr_factor, c.lr_max)
        self._set_lr()

    def should_stop(self, mean_reward: float) -> bool:
        """Record the iteration's mean reward; True when its slope over the last 8, 32 and 64 iterations is at most
        ``early_stop_slope`` (needs 64 iterations of history)."""
        h = self.state.reward_history
        h.append(mean_reward)
        if self.cfg.early_stop_slope is None or len(h) < max(SLOPE_WINDOWS):
            return False
        return all(reward_slope(h, w) <= self.cfg.early_stop_slope for w in SLOPE_WINDOWS)


def stop_early(reward_flat: bool, iteration: int, last_improvement: int | None) -> bool:
    """Whether training stops early: the reward has flattened (:meth:`PPO.should_stop`) and no periodic
    evaluation improved on the best one (``evaluation_rank``) within the longest slope window.

    A flat training reward alone is not enough: on the bimanual suite clip ``bimanual_box_5s`` the reward flattens
    at 262k frames while the evaluations still survive more frames, and the run succeeds at 553k.

    Args:
        reward_flat: the reward's slope test says flat.
        iteration: the current iteration.
        last_improvement: the iteration of the last improving evaluation; None without evaluations.
    """
    recent = last_improvement is not None and iteration - last_improvement < max(SLOPE_WINDOWS)
    return reward_flat and not recent


class Timer:
    """Accumulates wall time per phase (simulation, inference, update)."""

    def __init__(self):
        self.totals: dict[str, float] = {}
        self._t = time.perf_counter()

    def lap(self, phase: str) -> None:
        now = time.perf_counter()
        self.totals[phase] = self.totals.get(phase, 0.0) + now - self._t
        self._t = now
