"""Assemble policy, PPO and collector from config and run the training loop (both ManipTrans stages).

The loop is explicit: the collector fills ``num_envs x horizon`` frames, :class:`~maniptrans.rl.ppo.PPO`
prepares advantages and updates; every iteration logs every reward term, reached-end rate, tracking errors
(E_j, E_ft), curriculum values and frames/s split into simulation, policy inference and update to TensorBoard,
and shows a progress bar; checkpoints are written atomically and ``resume`` continues from the latest.
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import hydra
import torch
from omegaconf import OmegaConf
from tensordict.nn import TensorDictModule
from torch import nn
from torch.utils.tensorboard import SummaryWriter
from tqdm import tqdm

from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.checkpoint import BEST_CHECKPOINT, load_checkpoint, readable_checkpoint, save_checkpoint
from maniptrans.rl.networks import (
    GaussianPolicyNet,
    NormalizedInput,
    ObsConcat,
    ValueNet,
    build_actor,
    build_critic,
    build_residual_actors,
    obs_keys,
)
from maniptrans.rl.normalization import RunningNorm
from maniptrans.rl.overlap import OverlappedCollector
from maniptrans.rl.ppo import PPO, Timer, stop_early
from maniptrans.rl.precision import update_autocast
from maniptrans.rl.residual import (
    BaseActionNet,
    CorrectionNet,
    FrozenImitator,
    GroupBase,
    ImitatorBase,
    ResidualPolicyNet,
    RetargetJointsBase,
    WristFeedbackBase,
    ZeroBase,
    wrist_columns,
)

log = logging.getLogger(__name__)
IMITATOR_GROUPS = ("proprio", "privileged", "target")


@dataclass
class Policy:
    """The trainable pieces of one stage."""

    actor: Any
    critic: TensorDictModule
    actor_net: nn.Module
    critic_net: nn.Module
    obs_norm: RunningNorm
    value_norm: RunningNorm
    groups: list[str]
    dims: dict[str, int]
    # the actor PPO's loss runs on collected batches (None: ``actor``); a residual's reads the base action stored
    # in the batch rather than running the frozen base again on every minibatch
    loss_actor: Any = None


def group_dims(env: TrackingEnv) -> dict[str, int]:
    """``{group: width}`` of the env's observation groups."""
    spec = env.observation_spec["observation"]
    return {k: spec[k].shape[-1] for k in spec.keys()}


def initial_log_std(env: TrackingEnv, net_cfg, default: float) -> torch.Tensor:
    """``(A,)`` initial log-std: ``default``, with the wrist commands at ``wrist_log_std_init`` when set."""
    log_std = torch.full((env.action_dim,), float(default))
    if net_cfg.get("wrist_log_std_init") is not None:
        per_hand = 6 + env.n_joints
        for h in range(len(env.sides)):
            log_std[h * per_hand : h * per_hand + 6] = float(net_cfg.wrist_log_std_init)
    return log_std


def _with_critic(env: TrackingEnv, net_cfg, actor_net: nn.Module, obs_norm: RunningNorm, width: int, groups, dims):
    """The :class:`Policy` of ``actor_net`` plus a critic over the same normalised observation groups."""
    critic_net = NormalizedInput(ObsConcat(obs_norm), ValueNet(width, net_cfg.encoder, net_cfg.trunk))
    return Policy(
        build_actor(actor_net, groups, env.action_spec),
        build_critic(critic_net, groups),
        actor_net,
        critic_net,
        obs_norm,
        RunningNorm(1),
        groups,
        dims,
    )


#: imitator base -> (the task file whose observation groups the base reads, the group); ``none`` reads nothing
IMITATOR_BASE_OBSERVATIONS = {"retarget": ("imitator_retarget", "retarget_action")}


