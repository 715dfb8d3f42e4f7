"""Curriculum terms: schedules ``(frames, **params) -> value`` of the control steps the env batch has taken.

A task lists them under ``curriculum:`` in ``conf/task/<task>.yaml``:

- ``threshold_scale`` widens the termination thresholds early in training (REFERENCE.md section 6);
- ``gravity`` and ``object_friction`` scale the physics early in residual training.

A schedule's value at ``frames = inf`` is its final one, which evaluation uses throughout.

``pace`` (``stage.env.curriculum_pace``) counts each control step as that many frames of every schedule: 4 runs
the task's horizons in a quarter of the steps. The paper's horizons (3200 and 1920 steps) take 100 and 60 PPO
iterations of 32 steps, at any env count; a 500k-frame budget at 128 envs has 122, so at pace 1 its training
would end with the object threshold still at 2.35 cm (the evaluation's is 2 cm) and half of it ran under reduced
gravity.
"""

from __future__ import annotations

import math
from collections.abc import Callable

#: curriculum term names the env reads (others are logged only)
THRESHOLD_SCALE, GRAVITY, OBJECT_FRICTION = "threshold_scale", "gravity", "object_friction"


def exponential_decay(frames: float, *, start: float, final: float, horizon: float) -> float:
    """``final + (start - final) (2e)^(-frames / horizon)`` (the paper's ``0.7 + 0.3 (2e)^(-t/T)``)."""
    return final + (start - final) * (2.0 * math.e) ** (-frames / horizon)


def linear_ramp(frames: float, *, start: float, final: float, horizon: float) -> float:
    """``start`` -> ``final`` linearly over ``horizon`` frames, then ``final``."""
    return start + (final - start) * min(frames / horizon, 1.0)


class Curriculum:
    """The task's curriculum terms at the current frame count.

    Args:
        terms: ``{name: schedule}`` (the task's ``curriculum``), each ``frames -> value``.
        training: in evaluation every schedule sits at its final value.
        pace: schedule frames per control step (1: the task's horizons as written).
    """

    def __init__(self, terms: dict[str, Callable[[float], float]], training: bool, pace: float = 1.0):
        if not pace > 0:
            raise ValueError(f"curriculum_pace must be a positive number, got {pace}")
        self.terms, self.training, self.pace = terms, training, float(pace)
        #: control steps counted so far (saved with checkpoints)
        self.frames = 0
        self._final = {k: float(fn(math.inf)) for k, fn in terms.items()}
        #: whether gravity or object friction follow a schedule (only in training); read every step
        self.ramps_physics = training and bool({GRAVITY, OBJECT_FRICTION} & set(terms))

    def advance(self, n: int = 1) -> None:
        """Count ``n`` more control steps."""
        self.frames += n

    def value(self, name: str) -> float:
        """Term ``name`` now (its final value in evaluation; 1 for a term the task does not have)."""
        if name not in self.terms:
            return 1.0
        return float(self.terms[name](self.frames * self.pace)) if self.training else self._final[name]

    def values(self) -> dict[str, float]:
        """Every term now, ``{name: value}`` (for logging)."""
        return {k: self.value(k) for k in self.terms}

    @property
    def scale(self) -> float:
        """The termination thresholds' scale relative to their final value (1 in evaluation)."""
        if THRESHOLD_SCALE not in self.terms:
            return 1.0
        return self.value(THRESHOLD_SCALE) / self._final[THRESHOLD_SCALE]
