"""Running mean/std normalisers (observations, values), saved with the policy's state dict."""

from __future__ import annotations

import torch
from torch import nn


class RunningNorm(nn.Module):
    """Running mean and variance over a feature dimension (parallel Welford update).

    Args:
        dim: feature size.
        clip: clip normalised values to ``[-clip, clip]``.
        eps: variance floor.
    """

    def __init__(self, dim: int, clip: float = 5.0, eps: float = 1e-5):
        super().__init__()
        self.register_buffer("mean", torch.zeros(dim))
        self.register_buffer("var", torch.ones(dim))
        self.register_buffer("count", torch.tensor(1e-4))
        self.clip, self.eps = clip, eps
        self.frozen = False

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        """Fold a batch ``(..., dim)`` into the statistics (no-op when frozen)."""
        if self.frozen:
            return
        x = x.reshape(-1, self.mean.shape[0]).to(self.mean)
        n = x.shape[0]
        if n == 0:
            return
        # two passes: torch's var over dim 0 runs a slow column reduction on CPU (5.6 ms against 0.44 ms for a
        # (4096, 457) batch on 2 threads); the two-pass form is the textbook-accurate one too
        mean = x.mean(0)
        var = (x - mean).square().mean(0)
        delta = mean - self.mean
        total = self.count + n
        self.mean += delta * n / total
        # in place: TorchRL losses hold these buffers by reference (a reassigned buffer would go stale there)
        self.var.copy_((self.var * self.count + var * n + delta**2 * self.count * n / total) / total)
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Normalise ``x`` ``(..., dim)``."""
        return ((x - self.mean) / torch.sqrt(self.var + self.eps)).clamp(-self.clip, self.clip)

    def denormalize(self, y: torch.Tensor) -> torch.Tensor:
        """Inverse of :meth:`forward` (without the clip)."""
        return y * torch.sqrt(self.var + self.eps) + self.mean
