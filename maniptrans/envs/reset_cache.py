"""What a noiseless reset to a reference frame yields, remembered per frame of the reference table.

Reference state initialisation without noise (the residual stage) puts an env into the same simulator state every
time it starts at a given frame: qpos and qvel from the reference, zero wrist commands, the retargeted joint
targets, a freshly reset ``mjData``. So the state read after the reset, and the observations and tracking errors
computed from it, are a function of the frame alone (and of gravity, which one observation shows). An env that
terminates early restarts every few frames, so at 256 bimanual envs some 20 envs reset per frame; remembering
those outputs saves each reset its state gather and its observation terms (about 60 small tensor ops) after the
first time a frame is used. The physics of the reset (``reset`` and ``forward`` of those simulations) still runs.
"""

from __future__ import annotations

import math

import torch


class RowCache:
    """Tuples of tensors ``(K, ...)`` remembered per row of a fixed table of ``R`` rows, filled as rows are used.

    The tensors of a row are packed into one ``(R, D)`` store of a single dtype, so a lookup is one gather and a
    view per tensor. ``None`` entries stay ``None``.

    Args:
        num_rows: ``R``, the rows there are (the packed reference table's).
        max_values: the most values the store may hold; a cache that would need more switches itself off (its
            lookups then always miss).
    """

    def __init__(self, num_rows: int, max_values: int):
        self.num_rows, self.max_values = num_rows, max_values
        self._store: torch.Tensor | None = None
        self._filled = torch.zeros(num_rows, dtype=torch.bool)
        self._layout: list[tuple[int, int, tuple[int, ...]] | None] | None = None
        self.enabled = True

    def get(self, rows: torch.Tensor) -> tuple[torch.Tensor | None, ...] | None:
        """The tuple stored for rows ``rows`` ``(K,)``, or None unless every one of them is stored."""
        if self._store is None or not bool(self._filled[rows].all()):
            return None
        packed = self._store.index_select(0, rows)
        K = len(rows)
        return tuple(None if slot is None else packed[:, slot[0] : slot[1]].view(K, *slot[2]) for slot in self._layout)

    def put(self, rows: torch.Tensor, values: tuple[torch.Tensor | None, ...]) -> None:
        """Store ``values`` (each ``(K, ...)`` or None, the same structure every call) for rows ``rows`` ``(K,)``."""
        if not self.enabled:
            return
        present = [v for v in values if v is not None]
        if self._store is None:
            width = sum(math.prod(v.shape[1:]) for v in present)
            if self.num_rows * width > self.max_values or len({v.dtype for v in present}) != 1:
                self.enabled = False
                return
            layout, col = [], 0
            for v in values:
                if v is None:
                    layout.append(None)
                    continue
                w = math.prod(v.shape[1:])
                layout.append((col, col + w, tuple(v.shape[1:])))
                col += w
            self._layout = layout
            self._store = torch.zeros(self.num_rows, width, dtype=present[0].dtype)
        K = len(rows)
        self._store[rows] = torch.cat([v.reshape(K, -1) for v in present], -1)
        self._filled[rows] = True

    def clear(self) -> None:
        """Forget every row (what they held no longer holds)."""
        self._filled.zero_()
