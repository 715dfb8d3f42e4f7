"""Curriculum schedules driven by the number of control steps the environment batch has taken."""

from __future__ import annotations

import math

from maniptrans.config import CurriculumConfig


class Curriculum:
    """Threshold scale, gravity scale and object friction scale as functions of the frame counter.

    Args:
        cfg: schedule settings.
        threshold_frames: ``T`` of the threshold scale (imitator 128000, residual 3200).
        ramp: whether gravity/friction ramp (residual training); otherwise both are at their final values.
        training: in evaluation the threshold scale is fixed at 0.7.
    """

    def __init__(self, cfg: CurriculumConfig, threshold_frames: float, ramp: bool, training: bool):
        self.cfg, self.T, self.ramp, self.training = cfg, threshold_frames, ramp, training
        self.frames = 0

    def advance(self, n: int = 1) -> None:
        """Count ``n`` more control steps."""
        self.frames += n

    @property
    def scale(self) -> float:
        """``s = 0.7 + 0.3 (2e)^(-t/T)`` in training, 0.7 in evaluation."""
        if not self.training:
            return 0.7
        return 0.7 + 0.3 * (2.0 * math.e) ** (-self.frames / self.T)

    def _ramp(self, start: float) -> float:
        if not (self.ramp and self.training):
            return 1.0
        a = min(self.frames / self.cfg.ramp_frames, 1.0)
        return start + (1.0 - start) * a

    @property
    def gravity_scale(self) -> float:
        """Gravity 0 -> 1 linearly over ``ramp_frames``."""
        return self._ramp(self.cfg.gravity_start)

    @property
    def friction_scale(self) -> float:
        """Object friction 3x -> 1x linearly over ``ramp_frames``."""
        return self._ramp(self.cfg.friction_start)
