"""Refuse settings that cannot work before anything heavy starts, naming the key (REFERENCE.md values are valid).

Hydra's schemas already check types; this checks the values a type cannot: non-positive rates, counts and sizes,
and a frame budget smaller than one batch, which otherwise end after retargeting in a ``ZeroDivisionError``, a
MuJoCo error, or a run that trains against frozen physics; an unknown ``algo.update_precision`` or
``algo.collect_precision``, which would only fail once the learner is built; and the env task's terms, each entry
against its function.
"""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig, OmegaConf

#: keys that must be > 0 when present (dotted paths into the composed config)
POSITIVE = (
    "sim.timestep",
    "sim.substeps",
    "sim.iterations",
    "stage.env.num_envs",
    "stage.total_frames",
    "stage.checkpoint_every",
    "stage.eval_every",
    "algo.horizon",
    "algo.minibatch_size",
    "algo.epochs",
    "algo.lr",
    "logger.log_every",
    "data.preprocess.fps",
)


class ConfigValueError(ValueError):
    """A config value that cannot work; the message names every offending key."""


def _get(cfg: DictConfig, key: str) -> Any:
    return OmegaConf.select(cfg, key, default=None, throw_on_missing=False)


def validate_config(cfg: DictConfig) -> None:
    """Check the values of a composed app config.

    Raises:
        ConfigValueError: every problem found, one per line, each with its key, value and what is expected.
    """
    problems = []
    for key in POSITIVE:
        value = _get(cfg, key)
        if value is not None and not isinstance(value, bool) and isinstance(value, int | float) and not value > 0:
            problems.append(f"{key}={value}: expected a positive value")
    total, envs, horizon = _get(cfg, "stage.total_frames"), _get(cfg, "stage.env.num_envs"), _get(cfg, "algo.horizon")
    if all(isinstance(v, int) and v > 0 for v in (total, envs, horizon)) and _get(cfg, "stage.checkpoint_every"):
        batch = envs * horizon
        if total < batch:
            problems.append(
                f"stage.total_frames={total}: less than one batch (stage.env.num_envs x algo.horizon = {envs} x "
                f"{horizon} = {batch} frames); raise it or shrink the batch"
            )
    for key in ("algo.update_precision", "algo.collect_precision"):
        precision = _get(cfg, key)
        if precision is not None:
            from maniptrans.rl.precision import PRECISIONS

            if precision not in PRECISIONS:
                problems.append(f"{key}={precision}: expected one of {', '.join(PRECISIONS)}")
    task = _get(cfg, "stage.env.task")
    if task is not None:
        from maniptrans.envs.tasks import build_task  # imports torch: only when there is a task to check

        try:
            build_task(task, where="stage.env.task")
        except (ValueError, FileNotFoundError) as e:
            problems.append(str(e))
    if problems:
        raise ConfigValueError("invalid config:\n  " + "\n  ".join(problems))