def build_imitator_policy(env: TrackingEnv, net_cfg, base: str = "none") -> Policy:
    """Gaussian actor and critic over the imitator's observation groups.

    Args:
        env: the imitator-task env (with ``retarget_action`` for ``base="retarget"``: task ``imitator_retarget``).
        net_cfg: network sizes and the initial log-std.
        base: ``"none"`` (the paper: the actor's mean is the action) or ``"retarget"`` (the actor's mean is
            ``retarget_action + 2 tanh(net / 2)``: the imitator starts as Retarget-Only, :class:`ResidualPolicyNet`
            on a :class:`GroupBase`; its critic and normaliser also see the retargeted action).
    """
    dims = group_dims(env)
    groups = [g for g in IMITATOR_GROUPS if g in dims]
    if base == "retarget":
        task, group = IMITATOR_BASE_OBSERVATIONS[base]
        if group not in dims:
            raise ValueError(
                f"imitator base 'retarget' needs the env's '{group}' observation (env.task={task}); "
                f"task '{env.task.name}' has {sorted(dims)}"
            )
        groups.append(group)
    elif base != "none":
        raise ValueError(f"imitator base '{base}': expected one of ['none', 'retarget']")
    width = sum(dims[g] for g in groups)
    obs_norm = RunningNorm(width)
    log_std = initial_log_std(env, net_cfg, net_cfg.log_std_init)
    if base == "none":
        actor_net = NormalizedInput(
            ObsConcat(obs_norm),
            # a small head: the first actions are near zero (no wrist force, mid-range joint targets)
            GaussianPolicyNet(width, env.action_dim, net_cfg.encoder, net_cfg.trunk, log_std, head_gain=0.01),
        )
        return _with_critic(env, net_cfg, actor_net, obs_norm, width, groups, dims)
    correction = GaussianPolicyNet(
        width + env.action_dim, env.action_dim, net_cfg.encoder, net_cfg.trunk, log_std, head_gain=0.01
    )
    actor_net = ResidualPolicyNet(GroupBase(groups.index("retarget_action")), ObsConcat(obs_norm), correction)
    policy = _with_critic(env, net_cfg, actor_net, obs_norm, width, groups, dims)
    policy.actor, policy.loss_actor = build_residual_actors(
        BaseActionNet(actor_net), CorrectionNet(actor_net), groups, env.action_spec
    )
    return policy


def _actor_head(actor_net: nn.Module) -> nn.Linear:
    """The output layer of an imitator's actor network (either kind of :func:`build_imitator_policy`)."""
    return (actor_net.residual if isinstance(actor_net, ResidualPolicyNet) else actor_net.net).head


def init_actor_from(policy: Policy, path: str | Path, side: str, embodiment: str, net_cfg) -> dict:
    """Load the actor of the imitator checkpoint ``path`` into ``policy`` (a fine-tuning start; the critic is left
    as it is). Returns the checkpoint's meta.

    Raises:
        ValueError: ``path`` holds no imitator of this hand and side, or one with other observation groups, widths,
            action size or network layers; the message names the file and what differs.
    """
    ck = load_checkpoint(path)
    meta = ck["meta"]
    base = "retarget" if isinstance(policy.actor_net, ResidualPolicyNet) else "none"
    expected = {"task": "imitator", "embodiment": embodiment, "side": side, "base": base, "groups": policy.groups}
    expected.update(dims={g: policy.dims[g] for g in policy.groups})
    expected["action_dim"] = _actor_head(policy.actor_net).out_features
    for key, want in expected.items():
        have = meta.get(key, "none") if key == "base" else meta.get(key)
        if have != want:
            raise ValueError(f"{path}: meta['{key}'] is {have!r}; stage.init_from needs {want!r} here")
    for key in ("encoder", "trunk"):
        have, want = list(meta["network"].get(key) or []), list(net_cfg.get(key) or [])
        if have != want:
            raise ValueError(f"{path}: network.{key} {have}, algo.network.{key} {want}: set algo.network to match")
    policy.actor_net.load_state_dict(ck["actor_net"])
    return meta


def load_imitator(path: str | Path) -> tuple[nn.Module, dict]:
    """Rebuild a trained imitator policy network from its checkpoint: ``(groups...) -> (loc, scale)`` over
    ``meta["groups"]`` (a ``NormalizedInput``, or a :class:`ResidualPolicyNet` on the retargeted action for an
    imitator trained with ``stage.base=retarget``, ``meta["base"]``)."""
    ck = load_checkpoint(path)
    meta = ck["meta"]
    if meta.get("task") != "imitator":
        raise ValueError(f"{path}: holds a '{meta.get('task')}' policy, expected an imitator")
    net = meta["network"]
    width = sum(meta["dims"][g] for g in meta["groups"])
    A = meta["action_dim"]
    base = meta.get("base", "none")
    if base == "none":
        policy = NormalizedInput(
            ObsConcat(RunningNorm(width)), GaussianPolicyNet(width, A, net["encoder"], net["trunk"])
        )
    elif base == "retarget":
        group = IMITATOR_BASE_OBSERVATIONS[base][1]
        if group not in meta["groups"]:
            raise ValueError(f"{path}: meta['base'] is 'retarget' but meta['groups'] {meta['groups']} lacks '{group}'")
        policy = ResidualPolicyNet(
            GroupBase(meta["groups"].index(group)),
            ObsConcat(RunningNorm(width)),
            GaussianPolicyNet(width + A, A, net["encoder"], net["trunk"]),
        )
    else:
        raise ValueError(f"{path}: meta['base'] is {base!r}; expected 'none' or 'retarget'")
    policy.load_state_dict(ck["actor_net"])
    return policy, meta


