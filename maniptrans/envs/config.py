"""Schemas of the tracking environment and of its task (the terms it observes, is rewarded for and fails on).

A task is a YAML in ``conf/task/`` (``imitator``, ``residual``, ``residual_retarget``): every observation,
reward, termination and curriculum term is one entry ``name: {_target_: <function>, _partial_: true, <params>}``,
``null`` switches an inherited entry off. The stage YAMLs pick one (``defaults: [/task@env.task: residual]``).
:func:`maniptrans.envs.tasks.build_task` turns the node into callables and checks it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING, OmegaConf


@dataclass
class TaskConfig:
    """One task (``conf/task/<name>.yaml``; ``residual.yaml`` builds on ``imitator.yaml`` through its defaults).

    Attributes:
        name: the task's name (stored in checkpoints).
        needs_objects: the sequences must have objects.
        check_after: frames of an episode before terminations apply.
        init_noise: wrist and joint noise at reference state initialisation (training).
        observations: ``{group: term}``: each group is an entry of ``("observation", group)``, in this order.
        rewards: ``{name: term}``: the step reward is their sum (a per-group term adds one column per finger group).
        terminations: ``{name: term}``: any of them ends the episode (after ``check_after`` frames).
        curriculum: ``{name: term}`` schedules of the frame count: ``threshold_scale`` (terminations),
            ``gravity`` and ``object_friction`` (physics scales, training only; a missing one stays at 1) and
            ``object_assist`` (the scale of ``object_assist``; training only).
        object_assist: a virtual object controller's wrench term (:mod:`maniptrans.envs.object_assist`), or null.
    """

    name: str = MISSING
    needs_objects: bool = False
    check_after: int = 20
    init_noise: bool = True
    observations: dict[str, Any] = field(default_factory=dict)
    rewards: dict[str, Any] = field(default_factory=dict)
    terminations: dict[str, Any] = field(default_factory=dict)
    curriculum: dict[str, Any] = field(default_factory=dict)
    object_assist: Any = None


@dataclass
class EnvConfig:
    """The tracking environment (``maniptrans.envs``)."""

    # the task: a node of conf/task (what the stage YAMLs compose) or the name of one of its files
    task: Any = "imitator"
    num_envs: int = 64
    seed: int = 0
    training: bool = True  # curriculum, random start frames, init noise; False: deterministic evaluation
    action_alpha: float = 0.4  # moving average of targets and wrist commands
    check_after: int | None = None  # frames before terminations apply; null: the task's check_after
    start_fraction: float = 0.98  # reference state initialisation: start frame in [0, 0.98 T)
    # training starts lie at most start_frontier frames past the frame where the latest deterministic evaluation
    # of that sequence failed, over the whole clip once it completes (maniptrans.envs.start_frames; a departure from
    # the paper; null: uniform over the clip)
    start_frontier: int | None = None
    # with a frontier, training starts also lie at most start_window frames before that failure frame (null: from
    # the first frame): long clips spend their episodes where the policy fails, not on what it already passes
    start_window: int | None = None
    # control steps count as this many frames of the task's curriculum schedules (maniptrans.envs.curriculum; 1: the
    # paper's horizons, in steps; 4: a quarter of them, a departure for small frame budgets)
    curriculum_pace: float = 1.0
    init_noise_pos: float = 0.01  # m, imitator only
    init_noise_rot_deg: float = 10.0
    init_noise_joint: float = 0.05  # rad
    # the reference of frame t + 1 + lookahead_frames is packed as well (ahead_root_pos, ahead_tip_dist, ahead_q),
    # for the ``lookahead`` observation group (conf/task/residual_lookahead.yaml; a departure: the paper's policies
    # see frame t + 1 only); 0: not packed
    lookahead_frames: int = 0
    success_margin: int = 4  # an episode succeeds when it reaches frame T - 1 - margin without failing
    # run a step's rewards, terminations and observations through torch.compile (~3x faster terms; the first
    # env of a shape compiles for ~20 s, later runs load Inductor's cache)
    compile: bool = False


#: the env keys of checkpoints written before the task was a config node, and where their values went
LEGACY_TERMINATION_KEYS = {
    "object_pos": ("object", "pos"),
    "object_rot_deg": ("object", "rot_deg"),
    "contact_ref_distance": ("contact", "ref_distance"),
    "contact_frames": ("contact", "frames"),
    "contact_scope": ("contact", "scope"),
    **{
        k: ("sanity", k)
        for k in ("max_wrist_vel", "max_wrist_ang_vel", "max_joint_vel", "max_object_vel", "max_object_ang_vel")
    },
}


def upgrade_env_config(env: dict) -> dict:
    """An env config of an older checkpoint (``task`` a name; ``rewards``, ``terminations``, ``curriculum`` beside
    it) as a current one: the task node from ``conf/task/<name>.yaml`` with those settings written into its terms.
    A current config is returned unchanged."""
    env = dict(env)
    legacy = {k: env.pop(k) for k in ("rewards", "terminations", "curriculum") if k in env}
    if not legacy:
        return env
    from maniptrans.envs.tasks import resolve_task_node  # noqa: PLC0415 - tasks imports the config root

    task = resolve_task_node(env.get("task") or "imitator")
    for name, value in (legacy.get("rewards") or {}).items():
        if (task.get("rewards") or {}).get(name) is not None:
            task["rewards"][name].update(weight=float(value[0]), decay=float(value[1]))
    for key, value in (legacy.get("terminations") or {}).items():
        term, param = LEGACY_TERMINATION_KEYS.get(key, (None, None))
        if term and (task.get("terminations") or {}).get(term) is not None:
            task["terminations"][term][param] = value
    frames = (legacy.get("curriculum") or {}).get("threshold_frames")
    if frames is not None and (task.get("curriculum") or {}).get("threshold_scale") is not None:
        task["curriculum"]["threshold_scale"]["horizon"] = float(frames)
    env["task"] = task
    return env


def env_config_with(env_cfg, **changes):
    """``env_cfg`` (an ``EnvConfig`` node, object or dict) with ``changes``, as an ``EnvConfig`` node. A ``task``
    among the changes replaces the task node as a whole (a name, or a node), rather than merging into it."""
    if dataclasses.is_dataclass(env_cfg) or OmegaConf.is_config(env_cfg):
        env_cfg = OmegaConf.to_container(OmegaConf.structured(env_cfg), resolve=True, enum_to_str=True)
    return OmegaConf.merge(OmegaConf.structured(EnvConfig), {**dict(env_cfg), **changes})


def evaluation_env_config(env_cfg, num_envs: int, **changes):
    """``env_cfg`` for deterministic evaluation: ``training=False``, ``num_envs`` envs, terms not compiled (a few
    short rollouts are not worth compiling), plus ``changes`` (see :func:`env_config_with`)."""
    return env_config_with(env_cfg, training=False, num_envs=int(num_envs), compile=False, **changes)
