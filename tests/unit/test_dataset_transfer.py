"""Shards, status records and locks, and the collection's progress and merge, on hand-made output trees."""

import json
import multiprocessing as mp
import time

import pytest

from maniptrans.dataset_transfer.collect import collect, merge_dataset, progress, progress_line, sequence_rows, watch
from maniptrans.dataset_transfer.shards import check_folder_names, read_plan, shard_names, write_plan
from maniptrans.dataset_transfer.status import State, claim, is_locked, read_status, state_of, write_status
from maniptrans.export.dexmanipnet import list_sequences, read_rollouts, write_rollouts
from tests.dexmanipnet_fixtures import make_rollout


def test_shards_partition_the_sorted_names_evenly_and_deterministically():
    names = [f"seq_{i:02d}" for i in range(10)]
    shards = [shard_names(reversed(names), 3, k) for k in range(3)]
    assert sorted(sum(shards, [])) == names  # every name in exactly one shard
    assert [len(s) for s in shards] == [4, 3, 3]
    assert shards == [shard_names(names, 3, k) for k in range(3)]  # order of the input does not matter
    with pytest.raises(ValueError, match=r"stage.shard=3: expected 0 .. stage.num_shards - 1 = 2"):
        shard_names(names, 3, 3)
    with pytest.raises(ValueError, match="stage.num_shards=0"):
        shard_names(names, 0, 0)
    with pytest.raises(ValueError, match="map to the same output folder"):
        check_folder_names(["a/b", "a:b"])


def test_plan_refuses_another_sequence_set_or_hand(tmp_path):
    entries = {n: {"category": "single_hand", "length": 60, "fps": 60.0} for n in ("a", "b")}
    write_plan(tmp_path, entries, 2, {"embodiment": "inspire"})
    plan = read_plan(tmp_path)
    assert plan["sequences"]["a"]["shard"] == 0 and plan["sequences"]["b"]["shard"] == 1
    write_plan(tmp_path, entries, 1, {"embodiment": "inspire"})  # another shard count: allowed (locks keep jobs apart)
    with pytest.raises(ValueError, match="another sequence set"):
        write_plan(tmp_path, {"a": entries["a"]}, 1, {"embodiment": "inspire"})
    with pytest.raises(ValueError, match="transfer to 'inspire', not 'shadow'"):
        write_plan(tmp_path, entries, 1, {"embodiment": "shadow"})


def _hold_lock(folder, ready, release):
    with claim(folder) as got:
        assert got
        ready.set()
        release.wait(30)


def test_a_lock_keeps_a_second_process_out_and_dies_with_its_holder(tmp_path):
    ctx = mp.get_context("spawn")
    ready, release = ctx.Event(), ctx.Event()
    holder = ctx.Process(target=_hold_lock, args=(tmp_path, ready, release))
    holder.start()
    assert ready.wait(60)
    with claim(tmp_path) as got:
        assert not got  # another live process holds it
    write_status(tmp_path, {"state": "running", "pid": holder.pid})
    assert is_locked(tmp_path) and state_of(tmp_path, read_status(tmp_path)) is State.running
    holder.kill()  # SIGKILL: the kernel releases the lock
    holder.join()
    assert not is_locked(tmp_path) and state_of(tmp_path, read_status(tmp_path)) is State.interrupted
    with claim(tmp_path) as got:
        assert got
    assert state_of(tmp_path / "nothing", None) is State.pending


def _tree(tmp_path, n_done=2):
    """A plan of four sequences: ``n_done`` done (with exports), one failed, one pending."""
    names = ["s0", "s1", "s2", "s3"]
    entries = {n: {"category": "single_hand", "length": 120, "fps": 60.0} for n in names}
    write_plan(tmp_path, entries, 2, {"embodiment": "mano", "data": "synthetic"})
    t0 = 1000.0
    for i, name in enumerate(names[:n_done]):
        folder = tmp_path / name
        export = write_rollouts(folder / "dexmanipnet", name, [make_rollout(sides=("right",))], [i == 0])
        write_status(
            folder,
            {
                "state": "done",
                "sequence": name,
                "folder": name,
                "started": t0 + 100 * i,
                "finished": t0 + 100 * i + 90,
                "wall_s": 90.0,
                "threads": 1,
                "method": "maniptrans",
                "success": i == 0,
                **{k: 1.0 + i for k in ("E_r", "E_t", "E_j", "E_ft")},
                "failure": None if i == 0 else "object",
                "failure_frame": None if i == 0 else 60,
                "retarget_only": {"success": False},
                "frames_trained": 1000,
                "object_props": [{"name": "box", "mass_kg": 0.4, "size_m": 0.25}],
                "dataset": str(export.relative_to(folder)),
            },
        )
    write_status(tmp_path / "s2", {"state": "failed", "reason": "ValueError: bad mesh", "attempts": 3})
    return names


def test_progress_counts_states_and_estimates_the_time_left(tmp_path):
    _tree(tmp_path)
    rows = sequence_rows(tmp_path, read_plan(tmp_path))
    p = progress(rows)
    assert (p["done"], p["failed"], p["pending"], p["left"]) == (2, 1, 1, 1)
    assert p["sequences_per_hour"] == pytest.approx(2 / (190 / 3600))  # two finished in the 190 s span
    assert p["eta_s"] == pytest.approx(95.0)  # one left at that rate
    assert "done 2 · failed 1 · running 0 · interrupted 0 · pending 1 of 4" in progress_line(p)
    assert "rerun" not in progress_line(p)
    stranded = progress([*rows, {"state": "interrupted"}])
    assert stranded["left"] == 2 and "rerun the sweep to resume them" in progress_line(stranded)


def test_collect_merges_the_done_exports_once_and_summarises(tmp_path):
    _tree(tmp_path)
    result = collect(tmp_path)
    assert result["dataset"]["merged"] == ["s0_rh", "s1_rh"] and list_sequences(tmp_path / "dexmanipnet") == [
        "s0_rh",
        "s1_rh",
    ]
    assert len(read_rollouts(tmp_path / "dexmanipnet", which="all")) == 2
    again = merge_dataset(tmp_path, sequence_rows(tmp_path, read_plan(tmp_path)))
    assert again["merged"] == []  # the same records: nothing copied again
    summary = (tmp_path / "summary.md").read_text()
    assert "| single_hand | 2 | 50.0 | 0.0 | 1.00 | 1.00 | 1.00 | 1.00 |" in summary
    assert "| object termination | 1 |" in summary and "| ValueError | 1 |" in summary
    assert "| 20-35 cm | 2 | 50.0 | 0.0 |" in summary and "| 0.3-0.6 | 2 | 50.0 | 0.0 |" in summary
    assert "- s3 (shard 1): pending" in summary and "s2: failed after 3 attempts: ValueError: bad mesh" in summary
    lines = (tmp_path / "leaderboard.csv").read_text().splitlines()
    assert len(lines) == 5 and lines[1].startswith("s0,single_hand,done,120,True")


def test_watch_returns_once_nothing_is_left(tmp_path):
    names = _tree(tmp_path, n_done=2)
    write_status(tmp_path / names[3], {**json.loads((tmp_path / "s1" / "status.json").read_text()), "folder": "s3"})
    printed = []
    start = time.monotonic()
    result = watch(tmp_path, every_s=60, stream=printed.append)
    assert time.monotonic() - start < 30 and result["progress"]["left"] == 0 and len(printed) == 1
