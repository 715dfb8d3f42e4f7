"""Start frames of training episodes: the paper's uniform reference state initialisation, optionally bounded by
a frontier just past the frame where the policy's latest deterministic evaluation failed.

Uniform starts over a whole clip put many episodes after the frame the policy cannot pass yet: a lifted object at
its reference pose and velocity, with a hand that does not grip it, falls within the first frames. On the
transfer suite's ``single_cyl_4s`` (227 frames, lift at frame 72-100) the residual stayed at 80-82 frames for 1.78M
frames; with starts only in the first 45% of the clip it completed the clip after 430k frames, and a 120-frame crop
ending shortly after the lift after 246k. The frontier keeps starts within ``frontier`` frames past the latest
evaluation's failure frame, and opens to the whole clip once that rollout completes, so the clip is learned front
to back. A departure from the paper (``EnvConfig.start_frontier``; the training loop feeds it the evaluations,
:meth:`StartFrames.set_failures`). A resumed run starts uniformly until its first periodic evaluation.

On a long clip, a frontier alone still spends most episodes on the part the policy already passes: with the
failure at frame 250, starts over ``[0, 290)`` put six in seven episodes before it. ``window`` (frames; null: from
the first frame) also bounds the starts from below, to ``[failure - window, failure + frontier)``. If the policy
forgets an earlier part, the next evaluation fails there, and the window follows it back.
"""

from __future__ import annotations

import torch


class StartFrames:
    """Draws the start frames of training episodes.

    Args:
        lengths: ``(S,)`` frames per sequence.
        start_fraction: starts lie in ``[0, start_fraction (T - 1))`` (the paper's 0.98).
        frontier: frames past a sequence's latest evaluation failure within which its starts lie; None: uniform
            over the clip (the paper).
        window: with a frontier, frames before the failure from which its starts lie; None: from frame 0.
    """

    def __init__(
        self,
        lengths: torch.Tensor,
        start_fraction: float = 0.98,
        frontier: int | None = None,
        window: int | None = None,
    ):
        if frontier is not None and frontier < 1:
            raise ValueError(f"start_frontier must be a positive number of frames or null, got {frontier}")
        if window is not None and window < 1:
            raise ValueError(f"start_window must be a positive number of frames or null, got {window}")
        self.lengths = lengths.long()
        self.start_fraction = float(start_fraction)
        self.frontier = frontier
        self.window = window if frontier is not None else None
        #: ``(S,)`` the frame where each sequence's latest evaluation rollout failed; -1: none known, or it completed
        self.failure_frame = torch.full((len(lengths),), -1, dtype=torch.long)

    @property
    def bounded(self) -> bool:
        """Whether starts follow the evaluations' failures."""
        return self.frontier is not None

    def set_failures(self, failure_frame: torch.Tensor) -> None:
        """Set the failure frames of the latest deterministic evaluation.

        Args:
            failure_frame: ``(S,)`` per sequence of the bank, the frame its rollout terminated at; -1 where it ran
                to the end (its starts cover the whole clip again).
        """
        if failure_frame.shape != self.failure_frame.shape:
            raise ValueError(
                f"one failure frame per sequence: expected {tuple(self.failure_frame.shape)}, "
                f"got {tuple(failure_frame.shape)}"
            )
        self.failure_frame = failure_frame.long().clone()

    def span(self, seq: torch.Tensor) -> torch.Tensor:
        """``(K,)`` float: starts of sequences ``seq`` lie in ``[first, span)`` (:meth:`first`)."""
        span = self.start_fraction * (self.lengths[seq] - 1)
        if self.bounded:
            fail = self.failure_frame[seq]
            span = torch.where(fail >= 0, torch.minimum(span, (fail + self.frontier).double()), span)
        return span

    def first(self, seq: torch.Tensor) -> torch.Tensor:
        """``(K,)`` float: the first start frame of sequences ``seq`` (0 without a window or a known failure)."""
        if self.window is None:
            return torch.zeros(len(seq), dtype=torch.float64)
        fail = self.failure_frame[seq]
        return torch.where(fail >= 0, (fail - self.window).clamp(min=0).double(), torch.zeros((), dtype=torch.float64))

    def sample(self, seq: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """``(K,)`` start frames for resets of sequences ``seq (K,)``."""
        u = torch.rand(len(seq), generator=generator)
        if not self.bounded:  # the paper's draw, bit for bit
            return (u * self.start_fraction * (self.lengths[seq] - 1)).long()
        first, span = self.first(seq), self.span(seq)
        return (first + u * (span - first).clamp(min=0)).long()