def imitator_groups(path: str | Path) -> list[str]:
    """The observation groups the imitator checkpoint ``path`` reads (``meta["groups"]``), without building it."""
    return list(load_checkpoint(path)["meta"]["groups"])


#: base -> method name
RESIDUAL_BASES = {
    "imitator": "maniptrans",
    "imitator_wrist_pd": "maniptrans_wrist_pd",
    "imitator_wrist": "maniptrans_retarget_joints",
    "retarget": "retarget_residual",
    "none": "rl_only",
}
#: bases built on the frozen imitators (they need stage.imitator_ckpt)
IMITATOR_BASES = ("imitator", "imitator_wrist_pd", "imitator_wrist")
#: base -> (the task file whose observation groups the base reads, the group): the env's task gets them
#: (:func:`maniptrans.envs.tasks.with_base_observations`)
BASE_OBSERVATIONS = {
    "retarget": ("residual_retarget", "retarget_action"),
    "imitator_wrist_pd": ("residual_wrist_pd", "wrist_feedback"),
    "imitator_wrist": ("residual_retarget", "retarget_action"),
}


def residual_task(task, base: str, imitator_paths: dict[str, str | None], sides: list[str]):
    """The residual stage's env task: ``task`` with the observation groups its base reads
    (:data:`BASE_OBSERVATIONS`) and those its imitators read beyond the imitator task's (an imitator trained with
    ``stage.base=retarget`` reads ``retarget_action``); ``task`` itself where none is missing."""
    from maniptrans.envs.tasks import with_base_observations

    needed = [BASE_OBSERVATIONS[base][0]] if base in BASE_OBSERVATIONS else []
    if base in IMITATOR_BASES:
        for side in sides:
            path = imitator_paths.get(side)
            if path and Path(path).exists() and IMITATOR_BASE_OBSERVATIONS["retarget"][1] in imitator_groups(path):
                needed.append("residual_retarget")  # the residual task with the retargeted action
    for extra in dict.fromkeys(needed):
        task = with_base_observations(task, extra)
    return task


def _frozen_imitators(
    env: TrackingEnv, imitator_paths: dict[str, str], dims: dict[str, int], groups: list[str]
) -> list[FrozenImitator]:
    """One frozen imitator per env side, checked against the env (embodiment, observation groups and widths);
    ``groups`` is the order of the groups the residual policy is called with."""
    H = len(env.sides)
    imitators = []
    for h, side in enumerate(env.sides):
        if not imitator_paths.get(side):
            raise ValueError(
                f"the residual stage needs an imitator for the {side} hand: set stage.imitator_ckpt.{side}=<checkpoint>"
            )
        policy, meta = load_imitator(imitator_paths[side])
        if meta["embodiment"] != env.embodiment.name:
            raise ValueError(
                f"{imitator_paths[side]}: imitator of '{meta['embodiment']}', env is '{env.embodiment.name}'"
            )
        for g in meta["groups"]:
            if g not in dims:
                raise ValueError(
                    f"{imitator_paths[side]}: the imitator reads observation group '{g}', which task "
                    f"'{env.task.name}' lacks (it has {sorted(dims)}); an imitator with meta['base'] 'retarget' needs "
                    "the retarget_action group (the residual stage adds it when it loads such imitators)"
                )
            if meta["dims"][g] * H != dims[g]:
                raise ValueError(
                    f"{imitator_paths[side]}: observation group '{g}' has width {meta['dims'][g]}, "
                    f"the env's is {dims[g] // H} per hand"
                )
        imitators.append(FrozenImitator(policy, h, H, [groups.index(g) for g in meta["groups"]]))
    return imitators


