"""Never half-written, never shared: temporary names unique per process and per call, renamed into place."""

from __future__ import annotations

import os
import secrets
from pathlib import Path

#: every temporary name ends with this (before the kept suffix, if any), so stale ones can be found and removed
TMP_MARK = ".tmp"


def temp_path(path: str | Path, keep_suffix: bool = False) -> Path:
    """A temporary sibling of ``path``, unique to this process and call: ``.<name>.<pid>.<hex>.tmp``.

    Two processes (or threads) writing the same file never write the same temporary file; the rename that
    follows is atomic on one file system. The leading dot hides it from folder scans.

    Args:
        path: the final file.
        keep_suffix: end the name with ``path``'s suffix too (``...tmp.npz``), for writers that pick the format
            from the extension (trimesh, image and video writers, ``np.savez``).
    """
    path = Path(path)
    name = f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}{TMP_MARK}"
    return path.with_name(name + (path.suffix if keep_suffix else ""))


def is_temp(path: str | Path) -> bool:
    """Whether ``path`` is a temporary name of :func:`temp_path` (or an older ``<name>.tmp``)."""
    name = Path(path).name
    return name.endswith(TMP_MARK) or (name.startswith(".") and f"{TMP_MARK}." in name)
