"""Deterministic shards of a sequence set, and the plan that records them for every job and for ``stage=collect``."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from maniptrans.export.dexmanipnet import safe_id
from maniptrans.export.manifest import atomic_write_json, read_json

PLAN_FILE = "plan.json"
PLAN_FORMAT = "maniptrans-transfer-plan"


def shard_names(names: Iterable[str], num_shards: int, shard: int) -> list[str]:
    """The names of shard ``shard``: the sorted names, round robin over ``num_shards`` shards.

    The split depends only on the set of names, so every job of a sweep computes the same one, and the shards
    differ in size by at most one.

    Raises:
        ValueError: ``num_shards`` < 1 or ``shard`` outside ``0 .. num_shards - 1`` (the message names the keys).
    """
    if num_shards < 1:
        raise ValueError(f"stage.num_shards={num_shards}: expected at least 1")
    if not 0 <= shard < num_shards:
        raise ValueError(f"stage.shard={shard}: expected 0 .. stage.num_shards - 1 = {num_shards - 1}")
    return sorted(set(names))[shard::num_shards]


def folder_name(sequence: str) -> str:
    """A sequence's folder in the output tree: its name made safe as the exporter's folders are."""
    return safe_id(sequence) or "-"


def check_folder_names(names: Iterable[str]) -> None:
    """Raise when two sequence names map to the same folder (two jobs would then write one folder)."""
    seen: dict[str, str] = {}
    for name in names:
        other = seen.setdefault(folder_name(name), name)
        if other != name:
            raise ValueError(f"sequences {other!r} and {name!r} map to the same output folder {folder_name(name)!r}")


def write_plan(output_dir: Path, entries: dict[str, dict[str, Any]], num_shards: int, about: dict[str, Any]) -> dict:
    """Write (or check) ``<output_dir>/plan.json``: every sequence with its shard and its ``entries`` fields.

    Every job of a sweep writes the same plan; a plan already there must list the same sequences for the same
    hand, or the output folder belongs to another transfer.

    Args:
        output_dir: the dataset transfer's folder.
        entries: ``{sequence: {"category", "length", "fps", "sides", "objects"}}`` (length in frames).
        num_shards: the sweep's shard count (a later sweep may use another: the lock keeps jobs apart).
        about: ``{"embodiment", "data", ...}`` describing the transfer.

    Raises:
        ValueError: the existing plan lists other sequences or another hand (the message says which).
    """
    path = output_dir / PLAN_FILE
    names = sorted(entries)
    shards = {n: k for k in range(num_shards) for n in shard_names(names, num_shards, k)}
    plan = {
        "format": PLAN_FORMAT,
        "version": 1,
        **about,
        "num_shards": num_shards,
        "sequences": {n: {**entries[n], "shard": shards[n], "folder": folder_name(n)} for n in names},
    }
    if path.is_file():
        old = read_plan(output_dir)
        if old.get("embodiment") != about.get("embodiment"):
            raise ValueError(
                f"{path}: this folder holds a transfer to '{old.get('embodiment')}', not '{about.get('embodiment')}';"
                " choose another stage.output_dir"
            )
        if sorted(old["sequences"]) != names:
            extra, missing = set(old["sequences"]) - set(names), set(names) - set(old["sequences"])
            raise ValueError(
                f"{path}: this folder holds a transfer of another sequence set ({len(old['sequences'])} sequences; "
                f"not in this data: {sorted(extra)[:5]}, new here: {sorted(missing)[:5]}); choose another "
                "stage.output_dir, or delete the plan to extend the set"
            )
        if old == plan:
            return plan
    atomic_write_json(path, plan)
    return plan


def read_plan(output_dir: str | Path) -> dict[str, Any]:
    """``<output_dir>/plan.json``.

    Raises:
        FileNotFoundError: no plan (the folder is not a dataset transfer's ``stage.output_dir``).
        ValueError: not a plan of this format.
    """
    path = Path(output_dir) / PLAN_FILE
    plan = read_json(path, "plan of a dataset transfer (stage=transfer with stage.output_dir writes it)")
    if plan.get("format") != PLAN_FORMAT or not isinstance(plan.get("sequences"), dict):
        raise ValueError(f"{path}: key 'format' is {plan.get('format')!r}, expected {PLAN_FORMAT!r} with 'sequences'")
    return plan
