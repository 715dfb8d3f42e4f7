"""Data loaders: ``name -> function(cfg) -> list[Sequence]`` at the source's native rate (not preprocessed).

Loaders register with :func:`register_loader`; :func:`load_data` runs the configured loader and the
preprocessing chain.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from maniptrans.data.schema import Sequence

Loader = Callable[..., list[Sequence]]
LOADERS: dict[str, Loader] = {}
#: modules that register the built-in loaders (imported lazily on first use)
BUILTIN = {
    "npz": "maniptrans.data.loaders.npz",
    "keypoints": "maniptrans.data.loaders.keypoints",
    "tracks": "maniptrans.data.loaders.tracks",
    "oakink2": "maniptrans.data.loaders.oakink2",
    "grab": "maniptrans.data.loaders.grab",
    "arctic": "maniptrans.data.loaders.arctic",
    "synthetic": "maniptrans.data.synthetic",
}


def register_loader(name: str) -> Callable[[Loader], Loader]:
    """Register a loader function under ``name`` (duplicate names raise)."""

    def deco(fn: Loader) -> Loader:
        if name in LOADERS and LOADERS[name] is not fn:
            raise ValueError(f"loader '{name}' is registered twice")
        LOADERS[name] = fn
        return fn

    return deco


def get_loader(name: str) -> Loader:
    """The loader registered as ``name`` (importing the built-in module on first use)."""
    if name not in LOADERS and name in BUILTIN:
        importlib.import_module(BUILTIN[name])
    if name not in LOADERS:
        raise KeyError(f"unknown data loader '{name}'; available: {sorted(set(BUILTIN) | set(LOADERS))}")
    return LOADERS[name]


def load_data(cfg) -> list[Sequence]:
    """Run the loader ``cfg.name`` and the preprocessing chain ``cfg.preprocess``.

    Args:
        cfg: a ``DataConfig`` node (``conf/data/<name>.yaml``).

    Returns:
        Preprocessed sequences (60 fps by default).
    """
    from maniptrans.data.preprocess import preprocess

    return preprocess(get_loader(cfg.name)(cfg), cfg.preprocess)