def build_residual_policy(
    env: TrackingEnv, net_cfg, imitator_paths: dict[str, str] | None = None, base: str = "imitator"
) -> Policy:
    """A residual actor on top of a base action, and a critic.

    Args:
        env: the residual-task env, with the observation group its base reads (:data:`BASE_OBSERVATIONS`).
        net_cfg: network sizes.
        imitator_paths: imitator checkpoint per side (the bases of :data:`IMITATOR_BASES` only).
        base: ``"imitator"`` (ManipTrans: frozen imitators, one per side), ``"imitator_wrist_pd"`` (the imitators
            plus the env's ``wrist_feedback`` observation: :class:`WristFeedbackBase`), ``"imitator_wrist"`` (the
            imitators' wrist commands and the env's ``retarget_action`` joints: :class:`RetargetJointsBase`),
            ``"retarget"``
            (Retarget+Residual: the env's ``retarget_action`` observation) or ``"none"`` (RL-Only: the correction
            alone).
    """
    if base not in RESIDUAL_BASES:
        raise ValueError(f"residual base '{base}': expected one of {sorted(RESIDUAL_BASES)}")
    dims = group_dims(env)
    groups = [g for g in IMITATOR_GROUPS if g in dims] + [g for g in dims if g not in IMITATOR_GROUPS]
    if base in BASE_OBSERVATIONS and (need := BASE_OBSERVATIONS[base])[1] not in dims:
        raise ValueError(
            f"base '{base}' needs the env's '{need[1]}' observation (env.task={need[0]}); "
            f"task '{env.task.name}' has {sorted(dims)}"
        )
    if base in IMITATOR_BASES:
        base_net = ImitatorBase(_frozen_imitators(env, imitator_paths or {}, dims, groups))
        if base == "imitator_wrist_pd":
            cols = wrist_columns(env.action_dim, len(env.sides))
            base_net = WristFeedbackBase(base_net, groups.index("wrist_feedback"), cols)
        elif base == "imitator_wrist":
            cols = wrist_columns(env.action_dim, len(env.sides))
            base_net = RetargetJointsBase(base_net, groups.index("retarget_action"), cols)
    elif base == "retarget":
        base_net = GroupBase(groups.index("retarget_action"))
    else:
        base_net = ZeroBase(env.action_dim)
    width = sum(dims[g] for g in groups)
    obs_norm = RunningNorm(width)
    residual = GaussianPolicyNet(
        width + env.action_dim,
        env.action_dim,
        net_cfg.encoder,
        net_cfg.trunk,
        log_std_init=initial_log_std(env, net_cfg, net_cfg.get("residual_log_std_init", -1.0)),
        head_gain=0.01,
    )
    clamp = net_cfg.get("clamp_base", False) if hasattr(net_cfg, "get") else getattr(net_cfg, "clamp_base", False)
    spec = env.action_spec
    bounds = (spec.space.low[0], spec.space.high[0]) if clamp else None
    actor_net = ResidualPolicyNet(base_net, ObsConcat(obs_norm), residual, bounds=bounds)
    policy = _with_critic(env, net_cfg, actor_net, obs_norm, width, groups, dims)
    policy.actor, policy.loss_actor = build_residual_actors(
        BaseActionNet(actor_net), CorrectionNet(actor_net), groups, env.action_spec
    )
    return policy


class TimedPolicy(nn.Module):
    """Wrap the collector's policy to time inference, its matmuls in ``dtype`` (``algo.collect_precision``)."""

    def __init__(self, actor, timer: dict, dtype: torch.dtype = torch.float32, device: str = "cpu"):
        super().__init__()
        self.actor, self.timer = actor, timer
        self.dtype, self.device = dtype, device

    def forward(self, td):
        t = time.perf_counter()
        with torch.no_grad(), update_autocast(self.dtype, self.device):
            out = self.actor(td)
        self.timer["inference"] = self.timer.get("inference", 0.0) + time.perf_counter() - t
        return out


class CollectionThreads:
    """Torch's intra-op threads while the collector runs, and all of them again for the update.

    The env's and the policy's tensors during collection are small (a few hundred rows), so a second torch thread
    buys nothing there, while its OpenMP workers compete for the cores with the physics thread pool; the update's
    1024-row minibatches do use them.

    Args:
        collect_threads: torch threads while collecting (None: leave torch's setting alone).
        enabled: False with ``collector.overlap`` (the collector runs beside the update; the setting is global).
    """

    def __init__(self, collect_threads: int | None, enabled: bool = True):
        self.update_threads = torch.get_num_threads()
        self.collect_threads = collect_threads if enabled and collect_threads else None

    @contextlib.contextmanager
    def collecting(self):
        """Torch on the collection's threads inside the block, on the update's after it, however it ends."""
        if self.collect_threads is None:
            yield
            return
        torch.set_num_threads(self.collect_threads)
        try:
            yield
        finally:
            torch.set_num_threads(self.update_threads)

    def batches(self, collector):
        """The collector's batches, each collected on the collection's threads and handed over on the update's."""
        iterator = iter(collector)
        while True:
            with self.collecting():
                batch = next(iterator, None)
            if batch is None:
                return
            yield batch


