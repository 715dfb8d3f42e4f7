"""collector.torch_threads: torch's threads while collecting, all of them for the PPO update."""

from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import CollectorConfig, EnvConfig, ImitatorStageConfig, LoggerConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.ppo import PPO
from maniptrans.rl.train import CollectionThreads, TrainingRun, build_imitator_policy, train
from tests.sequences import fk_sequence
from tests.tiny_training import tiny_algo


@pytest.fixture
def two_threads():
    before = torch.get_num_threads()
    torch.set_num_threads(2)
    yield
    torch.set_num_threads(before)


def test_collecting_switches_the_threads_and_back(two_threads):
    threads = CollectionThreads(1)
    with threads.collecting():
        assert torch.get_num_threads() == 1
    assert torch.get_num_threads() == 2
    seen = [torch.get_num_threads() for _ in threads.batches(iter(range(3)))]  # the loop body: the update's
    assert seen == [2, 2, 2]


@pytest.mark.parametrize("kwargs", [{"collect_threads": None}, {"collect_threads": 1, "enabled": False}])
def test_unset_or_overlapped_leaves_the_threads_alone(two_threads, kwargs):
    threads = CollectionThreads(**kwargs)
    with threads.collecting():
        assert torch.get_num_threads() == 2


def _threads_seen(
    tmp_path: Path, monkeypatch, collector: CollectorConfig, fail_at_step: int | None = None
) -> tuple[set[int], set[int]]:
    """Train three tiny iterations; the torch thread counts seen by the env's steps and by the PPO updates (the
    env's step raises at step ``fail_at_step`` when given)."""
    emb = load_embodiment("mano")
    seq, init = fk_sequence(("right",), T=30, return_init=True)
    env = TrackingEnv(
        emb, [seq], OmegaConf.structured(EnvConfig(num_envs=8)), OmegaConf.structured(SimConfig()), ["right"], [init]
    )
    algo = tiny_algo()
    policy = build_imitator_policy(env, algo.network)
    in_steps, in_updates = set(), set()
    step = env._step

    def counted_step(td):
        in_steps.add(torch.get_num_threads())
        if counted_step.calls == fail_at_step:
            raise RuntimeError("physics broke")
        counted_step.calls += 1
        return step(td)

    counted_step.calls = 0

    env._step = counted_step
    update = PPO.update

    def counted_update(self, *args, **kwargs):
        in_updates.add(torch.get_num_threads())
        return update(self, *args, **kwargs)

    monkeypatch.setattr(PPO, "update", counted_update)
    stage = OmegaConf.structured(ImitatorStageConfig(total_frames=8 * 8 * 3, checkpoint_every=10))
    run = TrainingRun(
        env,
        policy,
        algo,
        OmegaConf.structured(collector),
        OmegaConf.structured(LoggerConfig(progress=False)),
        stage,
        tmp_path,
        {"task": "imitator", "embodiment": "mano", "side": "right"},
    )
    train(run)
    return in_steps, in_updates


def test_training_collects_on_one_thread_and_updates_on_all(tmp_path, monkeypatch, two_threads):
    in_steps, in_updates = _threads_seen(tmp_path, monkeypatch, CollectorConfig())
    assert in_steps == {1} and in_updates == {2}
    assert torch.get_num_threads() == 2  # restored when training ends


def test_null_keeps_torch_s_setting_for_both(tmp_path, monkeypatch, two_threads):
    in_steps, in_updates = _threads_seen(tmp_path, monkeypatch, CollectorConfig(torch_threads=None))
    assert in_steps == {2} and in_updates == {2}


def test_a_failing_collection_gives_the_threads_back(tmp_path, monkeypatch, two_threads):
    with pytest.raises(RuntimeError, match="physics broke"):
        _threads_seen(tmp_path, monkeypatch, CollectorConfig(), fail_at_step=20)  # in the second batch
    assert torch.get_num_threads() == 2
