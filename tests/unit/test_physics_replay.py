"""The benchmarks' physics recorder: its replay ends in the env's state, and it times the env's own physics."""

import time

import pytest
import torch

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from tests.benchmark_scripts import load_benchmark
from tests.sequences import fk_sequence


def test_the_recorder_times_the_physics_of_the_run_and_its_replay_matches():
    replay = load_benchmark("physics_replay")
    seq = fk_sequence(("right",), T=30, with_object=True)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="residual", num_envs=4), SimConfig())
    td = env.reset()
    batch = env.backend.batch
    g = torch.Generator().manual_seed(0)
    with replay.PhysicsRecorder(env.backend) as recorder:
        t = time.perf_counter()
        for _ in range(14):  # terminations fire from the task's check_after (8 steps) on
            td["action"] = torch.rand(4, env.action_dim, generator=g) * 4 - 2  # large: some envs reset
            _, td = env.step_and_maybe_reset(td)
        wall = time.perf_counter() - t
    assert env.backend.batch is batch  # the timing proxy is gone
    assert recorder.steps == 14 and any(entry[0] == "reset" for entry in recorder.log)
    assert 0 < recorder.physics_s < wall
    seconds = replay.replay_seconds(env.scene.model, recorder, 1, env.backend.qpos.numpy())  # raises on a mismatch
    assert seconds > 0


def test_a_replay_caught_up_block_by_block_follows_the_env_and_refuses_another_trajectory():
    replay = load_benchmark("physics_replay")
    seq = fk_sequence(("right",), T=30, with_object=True)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="residual", num_envs=4), SimConfig())
    td = env.reset()
    g = torch.Generator().manual_seed(1)
    with replay.PhysicsRecorder(env.backend) as recorder:
        replayer = replay.Replayer(env.scene.model, recorder, 1)
        for _ in range(3):  # blocks of 5 steps, the replay catching up after each
            for _ in range(5):
                td["action"] = torch.rand(4, env.action_dim, generator=g) * 4 - 2
                _, td = env.step_and_maybe_reset(td)
            assert replayer.catch_up() > 0
            replayer.check(env.backend.qpos.numpy())  # the same state after every block
    assert replayer.done == len(recorder.log) and any(entry[0] == "reset" for entry in recorder.log)
    assert replayer.catch_up() == pytest.approx(0.0, abs=1e-3)  # nothing new to replay
    other = env.backend.qpos.numpy().copy()
    other[0, 0] += 1e-9
    with pytest.raises(RuntimeError, match="did not reproduce"):
        replayer.check(other)