class DivergenceError(RuntimeError):
    """Too many simulation steps diverged for the run's results to mean anything."""


def _check_divergence(diverged: int, frames: int, batch: int, stage_cfg) -> None:
    limit = stage_cfg.get("max_diverged_share", None)
    if limit is None or frames < 5 * batch:
        return
    share = diverged / max(frames, 1)
    if share > limit:
        raise DivergenceError(
            f"{diverged} of {frames} env steps diverged ({share:.1%} > stage.max_diverged_share={limit}): the "
            "physics is broken, not the policy; check the input for NaN or huge values, sim.timestep and the "
            "hand model (MuJoCo's own warnings are in the run log)"
        )


def evaluate(env_factory, actor) -> dict[str, float]:
    """Deterministic rollouts from the first frame of the sequences (a ``training=False`` env: one rollout per env),
    scored by :func:`maniptrans.eval.metrics.score`, the code of Table 1.

    Returns:
        ``success_rate``: Table 1's success (completed, and the paper's thresholds on E_r/E_t/E_j/E_ft);
        ``completed_rate``: not terminated (:func:`~maniptrans.eval.rollout.record_rollouts`: a termination after
        the frame ``success_margin`` before the last does not count); ``reached_end_rate``: reached that frame
        without a termination (the training episodes' ``reached_end``; now the same as ``completed_rate``);
        ``frames_survived``: mean recorded frames; ``E_j_cm``, ``E_ft_cm`` and with objects ``E_t_cm``,
        ``E_r_deg`` (with articulated objects ``E_a``, deg or cm): means over the rollouts of their per-rollout
        means; ``episodes``.
    """
    return evaluate_with_failures(env_factory, actor)[0]


def evaluate_with_failures(env_factory, actor) -> tuple[dict[str, float], dict[str, int]]:
    """:func:`evaluate`, plus ``{sequence name: the frame its rollout terminated at}`` (-1: it completed), for
    :meth:`maniptrans.envs.start_frames.StartFrames.set_failures`."""
    from maniptrans.eval.metrics import score
    from maniptrans.eval.rollout import record_rollouts

    env = env_factory()
    rollouts = record_rollouts(env, actor, "policy")
    metrics = [score(r) for r in rollouts]
    margin = env.cfg.success_margin
    failures = {r.sequence: m.frames - 1 if m.terminated else -1 for r, m in zip(rollouts, metrics, strict=True)}

    def mean(values) -> float:
        values = [float(v) for v in values]
        return sum(values) / len(values)

    out = {
        "success_rate": mean(m.success for m in metrics),
        "completed_rate": mean(not m.terminated for m in metrics),
        # a terminated record's last frame is the failing one: frames - 1 reference frames reached
        "reached_end_rate": mean(not m.terminated or m.frames - 1 >= m.seq_len - 1 - margin for m in metrics),
        "episodes": len(metrics),
        "frames_survived": mean(m.frames for m in metrics),
        "E_j_cm": mean(m.E_j for m in metrics),
        "E_ft_cm": mean(m.E_ft for m in metrics),
    }
    if env.num_objects:
        out["E_t_cm"] = mean(m.E_t for m in metrics)
        out["E_r_deg"] = mean(m.E_r for m in metrics)
    if getattr(env, "num_articulated", 0):
        out["E_a"] = mean(m.E_a for m in metrics)  # deg for a hinge, cm for a slide
    return out, failures


def _bound_starts(env, failures: dict[str, int]) -> None:
    """Give a training env with a start frontier (``stage.env.start_frontier``) the evaluation's failure frames of its
    own sequences; a sequence the evaluation did not play (an imitator's held-out set) keeps uniform starts. Only a
    training env in this process: a multi-process collector's copies keep uniform starts."""
    starts = getattr(env, "starts", None)
    if starts is not None and starts.bounded:
        names = [s.name for s in env.sequences]
        starts.set_failures(torch.tensor([failures.get(n, -1) for n in names], dtype=torch.long))


def evaluation_rank(ev: dict[str, float]) -> tuple[float, float, float, float]:
    """Order of evaluations, higher is better: Table 1 successes, completed rollouts, frames survived, then the
    lowest object position error (the fingertip error without objects)."""
    return ev["success_rate"], ev["completed_rate"], ev["frames_survived"], -ev.get("E_t_cm", ev["E_ft_cm"])


