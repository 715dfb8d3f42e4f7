"""Atomic file writes and the export manifest: which sequences of a dataset are complete.

``<root>/manifest.json`` maps each sequence folder (``<id>_<side>``) to a short summary. A folder is complete
only when it is listed there; the writer removes the entry before rewriting a folder and adds it after both of
the folder's files are in place, so a run killed at any point leaves every listed folder whole. Updates are
read-modify-write under an exclusive lock on ``<root>/.manifest.json.lock`` (POSIX ``flock``), so jobs of one
Hydra multirun may share a root.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from maniptrans.atomic import is_temp, temp_path

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: no locking, one writer per root
    fcntl = None

FORMAT = "maniptrans-dexmanipnet"
FORMAT_VERSION = 1
MANIFEST = "manifest.json"


def atomic_write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as indented JSON to a temporary name unique to this writer, flush it, then rename it."""
    path = Path(path)
    tmp = temp_path(path)
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=2, default=str)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return path


def read_json(path: str | Path, what: str) -> dict[str, Any]:
    """A JSON object from ``path``.

    Raises:
        FileNotFoundError: the file is missing (the message says what it should hold).
        ValueError: it is not valid JSON or not an object.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: file not found (expected the {what})")
    try:
        obj = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON ({e}); expected the {what}") from e
    if not isinstance(obj, dict):
        raise ValueError(f"{path}: expected a JSON object (the {what}), got {type(obj).__name__}")
    return obj


def empty_manifest() -> dict[str, Any]:
    """A manifest listing no sequence."""
    return {"format": FORMAT, "format_version": FORMAT_VERSION, "sequences": {}}


def read_manifest(root: str | Path) -> dict[str, Any]:
    """``<root>/manifest.json``, or an empty manifest when the file does not exist yet.

    Raises:
        ValueError: the file exists but is not a manifest of this format (the message names file and key).
    """
    path = Path(root) / MANIFEST
    if not path.exists():
        return empty_manifest()
    manifest = read_json(path, "export manifest")
    if manifest.get("format") != FORMAT:
        raise ValueError(f"{path}: key 'format' is {manifest.get('format')!r}, expected {FORMAT!r}")
    if not isinstance(manifest.get("sequences"), dict):
        raise ValueError(f"{path}: key 'sequences' missing or not an object")
    return manifest


@contextlib.contextmanager
def _locked(root: Path) -> Iterator[None]:
    lock = root / f".{MANIFEST}.lock"
    with open(lock, "a") as f:
        if fcntl is not None:
            fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            if fcntl is not None:
                fcntl.flock(f, fcntl.LOCK_UN)


def update_manifest(root: str | Path, change: Callable[[dict[str, dict[str, Any]]], None]) -> dict[str, Any]:
    """Apply ``change`` to the manifest's ``sequences`` mapping (in place) and write it back atomically."""
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    with _locked(root):
        manifest = read_manifest(root)
        change(manifest["sequences"])
        atomic_write_json(root / MANIFEST, manifest)
    return manifest


def mark_complete(root: str | Path, sequence_dir: str, entry: dict[str, Any]) -> None:
    """List ``sequence_dir`` as complete, with ``entry`` (counts, frames, filter) as its summary."""
    update_manifest(root, lambda seqs: seqs.__setitem__(sequence_dir, dict(entry)))


def mark_incomplete(root: str | Path, sequence_dir: str) -> None:
    """Remove ``sequence_dir`` from the manifest (before its files are rewritten)."""
    update_manifest(root, lambda seqs: seqs.pop(sequence_dir, None))


def completed(root: str | Path) -> dict[str, dict[str, Any]]:
    """The complete sequence folders of ``root`` and their summaries (empty when there is no manifest)."""
    return dict(read_manifest(root)["sequences"])


def remove_stale_temp(root: str | Path) -> list[Path]:
    """Delete temporary files left by a killed run (:func:`maniptrans.atomic.is_temp` names in ``root`` and its
    sequence folders).

    Returns:
        The paths removed.
    """
    root = Path(root)
    found = [p for p in [*root.glob("*"), *root.glob("sequences/*/*")] if p.is_file() and is_temp(p)]
    for p in found:
        p.unlink(missing_ok=True)
    return found
