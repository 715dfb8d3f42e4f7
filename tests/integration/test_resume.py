"""Resume continues a run in place: a residual run killed three times with SIGKILL at random points, resumed with
``stage.resume=<run dir>`` ends at the same frame count as an uninterrupted one, with one consistent TensorBoard
log; a changed config is refused; a finished run is not extended."""

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

FRAMES_PER_BATCH = 16 * 16
ITERATIONS = 30
ROOT = Path(__file__).resolve().parents[2]
#: a residual run on the bundled MANO imitator, one synthetic single-hand clip, tiny batches
ARGS = [
    "stage=residual",
    "embodiment=mano",
    f"stage.imitator_ckpt.right={ROOT / 'embodiments' / 'mano' / 'imitator_right.pt'}",
    "stage.early_stop=false",
    "data=synthetic",
    "data.num_sequences=1",
    "data.seconds=2.0",
    "stage.env.num_envs=16",
    "algo.horizon=16",
    "algo.minibatch_size=128",
    f"stage.total_frames={FRAMES_PER_BATCH * ITERATIONS}",
    "stage.checkpoint_every=1",
    "stage.eval_initial=false",
    "sim.threads=1",
    "logger.progress=false",
]


def start(run_dir: Path, *extra: str, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "HYDRA_FULL_ERROR": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", "maniptrans", *ARGS, *extra]
    return subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def scalar_steps(tb_dir: Path, tag: str) -> list[int]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(tb_dir), purge_orphaned_data=True)
    acc.Reload()
    return [e.step for e in acc.Scalars(tag)]


def test_sigkill_three_times_then_resume_in_place(tmp_path):
    rng = random.Random(7)
    run_dir = tmp_path / "run"
    proc = start(run_dir, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    for kill in range(3):
        deadline = time.time() + 600
        ckpts = run_dir / "checkpoints"
        # wait for this attempt's first new checkpoint, then kill at a random point after it
        before = len(list(ckpts.glob("ckpt_*.pt"))) if ckpts.is_dir() else 0
        while (not ckpts.is_dir() or len(list(ckpts.glob("ckpt_*.pt"))) <= before) and proc.poll() is None:
            assert time.time() < deadline, "no checkpoint written"
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 0.6))
        assert proc.poll() is None, f"finished before kill {kill + 1}: lower the per-iteration speed assumptions"
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        proc = start(run_dir, f"stage.resume={run_dir}", cwd=tmp_path)
    out, _ = proc.communicate(timeout=900)
    assert proc.returncode == 0, out.decode()[-3000:]
    result = json.loads((run_dir / "result.json").read_text())
    assert result["frames"] == FRAMES_PER_BATCH * ITERATIONS and result["iterations"] == ITERATIONS
    assert not list((tmp_path / "outputs").glob("*/*")) if (tmp_path / "outputs").exists() else True  # in place
    steps = scalar_steps(run_dir / "tensorboard", "train/reward")
    assert steps == [FRAMES_PER_BATCH * (k + 1) for k in range(ITERATIONS)], steps  # once each, in order
    assert len(list((run_dir / "tensorboard").glob("events.*"))) == 4  # one file per attempt, one log

    # a finished run is not extended by a stray batch
    again = start(run_dir, f"stage.resume={run_dir}", cwd=tmp_path)
    out, _ = again.communicate(timeout=900)
    assert again.returncode == 0, out.decode()[-3000:]
    assert json.loads((run_dir / "result.json").read_text())["frames"] == FRAMES_PER_BATCH * ITERATIONS

    # anything but the budget changed: refused, with the key named
    changed = start(run_dir, f"stage.resume={run_dir}", "algo.lr=0.001", cwd=tmp_path)
    out, _ = changed.communicate(timeout=900)
    assert changed.returncode != 0 and "algo.lr: 0.0005 -> 0.001" in out.decode(), out.decode()[-3000:]


def test_truncated_latest_checkpoint_falls_back_to_the_previous(tmp_path):
    run_dir = tmp_path / "run"
    first = start(run_dir, f"hydra.run.dir={run_dir}", f"stage.total_frames={FRAMES_PER_BATCH * 4}", cwd=tmp_path)
    out, _ = first.communicate(timeout=900)
    assert first.returncode == 0, out.decode()[-3000:]
    latest = sorted((run_dir / "checkpoints").glob("ckpt_*.pt"))[-1]
    latest.write_bytes(latest.read_bytes()[:1000])
    resumed = start(run_dir, f"stage.resume={run_dir}", f"stage.total_frames={FRAMES_PER_BATCH * 6}", cwd=tmp_path)
    out, _ = resumed.communicate(timeout=900)
    text = out.decode()
    assert resumed.returncode == 0, text[-3000:]
    assert f"checkpoint {latest} is unreadable" in text and "falling back to the previous one" in text
    assert json.loads((run_dir / "result.json").read_text())["frames"] == FRAMES_PER_BATCH * 6


def test_resume_last_finds_the_newest_run_of_that_stage_and_hand(tmp_path, monkeypatch):
    from maniptrans.resume import resume_overrides

    monkeypatch.chdir(tmp_path)  # outside the checkout: ./outputs
    for name, age in (
        ("10-00-00_imitator_mano_h-1", 20),
        ("11-00-00_imitator_mano_h-2", 10),
        ("12_residual_mano_h-3", 0),
    ):
        d = tmp_path / "outputs" / "2026-12-16" / name
        (d / "checkpoints").mkdir(parents=True)
        (d / "resolved_config.yaml").write_text("seed: 0\n")
        os.utime(d / "resolved_config.yaml", (time.time() - age, time.time() - age))
    want = tmp_path / "outputs" / "2026-12-16" / "11-00-00_imitator_mano_h-2"
    got = resume_overrides(["stage=imitator", "embodiment=mano", "stage.resume=last", "hydra.run.dir=elsewhere"])
    assert got == ["stage=imitator", "embodiment=mano", f"stage.resume={want}", f"hydra.run.dir={want}"]
    # a run directory given before the request (as the transfer suite's commands do) is replaced too
    got = resume_overrides(["hydra.run.dir=elsewhere", "stage=imitator", "embodiment=mano", "stage.resume=last"])
    assert got == ["stage=imitator", "embodiment=mano", f"stage.resume={want}", f"hydra.run.dir={want}"]
    assert resume_overrides(["stage=imitator"]) == ["stage=imitator"]
    import pytest

    with pytest.raises(SystemExit, match="no run of stage 'imitator' on 'shadow'"):
        resume_overrides(["stage=imitator", "embodiment=shadow", "stage.resume=last"])
    with pytest.raises(SystemExit, match="is not a run directory"):
        resume_overrides([f"stage.resume={tmp_path}"])
