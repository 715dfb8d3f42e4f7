"""What a noiseless reset to a reference frame yields, remembered per frame of the reference table.

Reference state initialisation without noise (the residual stage) puts an env into the same simulator state every
time it starts at a given frame: qpos and qvel from the reference, zero wrist commands, the retargeted joint
targets, a freshly reset ``mjData``. So the state read after the reset, and the observations and tracking errors
computed from it, are a function of the frame alone (and of gravity, which one observation shows). An env that
terminates early restarts every few frames, so at 256 bimanual envs some 20 envs reset per frame; remembering
those outputs saves each reset its state gather and its observation terms (about 60 small tensor ops) after the
first time a frame is used. The physics of the reset (``reset`` and ``forward`` of those simulations) still runs.

Gravity moves every few dozen steps while the residual curriculum ramps it, so the outputs are kept in a form
that holds at any gravity (:class:`ResetOutputs`): each observation group as its value at zero gravity plus
gravity times its change per m/s^2, which is exact for observations that scale a quantity by gravity (the
object's weight) and leave the rest alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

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


#: what the reset terms give for ``K`` envs: their observation groups ``(K, D_g)`` and tracking errors ``(K, E)``
ResetTerms = tuple[tuple[torch.Tensor, ...], torch.Tensor]


class ResetOutputs:
    """The outputs of a reset to each row of the reference table, valid at any gravity.

    Each observation group ``o(g)`` is kept as ``o(0)`` and ``o(1) - o(0)`` and served as
    ``o(0) + g (o(1) - o(0))`` (one ``addcmul``): the value itself, bit for bit, where ``o`` is a product of
    gravity and a quantity (``mass * g``, whose two stored values are 0 and the quantity) or does not depend on
    gravity (stored value and zero). Every fill checks that this reconstruction equals the outputs computed at the
    envs' own gravity; where it does not (an observation that depends on gravity otherwise), the cache keeps the
    outputs at the gravity they were computed at instead, and forgets them whenever gravity changes
    (:meth:`gravity_changed`); so it does too where twice the groups would not fit in ``max_values`` but the values
    at one gravity would. The tracking errors do not depend on gravity and are kept as they are.

    Args:
        num_rows: the rows of the reference table.
        max_values: the most values the store may hold (:class:`RowCache`).
    """

    def __init__(self, num_rows: int, max_values: int):
        self._rows = RowCache(num_rows, max_values)
        #: whether the outputs are kept per unit gravity (until a fill shows they are not affine in it)
        self.affine = True

    @property
    def enabled(self) -> bool:
        """Whether lookups can hit (False once the store would be too large, or when switched off)."""
        return self._rows.enabled

    @enabled.setter
    def enabled(self, value: bool) -> None:
        self._rows.enabled = value

    def get(self, rows: torch.Tensor, gravity: torch.Tensor) -> ResetTerms | None:
        """The outputs of resets to rows ``rows`` ``(K,)`` at gravity ``gravity`` ``(K,)`` (m/s^2), or None unless
        every row is stored."""
        packed = self._rows.get(rows)
        if packed is None:
            return None
        *groups, errors = packed
        if self.affine:
            n = len(groups) // 2
            groups = _at_gravity(groups[:n], groups[n:], gravity)
        return tuple(groups), errors

    def fill(
        self, rows: torch.Tensor, gravity: torch.Tensor, compute: Callable[[torch.Tensor], ResetTerms]
    ) -> ResetTerms:
        """``compute(gravity)`` (the reset terms of rows ``rows`` ``(K,)`` at gravity ``(K,)``), remembered for those
        rows; while the cache is affine, ``compute`` also runs at zero and unit gravity."""
        groups, errors = compute(gravity)
        if not self.enabled:
            return groups, errors
        if self.affine and self._rows.num_rows * (2 * _width(groups) + _width((errors,))) > self._rows.max_values:
            self.affine = False  # twice the groups would not fit where the values at one gravity may
        if self.affine:
            base, _ = compute(torch.zeros_like(gravity))
            unit, _ = compute(torch.ones_like(gravity))
            slopes = [u - b for b, u in zip(base, unit, strict=True)]
            served = _at_gravity(base, slopes, gravity)
            if all(torch.equal(x, y) for x, y in zip(served, groups, strict=True)):
                self._rows.put(rows, (*base, *slopes, errors))
                return groups, errors
            self.affine = False  # an observation that is not a multiple of gravity: keep values per gravity
            self._rows = RowCache(self._rows.num_rows, self._rows.max_values)
        self._rows.put(rows, (*groups, errors))
        return groups, errors

    def gravity_changed(self) -> None:
        """Gravity moved: forget outputs kept at the gravity they were computed at (none while affine)."""
        if not self.affine:
            self._rows.clear()


def _at_gravity(
    base: Sequence[torch.Tensor], slopes: Sequence[torch.Tensor], gravity: torch.Tensor
) -> list[torch.Tensor]:
    """Each group at gravity ``gravity`` ``(K,)`` (m/s^2): ``base + gravity * slope``, groups ``(K, width)``."""
    g = gravity[:, None].to(base[0].dtype if base else gravity.dtype)
    return [torch.addcmul(b, g, s) for b, s in zip(base, slopes, strict=True)]


def _width(values: tuple[torch.Tensor, ...]) -> int:
    """Values per row of the tensors ``values`` ``(K, ...)``."""
    return sum(math.prod(v.shape[1:]) for v in values)