@dataclass
class TrainingRun:
    """What one training run needs.

    Attributes:
        env: the training env.
        policy: from :func:`build_imitator_policy` or :func:`build_residual_policy`.
        algo: ``AlgoConfig``.
        collector: ``CollectorConfig``.
        logger: ``LoggerConfig``.
        stage: the stage config (``TrainStageConfig``: total_frames, checkpointing, resume, evaluations).
        run_dir: where TensorBoard logs and checkpoints go.
        meta: stored in checkpoints (embodiment, side, task, ...).
        resolved_cfg: the run's resolved config, stored in checkpoints.
        eval_env_factory: ``callable() -> env`` for the deterministic evaluations (None skips them): of the initial
            policy (``stage.eval_initial``), every ``stage.eval_every`` iterations (TensorBoard ``eval/*``; the first
            where every rollout succeeds by Table 1 is ``result["first_success"]``, and ``stage.stop_on_success``
            ends training there; ``stage.keep_best`` keeps the best) and of the final policy.
    """

    env: TrackingEnv
    policy: Policy
    algo: Any
    collector: Any
    logger: Any
    stage: Any
    run_dir: Path
    meta: dict
    resolved_cfg: dict = field(default_factory=dict)
    eval_env_factory: Callable[[], TrackingEnv] | None = None


def build_ppo(policy: Policy, algo_cfg) -> PPO:
    """The PPO learner of ``policy`` with ``algo_cfg``'s TorchRL loss and advantage estimator (Hydra nodes)."""
    return PPO(
        policy.actor,
        policy.critic,
        policy.critic_net,
        policy.obs_norm,
        policy.value_norm,
        hydra.utils.instantiate(algo_cfg.loss),
        hydra.utils.instantiate(algo_cfg.advantage),
        algo_cfg,
        obs_keys(policy.groups),
        loss_actor=policy.loss_actor,
    )


