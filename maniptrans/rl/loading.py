"""Rebuild a trained policy (imitator or residual checkpoint) as a TorchRL actor for an environment.

Checkpoints are those :func:`maniptrans.rl.train.train` writes; ``meta`` names the task (``imitator`` or
``residual``), the embodiment, the observation groups and their widths, the network sizes and, for residual
policies, the base the residual corrects (``meta["base"]``: ``"imitator"`` when absent). Each (task, base) pair has
a builder in :data:`ACTOR_BUILDERS`; further bases register theirs with :func:`register_actor_builder`.
"""

from __future__ import annotations

import glob
import json
from collections.abc import Callable
from pathlib import Path

from omegaconf import OmegaConf
from torch import nn

from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.checkpoint import latest_checkpoint, load_checkpoint
from maniptrans.rl.networks import build_actor
from maniptrans.rl.train import IMITATOR_BASES, RESIDUAL_BASES, build_residual_policy, group_dims, load_imitator

#: ``(env, checkpoint payload, path) -> actor network`` (``parts -> (loc, scale)``, weights not yet loaded)
ActorBuilder = Callable[[TrackingEnv, dict, Path], nn.Module]
ACTOR_BUILDERS: dict[tuple[str, str | None], ActorBuilder] = {}

#: table name of a checkpoint's method when its meta has no ``method``, by (task, base)
DEFAULT_METHOD_NAMES: dict[tuple[str, str | None], str] = {
    ("imitator", None): "imitator",
    ("imitator", "retarget"): "imitator_retarget",
    ("residual", "imitator"): "maniptrans",
    ("residual", "imitator_wrist_pd"): "maniptrans_wrist_pd",
    ("residual", "imitator_wrist"): "maniptrans_retarget_joints",
    ("residual", "none"): "rl_only",
    ("residual", "retarget"): "retarget_residual",
}


def register_actor_builder(task: str, base: str | None = None) -> Callable[[ActorBuilder], ActorBuilder]:
    """Register the actor builder of checkpoints with ``meta["task"] == task`` and ``meta["base"] == base``."""

    def deco(fn: ActorBuilder) -> ActorBuilder:
        if (task, base) in ACTOR_BUILDERS:
            raise ValueError(f"an actor builder for task '{task}', base '{base}' is registered twice")
        ACTOR_BUILDERS[(task, base)] = fn
        return fn

    return deco


def policy_kind(meta: dict) -> tuple[str, str | None]:
    """``(task, base)`` of a checkpoint's meta (residual checkpoints without a base correct the imitator; an
    imitator's base is None when it acts alone, ``"retarget"`` when it corrects the retargeted action)."""
    task = meta.get("task")
    if task == "residual":
        return task, meta.get("base", "imitator")
    base = meta.get("base")
    return task, None if task == "imitator" and base in (None, "none") else base


def method_name(meta: dict) -> str:
    """The table name of a checkpoint's method: ``meta["method"]``, else the default of its (task, base)."""
    kind = policy_kind(meta)
    return meta.get("method") or DEFAULT_METHOD_NAMES.get(kind, "_".join(str(k) for k in kind if k))


@register_actor_builder("imitator")
@register_actor_builder("imitator", "retarget")
def _imitator_actor(env: TrackingEnv, ck: dict, path: Path) -> nn.Module:
    if len(env.sides) != 1 or env.sides[0] != ck["meta"].get("side"):
        raise ValueError(f"{path}: an imitator of the {ck['meta'].get('side')} hand; the env has {env.sides}")
    net, _ = load_imitator(path)
    return net


def _residual_actor(env: TrackingEnv, ck: dict, path: Path) -> nn.Module:
    """The residual actor of :func:`~maniptrans.rl.train.build_residual_policy` for the checkpoint's base."""
    meta = ck["meta"]
    base = policy_kind(meta)[1]
    imitators = None
    if base in IMITATOR_BASES:
        imitators = meta.get("imitators") or {}
        for side in env.sides:
            if not imitators.get(side) or not Path(imitators[side]).exists():
                raise FileNotFoundError(
                    f"{path}: meta['imitators']['{side}'] = {imitators.get(side)!r} is not a file; the residual actor "
                    "is rebuilt around its imitators' networks"
                )
    kwargs = {} if base == "imitator" else {"base": base}
    return build_residual_policy(env, OmegaConf.create(meta["network"]), imitators, **kwargs).actor_net


