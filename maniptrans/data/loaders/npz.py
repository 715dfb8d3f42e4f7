"""Loader ``npz``: sequences in the project's own format (a file, or every ``*.npz`` in a folder)."""

from __future__ import annotations

from maniptrans.config import NpzDataConfig
from maniptrans.data.loaders.files import select_files
from maniptrans.data.npz import load_sequence
from maniptrans.data.schema import Sequence


def load_npz(cfg: NpzDataConfig) -> list[Sequence]:
    """Load ``cfg.path`` (file or folder), filtered by ``cfg.sequences`` (names or globs of file stems)."""
    return [load_sequence(p) for p in select_files(cfg.path, cfg.sequences, ("*.npz",), "data.path")]
