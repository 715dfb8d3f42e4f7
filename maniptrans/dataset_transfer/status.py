"""Per-sequence status records and locks of a dataset transfer.

``<folder>/status.json`` says ``running`` (with host, pid and start time), ``done`` (with the metrics, the
checkpoint and the export) or ``failed`` (with the reason); it is written to a temporary name and renamed, so a
reader never sees half a record. ``<folder>/.lock`` is held with POSIX ``flock`` by the job that transfers the
sequence: the operating system releases it when that process dies (SIGKILL, a lost node's NFS lease), so a
``running`` record whose lock is free was interrupted, and two live jobs never write the same folder.
"""

from __future__ import annotations

import contextlib
import enum
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from maniptrans.export.manifest import atomic_write_json, read_json

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: no locks, one job per output folder
    fcntl = None

STATUS_FILE = "status.json"
LOCK_FILE = ".lock"


class State(enum.StrEnum):
    """What a status record (or its absence) says about a sequence."""

    pending = "pending"  # no record: no job has started it
    running = "running"  # a live job holds its lock
    interrupted = "interrupted"  # a ``running`` record whose job died: the next run redoes (resumes) it
    done = "done"
    failed = "failed"


def read_status(folder: str | Path) -> dict[str, Any] | None:
    """The status record of a sequence folder, or None when there is none yet."""
    path = Path(folder) / STATUS_FILE
    return read_json(path, "status record of a transferred sequence") if path.is_file() else None


def write_status(folder: str | Path, record: dict[str, Any]) -> None:
    """Write ``record`` as ``<folder>/status.json``, atomically."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    atomic_write_json(Path(folder) / STATUS_FILE, record)


@contextlib.contextmanager
def claim(folder: str | Path) -> Iterator[bool]:
    """Hold the folder's lock for the ``with`` block: yields True when this process got it, False when another
    live process holds it (the block must then leave the folder alone)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / LOCK_FILE, "a") as f:
        if fcntl is None:  # pragma: no cover
            yield True
            return
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        try:
            yield True
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def is_locked(folder: str | Path) -> bool:
    """Whether a live process holds the folder's lock (a probe: takes and releases it when free)."""
    if not (Path(folder) / LOCK_FILE).is_file():
        return False
    with claim(folder) as got:
        return not got


def state_of(folder: str | Path, record: dict[str, Any] | None) -> State:
    """The sequence's :class:`State` from its record and its lock."""
    if record is None:
        return State.running if is_locked(folder) else State.pending
    state = State(record["state"])
    if state is State.running and not is_locked(folder):
        return State.interrupted
    return state


def job_identity() -> dict[str, Any]:
    """Where this job runs: host, pid, and the scheduler's job id where there is one (SLURM, Ray)."""
    import socket

    ident: dict[str, Any] = {"host": socket.gethostname(), "pid": os.getpid()}
    if os.environ.get("SLURM_JOB_ID"):
        ident["slurm_job"] = os.environ["SLURM_JOB_ID"] + (
            f"_{os.environ['SLURM_ARRAY_TASK_ID']}" if os.environ.get("SLURM_ARRAY_TASK_ID") else ""
        )
    return ident
