"""Selecting the files a loader reads: a file, or a folder filtered by names/glob patterns."""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Iterable
from pathlib import Path

from maniptrans.atomic import is_temp


def select_files(path: str | None, patterns: Iterable[str], suffixes: Iterable[str], key: str) -> list[Path]:
    """Files to load, sorted.

    Args:
        path: a file, or a folder searched recursively for ``suffixes`` (globs such as ``"*.npy"``).
        patterns: names or glob patterns matched against file stems (or relative paths); empty keeps all.
        suffixes: glob patterns of the files of this format.
        key: the config key holding ``path``, named in errors.

    Raises:
        FileNotFoundError: ``path`` missing, or nothing matched (the message names the path and patterns).
    """
    if not path:
        raise FileNotFoundError(f"'{key}' is not set; point it at a file or a folder")
    root = Path(path).expanduser()
    if not root.exists():
        raise FileNotFoundError(f"'{key}': {root} does not exist")
    if root.is_file():
        return [root]
    files = sorted({f for s in suffixes for f in root.rglob(s) if not is_temp(f)})  # skip half-written files
    patterns = list(patterns)
    if patterns:
        files = [
            f
            for f in files
            if any(fnmatch.fnmatch(f.stem, p) or fnmatch.fnmatch(str(f.relative_to(root)), p) for p in patterns)
        ]
    if not files:
        raise FileNotFoundError(
            f"'{key}': no {'/'.join(suffixes)} files in {root}" + (f" matching {patterns}" if patterns else "")
        )
    return files


def find_sequence_files(
    path: str | Path,
    patterns: Iterable[str] | None,
    dataset: str,
    layout: str,
    list_folder: Callable[[Path], list[Path]],
    names: Callable[[Path], list[str]],
) -> list[Path]:
    """Sequence files of a dataset: ``path`` itself when it is a file, else ``list_folder(path)``, filtered.

    Args:
        path: a sequence file or a dataset folder.
        patterns: names or glob patterns (see :func:`maniptrans.data.mano_model.sequence_selected`); empty keeps all.
        dataset: dataset name, for messages.
        layout: the expected layout, for messages (e.g. ``s<k>/<object>_<intent>_<n>.npz``).
        list_folder: ``folder -> candidate files`` (sorted).
        names: ``file -> the sequence names it may be selected by``.

    Raises:
        FileNotFoundError: ``path`` does not exist or holds no (matching) sequence.
    """
    from maniptrans.data.mano_model import sequence_selected

    root = Path(path).expanduser()
    if not root.exists():
        raise FileNotFoundError(f"{dataset} path {root} does not exist (data.path)")
    files = [root] if root.is_file() else list_folder(root)
    files = [f for f in files if any(sequence_selected(n, patterns) for n in names(f))]
    if not files:
        raise FileNotFoundError(
            f"no {dataset} sequence ({layout}) under {root}" + (f" matching {list(patterns)}" if patterns else "")
        )
    return files
