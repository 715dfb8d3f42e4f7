"""The benchmarks' physics recorder: its replay ends in the env's state, and it times the env's own physics."""

import time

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