def train(run: TrainingRun) -> dict[str, Any]:
    """Train with PPO until ``run.stage.total_frames`` or the early stop; returns a summary (``result.json``)."""
    env, policy, algo_cfg, collector_cfg, logger_cfg = run.env, run.policy, run.algo, run.collector, run.logger
    stage_cfg, run_dir, meta, resolved_cfg, eval_env_factory = (
        run.stage,
        Path(run.run_dir),
        run.meta,
        run.resolved_cfg,
        run.eval_env_factory,
    )
    ckpt_dir = Path(stage_cfg.checkpoint_dir)
    ckpt_dir = ckpt_dir if ckpt_dir.is_absolute() else run_dir / ckpt_dir
    ppo = build_ppo(policy, algo_cfg)
    if stage_cfg.resume and (found := readable_checkpoint(ckpt_dir)) is not None:
        latest, ck = found
        policy.actor_net.load_state_dict(ck["actor_net"])
        policy.critic_net.load_state_dict(ck["critic_net"])
        policy.value_norm.load_state_dict(ck["value_norm"])
        ppo.optim.load_state_dict(ck["optim"])
        ppo.state.__dict__.update(ck["ppo_state"])
        env.curriculum.frames = ck.get("curriculum_frames", 0)
        if "rng" in ck:  # action sampling and the env's resets continue their random streams
            torch.set_rng_state(ck["rng"]["torch"])
            env.generator.set_state(ck["rng"]["env"])
        log.info("resumed from %s (iteration %d, %d frames)", latest, ppo.state.iteration, ppo.state.frames)
    if eval_env_factory is not None:  # one evaluation env, reused (building one costs more than its rollout)
        eval_env = eval_env_factory()
        eval_env_factory = lambda: eval_env  # noqa: E731
    eval_every = stage_cfg.get("eval_every")
    starts = getattr(env, "starts", None)
    bound_starts = bool(starts is not None and starts.bounded and eval_every and eval_env_factory is not None)
    if starts is not None and starts.bounded and not bound_starts:
        log.info(
            "stage.env.start_frontier follows the periodic evaluations; without stage.eval_every the training "
            "starts stay uniform over the clip"
        )
    if bound_starts and (collector_cfg.get("collector") or {}).get("backend") == "process":
        log.warning(
            "stage.env.start_frontier: the envs of a multi-process collector start uniformly (they run in "
            "other processes, which the evaluations do not reach)"
        )
    best = None  # (checkpoint, evaluation, iteration, frames) of the best periodic evaluation
    best_rank, improved_at = None, None  # the best periodic evaluation's rank and its iteration (early stop)
    first_success = None
    initial_eval = None
    overlap = bool(collector_cfg.get("overlap", False))
    threads = CollectionThreads(collector_cfg.get("torch_threads"), enabled=not overlap)
    if ppo.state.frames == 0:
        if eval_env_factory is not None and stage_cfg.get("eval_initial", True):
            initial_eval, failures = evaluate_with_failures(eval_env_factory, policy.actor)
            if bound_starts:
                _bound_starts(env, failures)
        with threads.collecting():
            ppo.warm_up_normalizer(env, algo_cfg.horizon)
        env.curriculum.frames = 0
    frames_per_batch = env.cfg.num_envs * algo_cfg.horizon
    # whole batches up to the budget; a finished run gets none (a resumed one is not extended by a stray batch)
    remaining = max(stage_cfg.total_frames - ppo.state.frames, 0)
    remaining = -(-remaining // frames_per_batch) * frames_per_batch
    timer: dict[str, float] = {}

    def make_collector(actor):
        return hydra.utils.instantiate(collector_cfg.collector)(
            env,
            TimedPolicy(actor, timer, ppo.collect_dtype, ppo.device),
            frames_per_batch=frames_per_batch,
            total_frames=remaining,
        )

    if not remaining:
        collector = []
    else:  # overlap: the next batch is collected (one policy update behind) while PPO updates on this one
        collector = OverlappedCollector(make_collector, policy.actor) if overlap else make_collector(policy.actor)
    # purge_step: TensorBoard drops what a killed run logged after its last checkpoint, so the log stays one line
    writer = SummaryWriter(str(run_dir / "tensorboard"), purge_step=ppo.state.frames + 1 if ppo.state.frames else None)
    payload = lambda: {  # noqa: E731
        "format": "maniptrans-checkpoint",
        "meta": {
            **meta,
            "groups": policy.groups,
            "dims": policy.dims,
            "action_dim": env.action_dim,
            "network": OmegaConf.to_container(algo_cfg.network, enum_to_str=True)
            if OmegaConf.is_config(algo_cfg.network)
            else dict(algo_cfg.network.__dict__),
        },
        "actor_net": policy.actor_net.state_dict(),
        "critic_net": policy.critic_net.state_dict(),
        "value_norm": policy.value_norm.state_dict(),
        "optim": ppo.optim.state_dict(),
        "ppo_state": dict(ppo.state.__dict__),
        "curriculum_frames": env.curriculum.frames,
        "rng": {"torch": torch.get_rng_state(), "env": env.generator.get_state()},
        "config": resolved_cfg,
    }
    bar = tqdm(
        total=stage_cfg.total_frames,
        initial=ppo.state.frames,
        unit="frame",
        disable=not logger_cfg.progress,
        dynamic_ncols=True,
    )
    t_phase = Timer()
    stopped_early = False
    last = {}
    start = time.perf_counter()
    total_inference = 0.0
    for batch in threads.batches(collector):
        timer_inf = timer.pop("inference", 0.0)
        total_inference += timer_inf
        t_phase.lap("collect")
        ppo.prepare(batch)
        stats = ppo.update(batch, lagged=overlap)
        if overlap:
            collector.publish()
        t_phase.lap("update")
        ppo.state.frames += batch.numel()
        nxt = batch["next"]
        mean_reward = float(nxt["reward"].mean())
        done = nxt["done"]
        reached = float(nxt["info", "reached_end"][done].float().mean()) if done.any() else float("nan")
        # frames an episode lasted when it ended (the learning signal per-step rewards hide: longer episodes reach
        # harder frames)
        episode_frames = float(nxt["info", "episode_steps"][done].float().mean()) if done.any() else float("nan")
        last = {
            "reward": mean_reward,
            "reached_end_rate": reached,
            "E_j_cm": float(nxt["info", "joint_error"].mean()) * 100,
            "E_ft_cm": float(nxt["info", "tip_error"].mean()) * 100,
            "episode_frames": episode_frames,
            **stats,
        }
        sim_time = t_phase.totals.get("collect", 0.0)
        it = ppo.state.iteration
        if it % logger_cfg.log_every == 0:
            for k, v in last.items():
                writer.add_scalar(f"train/{k}", v, ppo.state.frames)
            for k, v in nxt["reward_terms"].items():
                writer.add_scalar(f"reward_terms/{k}", float(v.mean()), ppo.state.frames)
            for k, v in env.curriculum.values().items():
                writer.add_scalar(f"curriculum/{k}", v, ppo.state.frames)
            elapsed = time.perf_counter() - start
            writer.add_scalar("perf/frames_per_s", ppo.state.frames / max(elapsed, 1e-9), ppo.state.frames)
            writer.add_scalar(
                "perf/share_simulation", (sim_time - total_inference) / max(elapsed, 1e-9), ppo.state.frames
            )
            writer.add_scalar("perf/share_inference", total_inference / max(elapsed, 1e-9), ppo.state.frames)
            writer.add_scalar(
                "perf/share_update", t_phase.totals.get("update", 0.0) / max(elapsed, 1e-9), ppo.state.frames
            )
            writer.add_scalar("perf/diverged_total", env.diverged_total, ppo.state.frames)
        _check_divergence(env.diverged_total, ppo.state.frames, batch.numel(), stage_cfg)
        bar.update(batch.numel())
        bar.set_postfix(
            reward=f"{mean_reward:.3f}",
            end=f"{reached:.2f}",
            ft=f"{last['E_ft_cm']:.2f}cm",
            fps=f"{ppo.state.frames / max(time.perf_counter() - start, 1e-9):.0f}",
        )
        if eval_every and eval_env_factory is not None and it % eval_every == 0:
            ev, failures = evaluate_with_failures(eval_env_factory, policy.actor)
            if bound_starts:
                _bound_starts(env, failures)
            for k, v in ev.items():
                writer.add_scalar(f"eval/{k}", v, ppo.state.frames)
            if best_rank is None or evaluation_rank(ev) > best_rank:
                best_rank, improved_at = evaluation_rank(ev), it
            if stage_cfg.get("keep_best", True) and (best is None or evaluation_rank(ev) > evaluation_rank(best[1])):
                best = (save_checkpoint(ckpt_dir / BEST_CHECKPOINT, payload()), ev, it, ppo.state.frames)
            if first_success is None and ev["success_rate"] >= 1.0:
                first_success = {
                    "iteration": it,
                    "frames": ppo.state.frames,
                    "wall_s": round(time.perf_counter() - start, 1),
                    "eval": ev,
                }
                log.info("every evaluation rollout succeeds after %d frames", ppo.state.frames)
                if stage_cfg.get("stop_on_success"):
                    stopped_early = True
                    break
        if it % stage_cfg.checkpoint_every == 0:
            save_checkpoint(ckpt_dir / f"ckpt_{it:06d}.pt", payload())
        if stop_early(ppo.should_stop(mean_reward), it, improved_at) and stage_cfg.get("early_stop", True):
            stopped_early = True
            break
    bar.close()
    if remaining:
        collector.shutdown()
    final = save_checkpoint(ckpt_dir / f"ckpt_{ppo.state.iteration:06d}.pt", payload())
    wall = time.perf_counter() - start
    result = {
        "checkpoint": str(final),
        "frames": ppo.state.frames,
        "iterations": ppo.state.iteration,
        "wall_s": round(wall, 1),
        "frames_per_s": round(ppo.state.frames / max(wall, 1e-9), 1),
        "stopped_early": stopped_early,
        "last": last,
        "diverged_envs": env.diverged_total,
        # wall time (s) of this run by phase: physics and env code, policy inference while collecting, PPO updates
        "time_s": {
            "simulation": round(t_phase.totals.get("collect", 0.0) - total_inference, 2),
            "inference": round(total_inference, 2),
            "update": round(t_phase.totals.get("update", 0.0), 2),
        },
    }
    if initial_eval is not None:
        result["eval_initial"] = initial_eval
    if eval_every:
        result["first_success"] = first_success  # the first periodic evaluation where every rollout succeeded
    if eval_env_factory is not None:
        result["eval"] = evaluate(eval_env_factory, policy.actor)
        for k, v in result["eval"].items():
            writer.add_scalar(f"eval/{k}", v, ppo.state.frames)
        if best is not None and evaluation_rank(best[1]) > evaluation_rank(result["eval"]):
            # the final policy is worse than one seen before: the run's policy is that one (in memory too)
            policy.actor_net.load_state_dict(load_checkpoint(best[0])["actor_net"])
            result["eval_final"], result["eval"] = result["eval"], best[1]
            result["checkpoint"] = str(best[0])
            result["best"] = {"iteration": best[2], "frames": best[3]}
            log.info("the final policy evaluates worse than the one after %d frames; keeping that one", best[3])
    writer.close()
    return result
