"""Start frames of training episodes: the paper's uniform reference state initialisation, optionally biased
towards the frames where recent training episodes failed.

With uniform starts over a long clip, few episodes begin shortly before the frame where the policy keeps failing (a
lift, a handover), so the frames that need learning are the ones least practised. A share of the resets instead
start a few frames before a recent failure, drawn from a decaying histogram of the frames at which training
episodes terminated. This is a departure from the paper (off by default, ``EnvConfig.start_failure_share``).
"""

from __future__ import annotations

import torch


class StartFrames:
    """Draws episode start frames; remembers where training episodes terminated.

    Args:
        lengths: ``(S,)`` frames per sequence.
        start_fraction: uniform starts lie in ``[0, start_fraction (T - 1))`` (the paper's 0.98).
        failure_share: share of the resets (0-1) that start before a recent failure; 0: uniform only.
        window: ``(lo, hi)`` frames: a biased start lies ``lo`` to ``hi`` frames before the failure frame.
        decay: per-step factor of the failure histogram (older failures count less).
    """

    def __init__(
        self,
        lengths: torch.Tensor,
        start_fraction: float = 0.98,
        failure_share: float = 0.0,
        window: tuple[int, int] = (10, 40),
        decay: float = 0.995,
    ):
        if not 0.0 <= failure_share <= 1.0:
            raise ValueError(f"start_failure_share must be in [0, 1], got {failure_share}")
        lo, hi = (int(w) for w in window)
        if not 0 <= lo <= hi:
            raise ValueError(f"start_failure_window must be [lo, hi] with 0 <= lo <= hi frames, got {list(window)}")
        self.lengths = lengths.long()
        self.start_fraction = float(start_fraction)
        self.failure_share = float(failure_share)
        self.window = (lo, hi)
        self.decay = float(decay)
        #: ``(S, T_max)`` decayed counts of training terminations per sequence and frame
        self.failures = torch.zeros(len(lengths), int(self.lengths.max()), dtype=torch.float64)

    @property
    def biased(self) -> bool:
        """Whether any start is drawn from the failures."""
        return self.failure_share > 0.0

    def record(self, seq: torch.Tensor, frame: torch.Tensor) -> None:
        """Age the histogram by one step and add the terminations of this step.

        Args:
            seq: ``(K,)`` sequence indices of the envs that terminated (not diverged, not timed out).
            frame: ``(K,)`` their frames at termination.
        """
        if not self.biased:
            return
        self.failures.mul_(self.decay)
        if len(seq):
            frame = frame.clamp(0, self.failures.shape[1] - 1)
            self.failures.index_put_((seq, frame), torch.ones(len(seq), dtype=torch.float64), accumulate=True)

    def sample(self, seq: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """``(K,)`` start frames for resets of sequences ``seq (K,)``."""
        length = self.lengths[seq]
        last = (self.start_fraction * (length - 1)).long()  # uniform starts are below this
        t = (torch.rand(len(seq), generator=generator) * self.start_fraction * (length - 1)).long()
        if not self.biased or len(seq) == 0:
            return t
        counts = self.failures[seq]  # (K, T_max)
        has = counts.sum(-1) > 0
        pick = has & (torch.rand(len(seq), generator=generator) < self.failure_share)
        if pick.any():
            fail = torch.multinomial(counts[pick], 1, generator=generator).squeeze(-1)
            lo, hi = self.window
            back = torch.randint(lo, hi + 1, (int(pick.sum()),), generator=generator)
            t[pick] = torch.minimum((fail - back).clamp_min(0), last[pick].clamp_min(0))
        return t
