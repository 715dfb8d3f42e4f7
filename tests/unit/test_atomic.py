"""Temporary names: unique per process and call, recognised by the cleanup and the loaders' folder scans."""

import os
from pathlib import Path

from maniptrans.atomic import is_temp, temp_path
from maniptrans.data.loaders.files import select_files
from maniptrans.export.manifest import remove_stale_temp


def test_temp_names_are_unique_hidden_and_recognised(tmp_path):
    target = tmp_path / "ckpt_000010.pt"
    names = {temp_path(target) for _ in range(50)}
    assert len(names) == 50  # two writers of one file (threads, or runs sharing a folder) never collide
    one = next(iter(names))
    assert one.parent == tmp_path and one.name.startswith(".") and f".{os.getpid()}." in one.name
    assert is_temp(one) and not is_temp(target)
    kept = temp_path(tmp_path / "clip.npz", keep_suffix=True)
    assert kept.suffix == ".npz" and is_temp(kept)  # writers that pick the format by extension still can
    assert is_temp(Path("old.json.tmp"))  # the names earlier versions left behind


def test_half_written_files_are_skipped_and_cleaned(tmp_path):
    (tmp_path / "a.npz").write_bytes(b"x")
    half = temp_path(tmp_path / "b.npz", keep_suffix=True)
    half.write_bytes(b"half")
    assert [f.name for f in select_files(str(tmp_path), [], ["*.npz"], "data.path")] == ["a.npz"]
    stale = temp_path(tmp_path / "manifest.json")
    stale.write_text("{")
    assert sorted(remove_stale_temp(tmp_path)) == sorted([half, stale]) and not stale.exists()
    assert [f.name for f in tmp_path.iterdir()] == ["a.npz"]
