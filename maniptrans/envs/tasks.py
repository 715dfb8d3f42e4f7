"""Tasks compose observation, reward and termination terms; the residual task extends the imitator task."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

from maniptrans.envs.observations import IMITATOR_OBSERVATIONS, RESIDUAL_OBSERVATIONS, RETARGET_OBSERVATIONS
from maniptrans.envs.rewards import IMITATOR_TERMS, RESIDUAL_TERMS
from maniptrans.envs.terminations import IMITATOR_TERMINATIONS, RESIDUAL_TERMINATIONS


@dataclass(frozen=True)
class Task:
    """What a stage observes, is rewarded for and fails on.

    Attributes:
        name: task name.
        observations: ``{group: term}``, each group an entry of ``("observation", group)``.
        rewards: ``{name: term}`` besides the per-finger-group terms every task has.
        terminations: ``{name: term}``.
        check_after: frames of an episode before terminations apply.
        threshold_frames: ``T`` of the threshold curriculum.
        ramp_physics: gravity and object-friction curriculum in training.
        needs_objects: the sequences must have objects.
        init_noise: wrist/joint noise at reference state initialisation.
    """

    name: str
    observations: dict[str, Callable] = field(default_factory=dict)
    rewards: dict[str, Callable] = field(default_factory=dict)
    terminations: dict[str, Callable] = field(default_factory=dict)
    check_after: int = 20
    threshold_frames: float = 128000.0
    ramp_physics: bool = False
    needs_objects: bool = False
    init_noise: bool = True

    def extend(self, name: str, observations=None, rewards=None, terminations=None, **changes) -> Task:
        """A task with this one's terms plus the given ones (and other fields changed)."""
        return dataclasses.replace(
            self,
            name=name,
            observations={**self.observations, **(observations or {})},
            rewards={**self.rewards, **(rewards or {})},
            terminations={**self.terminations, **(terminations or {})},
            **changes,
        )


IMITATOR = Task("imitator", IMITATOR_OBSERVATIONS, IMITATOR_TERMS, IMITATOR_TERMINATIONS)
RESIDUAL = IMITATOR.extend(
    "residual",
    RESIDUAL_OBSERVATIONS,
    RESIDUAL_TERMS,
    RESIDUAL_TERMINATIONS,
    check_after=8,
    threshold_frames=3200.0,
    ramp_physics=True,
    needs_objects=True,
    init_noise=False,
)
# Retarget+Residual: the residual task plus the retargeted action as an observation (the residual's base)
RESIDUAL_RETARGET = RESIDUAL.extend("residual_retarget", RETARGET_OBSERVATIONS)
TASKS: dict[str, Task] = {"imitator": IMITATOR, "residual": RESIDUAL, "residual_retarget": RESIDUAL_RETARGET}
