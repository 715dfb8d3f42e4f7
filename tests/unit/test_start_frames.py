"""Start frames of training episodes: the paper's uniform RSI by default, and starts biased to just before recent
training failures (``stage.env.start_failure_share``)."""

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.start_frames import StartFrames
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence


def test_uniform_starts_are_the_papers_draw():
    lengths = torch.tensor([100, 300])
    seq = torch.tensor([0, 1, 1, 0] * 50)
    starts = StartFrames(lengths, 0.98)
    t = starts.sample(seq, torch.Generator().manual_seed(4))
    g = torch.Generator().manual_seed(4)
    expected = (torch.rand(len(seq), generator=g) * 0.98 * (lengths[seq] - 1)).long()
    assert torch.equal(t, expected)
    starts.record(seq[:3], torch.tensor([50, 60, 70]))  # unbiased: nothing is kept
    assert float(starts.failures.sum()) == 0.0


def test_biased_starts_lie_in_the_window_before_recorded_failures():
    starts = StartFrames(torch.tensor([200, 200]), 0.98, failure_share=1.0, window=(10, 40))
    starts.record(torch.tensor([0, 0, 0]), torch.tensor([150, 150, 150]))
    g = torch.Generator().manual_seed(0)
    t = starts.sample(torch.zeros(500, dtype=torch.long), g)
    assert int(t.min()) >= 110 and int(t.max()) <= 140
    # sequence 1 has no failures yet: its starts stay uniform over the clip
    t1 = starts.sample(torch.ones(500, dtype=torch.long), g)
    assert int(t1.min()) < 40 and int(t1.max()) > 150
    # a share of 0.5 sends about half of the resets there
    half = StartFrames(torch.tensor([200]), 0.98, failure_share=0.5, window=(10, 40))
    half.record(torch.tensor([0]), torch.tensor([150]))
    t = half.sample(torch.zeros(2000, dtype=torch.long), g)
    inside = ((t >= 110) & (t <= 140)).float().mean()
    assert 0.5 < float(inside) < 0.65  # 0.5 biased plus the uniform draws that land there (about 0.08)


def test_old_failures_fade_and_early_failures_clamp_to_the_first_frame():
    starts = StartFrames(torch.tensor([100]), 0.98, failure_share=1.0, window=(10, 40), decay=0.5)
    starts.record(torch.tensor([0]), torch.tensor([20]))
    for _ in range(10):
        starts.record(torch.tensor([], dtype=torch.long), torch.tensor([], dtype=torch.long))
    assert float(starts.failures[0, 20]) == pytest.approx(0.5**10)
    t = starts.sample(torch.zeros(200, dtype=torch.long), torch.Generator().manual_seed(1))
    assert int(t.min()) == 0 and int(t.max()) <= 10


@pytest.mark.parametrize(("share", "window"), [(1.5, (10, 40)), (0.5, (40, 10)), (0.5, (-1, 5))])
def test_bad_settings_are_refused_with_the_key(share, window):
    with pytest.raises(ValueError, match="start_failure"):
        StartFrames(torch.tensor([100]), 0.98, failure_share=share, window=window)


def test_a_training_env_starts_episodes_before_its_failures():
    """Random actions fail the hand termination soon after each start; with every reset biased, later starts
    gather a few frames before the recorded failures instead of spreading over the clip."""
    seq, init = fk_sequence(("right",), T=120, seed=5, return_init=True)
    sim = OmegaConf.structured(SimConfig())

    def make(share):
        cfg = OmegaConf.structured(
            EnvConfig(num_envs=32, training=True, seed=3, start_failure_share=share, start_failure_window=[2, 4])
        )
        return TrackingEnv(load_embodiment("mano"), [seq], cfg, sim, ["right"], [init])

    env = make(1.0)
    with torch.no_grad():
        env.rollout(80, break_when_any_done=False)
    recorded = env.starts.failures[0]
    assert float(recorded.sum()) > 0
    failed_frames = recorded.nonzero().flatten()
    start = env.starts.sample(torch.zeros(300, dtype=torch.long), torch.Generator().manual_seed(0))
    gap = (failed_frames[None, :] - start[:, None]).abs().min(-1).values  # to the nearest recorded failure
    assert int(gap.max()) <= 4
    # evaluation envs never bias their starts, whatever the setting
    cfg = OmegaConf.structured(EnvConfig(num_envs=2, training=False, start_failure_share=1.0))
    ev = TrackingEnv(load_embodiment("mano"), [seq], cfg, sim, ["right"], [init])
    assert not ev.starts.biased
