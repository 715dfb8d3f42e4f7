"""Data loaders: functions ``(cfg) -> list[Sequence]`` at the source's native rate (not preprocessed).

A source's YAML (``conf/data/<name>.yaml``) names its loader in ``loader`` (``module.function``); the built-in
schemas carry their own. :func:`load_data` runs it and the preprocessing chain.
"""

from __future__ import annotations

from collections.abc import Callable

from maniptrans.data.schema import Sequence

Loader = Callable[..., list[Sequence]]


def get_loader(cfg) -> Loader:
    """The loader function a data config (a node or a schema object) names in ``loader``.

    Raises:
        ValueError: ``data.loader`` is missing or does not import (the message names the key).
    """
    from omegaconf import OmegaConf

    from maniptrans.config import import_target

    def field(key: str):
        return OmegaConf.select(cfg, key) if OmegaConf.is_config(cfg) else getattr(cfg, key, None)

    target = field("loader")
    if not target:
        raise ValueError(
            f"data.loader: missing for data '{field('name')}': its conf/data YAML names the loader "
            "function as module.function, e.g. loader: maniptrans.data.loaders.npz.load_npz"
        )
    return import_target(target, "data.loader")


def load_raw(cfg) -> list[Sequence]:
    """Run the loader ``cfg.loader`` alone: the sequences at the source's native rate, not preprocessed."""
    return get_loader(cfg)(cfg)


def load_data(cfg) -> list[Sequence]:
    """Run the loader ``cfg.loader`` and the preprocessing chain ``cfg.preprocess``.

    Args:
        cfg: a ``DataConfig`` node (``conf/data/<name>.yaml``).

    Returns:
        Preprocessed sequences (60 fps by default).
    """
    from maniptrans.data.preprocess import preprocess

    return preprocess(load_raw(cfg), cfg.preprocess)
