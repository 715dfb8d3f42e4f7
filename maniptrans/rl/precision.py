"""The PPO update's matmul precision (``algo.update_precision``).

Most of a CPU minibatch step is the backbones' matmuls (forward and backward, 1024 rows). On CPUs with native
bfloat16 dot products (AVX512-BF16, AMX) oneDNN runs them about 3-4x faster than float32. Under
``bfloat16`` the update's forward runs in ``torch.autocast``: the backbones' linear layers compute in bfloat16 with
float32 accumulation, while the weights, the optimiser state, the normaliser, the heads (``loc``, the value) and the
loss stay float32 (:func:`full_precision`).

The collector's policy forward follows the update (``algo.collect_precision``, ``auto``): the behaviour policy is
then the network the update recomputes the log-probabilities with, so the PPO ratio's first epoch starts at 1 up to
the matmuls' summation order. Evaluation always runs in float32.
"""

from __future__ import annotations

import contextlib
import functools
import logging
import time

import torch

log = logging.getLogger(__name__)

PRECISIONS = ("auto", "float32", "bfloat16")
#: ``auto`` picks bfloat16 only where it is at least this much faster than float32 on the update's matmul shape
AUTO_MIN_SPEEDUP = 1.5


def _seconds(fn, repeats: int = 10) -> float:
    fn()  # first call: oneDNN's kernel selection
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - start) / repeats


@functools.cache
def cpu_bf16_speedup(rows: int = 1024, inputs: int = 512, outputs: int = 256) -> float:
    """float32 time over bfloat16 time of one ``(rows, inputs) @ (inputs, outputs)`` linear layer on this CPU with
    torch's current threads (timed once per process, a few ms; below 1 where bfloat16 is emulated)."""
    x, w, b = torch.randn(rows, inputs), torch.randn(outputs, inputs), torch.randn(outputs)
    fp32 = _seconds(lambda: torch.nn.functional.linear(x, w, b))
    xb, wb, bb = x.bfloat16(), w.bfloat16(), b.bfloat16()
    bf16 = _seconds(lambda: torch.nn.functional.linear(xb, wb, bb))
    return fp32 / bf16


def resolve_update_precision(precision: str, device: torch.device | str) -> torch.dtype:
    """The dtype of the update's matmuls for ``algo.update_precision`` on ``device``.

    ``auto``: bfloat16 on a CPU whose bfloat16 linear layer is at least :data:`AUTO_MIN_SPEEDUP` x faster than
    float32 (measured), float32 elsewhere (GPUs included: their update is not the bottleneck).

    Raises:
        ValueError: an unknown setting.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"algo.update_precision: expected one of {', '.join(PRECISIONS)}, got {precision!r}")
    if precision == "float32":
        return torch.float32
    if precision == "bfloat16":
        return torch.bfloat16
    if torch.device(device).type != "cpu":
        return torch.float32
    speedup = cpu_bf16_speedup()
    chosen = torch.bfloat16 if speedup >= AUTO_MIN_SPEEDUP else torch.float32
    log.info("algo.update_precision=auto: bfloat16 matmuls %.1fx float32's on this CPU -> %s", speedup, chosen)
    return chosen


def resolve_collect_precision(precision: str, update_dtype: torch.dtype) -> torch.dtype:
    """The dtype of the collector's policy matmuls for ``algo.collect_precision``: ``auto`` follows the update's
    (``update_dtype``, from :func:`resolve_update_precision`).

    Raises:
        ValueError: an unknown setting.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"algo.collect_precision: expected one of {', '.join(PRECISIONS)}, got {precision!r}")
    return update_dtype if precision == "auto" else getattr(torch, precision)


def update_autocast(dtype: torch.dtype, device: torch.device | str):
    """The context the update's (or the collector's) forward runs in: ``torch.autocast`` for bfloat16, nothing for
    float32."""
    if dtype == torch.float32:
        return contextlib.nullcontext()
    return torch.autocast(torch.device(device).type, dtype=dtype)


def full_precision(layer: torch.nn.Module, x: torch.Tensor) -> torch.Tensor:
    """``layer(x)`` in float32 even inside an autocast region (the heads: ``loc`` and the value); outside one
    (collection, evaluation) just ``layer(x)``, without the cost of entering a context on every call."""
    if not torch.is_autocast_enabled(x.device.type):
        return layer(x)
    with torch.autocast(x.device.type, enabled=False):
        return layer(x.float())
