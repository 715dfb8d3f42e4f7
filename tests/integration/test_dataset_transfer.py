"""Dataset-scale transfer on real Hydra launchers: a 3-shard sweep over 6 tiny synthetic sequences with joblib,
one job SIGKILLed midway, rerun (nothing done is redone, the killed sequence resumes and completes) and collected
into one DexManipNet dataset that reads back whole; the same sweep through submitit's local executor, and (slow,
with the ``ray`` extra) through the Ray launcher on a local Ray instance."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from maniptrans.dataset_transfer.status import is_locked
from maniptrans.export.dexmanipnet import list_sequences, read_rollouts
from tests.integration.test_cli import run_app

SEQUENCES = 6
#: 3 shards over 6 one-second synthetic clips, tiny iterations, a checkpoint after every one
SWEEP = [
    "-m",
    "embodiment=mano",  # the fastest hand
    "data=synthetic",
    f"data.num_sequences={SEQUENCES}",
    "data.seconds=1.0",
    "stage.num_shards=3",
    "stage.shard=range(3)",
    "stage.env.num_envs=16",
    "algo.horizon=16",
    "algo.minibatch_size=128",
    "stage.checkpoint_every=1",
    "stage.early_stop=false",
    "stage.eval_every=null",
    "stage.eval_initial=false",
    "stage.outputs=[table,export]",
    "logger.progress=false",
]


KILLED_RUN_FRAMES = 24 * 256  # 24 iterations: long enough to be killed mid-training
FRAMES = 8 * 256


def sweep_args(out: Path, sweep_dir: Path, launcher: str, frames: int = FRAMES) -> list[str]:
    return [
        *SWEEP,
        f"stage.total_frames={frames}",
        f"stage.output_dir={out}",
        f"hydra/launcher={launcher}",
        f"hydra.sweep.dir={sweep_dir}",
    ]


def records(out: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in out.glob("*/status.json")}


def collect_and_check(out: Path, cwd: Path) -> list[dict]:
    """``stage=collect``: the merged dataset holds every sequence, each readable; one leaderboard row each."""
    proc = run_app(["stage=collect", f"stage.output_dir={out}", f"hydra.run.dir={cwd / 'collect'}"], cwd=cwd)
    assert f"done {SEQUENCES} · failed 0 · running 0 · interrupted 0 · pending 0 of {SEQUENCES}" in proc.stdout
    names = list_sequences(out / "dexmanipnet")
    assert len(names) == SEQUENCES
    for name in names:
        stored = read_rollouts(out / "dexmanipnet", name, which="all")
        assert stored and all(s.rollout.num_frames > 0 for s in stored), name
    with open(out / "leaderboard.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == SEQUENCES and {r["state"] for r in rows} == {"done"}
    summary = (out / "summary.md").read_text()
    assert "| single_hand | 6 |" in summary and "Nothing: every planned sequence has finished." in summary
    assert (out / "error_cdf.png").stat().st_size > 1000 and (out / "sr_by_category.png").stat().st_size > 1000
    return rows


def test_joblib_sweep_killed_midway_resumes_and_collects(tmp_path):
    out = tmp_path / "transfer"
    env = {**os.environ, "HYDRA_FULL_ERROR": "1"}
    cmd = [sys.executable, "-m", "maniptrans", *sweep_args(out, tmp_path / "sweep1", "local", KILLED_RUN_FRAMES)]
    first = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    victim, deadline = None, time.monotonic() + 900  # a hang guard
    while victim is None:
        for name, rec in records(out).items():
            if rec["state"] == "running" and list((out / name / "checkpoints").glob("ckpt_*.pt")):
                os.kill(rec["pid"], signal.SIGKILL)  # the job, mid-training (a checkpoint is on disk)
                victim = name
                break
        assert first.poll() is None, "the sweep ended before a job could be killed:\n" + first.stdout.read().decode()
        assert time.monotonic() < deadline, "no sequence started training"
        time.sleep(0.05)
    first.communicate(timeout=900)  # joblib reports the lost worker; the sweep stops
    before = records(out)
    assert before[victim]["state"] == "running" and not is_locked(out / victim)  # interrupted: nobody holds it
    done_before = {n: r["finished"] for n, r in before.items() if r["state"] == "done"}

    proc = run_app(sweep_args(out, tmp_path / "sweep2", "local", KILLED_RUN_FRAMES), cwd=tmp_path, timeout=900)
    after = records(out)
    assert len(after) == SEQUENCES and {r["state"] for r in after.values()} == {"done"}, proc.stdout[-3000:]
    for name, finished in done_before.items():  # nothing that was done is redone
        assert after[name]["finished"] == finished and after[name]["attempts"] == 1, name
    killed = after[victim]
    assert killed["attempts"] == 2 and killed["resumed_from_frames"] > 0  # resumed from its checkpoint
    assert killed["frames_trained"] == KILLED_RUN_FRAMES
    assert len({r["shard"] for r in after.values()}) == 3

    rows = collect_and_check(out, tmp_path)
    assert {r["sequence"] for r in rows} == set(after)


def test_submitit_local_sweep_transfers_and_collects(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher", reason="needs the cluster extra")
    out = tmp_path / "transfer"
    # submitit's local executor starts every job at once with no core limit: one thread each
    run_app([*sweep_args(out, tmp_path / "sweep", "submitit_cpu"), "sim.threads=1"], cwd=tmp_path, timeout=900)
    after = records(out)
    assert len(after) == SEQUENCES and {r["state"] for r in after.values()} == {"done"}
    collect_and_check(out, tmp_path)


@pytest.mark.slow
def test_ray_sweep_on_a_local_ray_instance_transfers_and_collects(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_ray_launcher", reason="needs the ray extra (pip install -e '.[ray]')")
    out = tmp_path / "transfer"
    run_app(
        sweep_args(out, tmp_path / "sweep", "ray_cluster"),
        cwd=tmp_path,
        timeout=1200,
    )
    after = records(out)
    assert len(after) == SEQUENCES and {r["state"] for r in after.values()} == {"done"}
    collect_and_check(out, tmp_path)