for _base in RESIDUAL_BASES:
    register_actor_builder("residual", _base)(_residual_actor)


def _check_dims(env: TrackingEnv, meta: dict, path: Path) -> None:
    dims = group_dims(env)
    for g in meta["groups"]:
        if g not in dims:
            raise ValueError(f"{path}: observation group '{g}' of the policy is not in the env (it has {list(dims)})")
        if dims[g] != meta["dims"][g]:
            raise ValueError(
                f"{path}: observation group '{g}' has width {meta['dims'][g]} in the checkpoint, {dims[g]} in the env"
            )
    if meta.get("action_dim", env.action_dim) != env.action_dim:
        raise ValueError(f"{path}: action_dim {meta['action_dim']} in the checkpoint, {env.action_dim} in the env")


def load_policy(path: str | Path, env: TrackingEnv):
    """The actor of a checkpoint, for ``env`` (in eval mode; TorchRL's deterministic mode gives its mean).

    Args:
        path: a checkpoint file written by :func:`maniptrans.rl.train.train`.
        env: an env with the checkpoint's embodiment, sides and observation groups.

    Returns:
        A TorchRL ``ProbabilisticActor`` writing ``"action"``.

    Raises:
        FileNotFoundError: no such checkpoint (or a residual checkpoint's imitators are missing).
        ValueError: the checkpoint does not fit the env (embodiment, group widths, action size).
        KeyError: no builder is registered for the checkpoint's task and base.
    """
    path = Path(path)
    ck = load_checkpoint(path)
    meta = ck["meta"]
    if meta.get("embodiment") != env.embodiment.name:
        raise ValueError(f"{path}: a policy for '{meta.get('embodiment')}', the env's hand is '{env.embodiment.name}'")
    _check_dims(env, meta, path)
    kind = policy_kind(meta)
    if kind not in ACTOR_BUILDERS:
        raise KeyError(f"{path}: no actor builder for task/base {kind}; registered: {sorted(map(str, ACTOR_BUILDERS))}")
    net = ACTOR_BUILDERS[kind](env, ck, path)
    net.load_state_dict(ck["actor_net"])
    net.eval()
    actor = build_actor(net, meta["groups"], env.action_spec)
    actor.eval()
    return actor


def resolve_checkpoints(spec: str | Path) -> list[Path]:
    """Checkpoint files named by ``spec``: a ``.pt`` file, a run dir (its ``result.json`` names the checkpoint; else
    the latest in its ``checkpoints/``), a sweep dir (every run dir below it), or a glob of any of these.

    Raises:
        FileNotFoundError: nothing matches (the message names ``spec``).
    """
    matches = sorted(glob.glob(str(spec))) if glob.has_magic(str(spec)) else [str(spec)]
    found: list[Path] = []
    for m in map(Path, matches):
        if m.is_file():
            found.append(m)
        elif (m / "result.json").is_file():
            result = json.loads((m / "result.json").read_text())
            if "checkpoint" not in result:
                raise ValueError(f"{m / 'result.json'}: no 'checkpoint' entry (not a training run)")
            ck = Path(result["checkpoint"])
            found.append(ck if ck.is_absolute() or ck.exists() else m / ck)
        elif (latest := latest_checkpoint(m / "checkpoints")) is not None:
            found.append(latest)
        elif m.is_dir() and (runs := sorted(p.parent for p in m.glob("*/result.json"))):
            found.extend(p for r in runs for p in resolve_checkpoints(r))
    if not found:
        raise FileNotFoundError(f"no checkpoint found for '{spec}' (expected a .pt file, a run dir or a sweep dir)")
    return found
