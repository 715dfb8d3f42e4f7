"""Start frames of training episodes: the paper's uniform RSI by default, and starts bounded by a frontier past
the latest evaluation's failure frame (``stage.env.start_frontier``)."""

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


def test_starts_stay_within_the_frontier_past_the_evaluation_failure():
    starts = StartFrames(torch.tensor([300, 300]), 0.98, frontier=40)
    g = torch.Generator().manual_seed(0)
    before = starts.sample(torch.zeros(2000, dtype=torch.long), g)  # no evaluation yet: the whole clip
    assert int(before.max()) > 250
    starts.set_failures(torch.tensor([80, -1]))  # sequence 1's rollout completed
    t = starts.sample(torch.zeros(2000, dtype=torch.long), g)
    assert int(t.min()) == 0 and 110 <= int(t.max()) < 120  # uniform over [0, 80 + 40)
    assert int(starts.sample(torch.ones(2000, dtype=torch.long), g).max()) > 250
    starts.set_failures(torch.tensor([280, -1]))  # near the end: the paper's last start frame still bounds it
    assert int(starts.sample(torch.zeros(2000, dtype=torch.long), g).max()) < 0.98 * 299
    with pytest.raises(ValueError, match="one failure frame per sequence"):
        starts.set_failures(torch.tensor([5]))


@pytest.mark.parametrize("frontier", [0, -10])
def test_a_bad_frontier_is_refused_with_the_key(frontier):
    with pytest.raises(ValueError, match="start_frontier"):
        StartFrames(torch.tensor([100]), 0.98, frontier=frontier)


def test_the_evaluation_reports_where_it_failed_and_bounds_training_starts():
    """The evaluation reports the frame its rollout failed at (-1 once it completes); a training env given it starts
    every episode before the frontier; evaluation envs never bound their starts."""
    from maniptrans.eval.baselines import RetargetOnlyPolicy
    from maniptrans.rl.train import _bound_starts, evaluate_with_failures

    seq, init = fk_sequence(("right",), T=120, seed=2, return_init=True)
    sim = OmegaConf.structured(SimConfig())

    def make(**kw):
        cfg = OmegaConf.structured(EnvConfig(start_frontier=10, **kw))
        return TrackingEnv(load_embodiment("mano"), [seq], cfg, sim, ["right"], [init])

    ev_env = make(num_envs=1, training=False)
    assert not ev_env.starts.bounded
    base = RetargetOnlyPolicy(ev_env)

    def fails_late(td):  # tracks, then throws the hand away from frame 30
        td = base(td)
        if int(ev_env.t[0]) >= 30:
            td["action"] = torch.ones_like(td["action"])
        return td

    ev, failures = evaluate_with_failures(lambda: ev_env, fails_late)
    assert ev["completed_rate"] == 0.0 and list(failures) == [seq.name] and 30 <= failures[seq.name] <= 45
    failed_at = failures[seq.name]
    train_env = make(num_envs=64, training=True, seed=1)
    _bound_starts(train_env, failures)
    with torch.no_grad():
        t = train_env.reset()["info", "frame"].flatten()
    assert int(t.max()) < failed_at + 10 and len(t.unique()) > 10
    _, completed = evaluate_with_failures(lambda: ev_env, base)
    assert completed == {seq.name: -1}
    _bound_starts(train_env, completed)
    with torch.no_grad():
        t = train_env.reset()["info", "frame"].flatten()
    assert int(t.max()) > failed_at + 10  # the whole clip again
    _bound_starts(train_env, failures)
    _bound_starts(train_env, {"another clip": 5})  # an evaluation of other sequences: unknown here, uniform
    assert int(train_env.starts.failure_frame[0]) == -1


def test_a_start_window_keeps_starts_just_before_the_failure():
    """``stage.env.start_window``: starts lie in ``[failure - window, failure + frontier)``, from frame 0 where the
    failure is nearer the start than the window, over the whole clip once the rollout completes."""
    starts = StartFrames(torch.tensor([400, 400]), 0.98, frontier=40, window=60)
    g = torch.Generator().manual_seed(0)
    assert int(starts.sample(torch.zeros(2000, dtype=torch.long), g).min()) == 0  # no evaluation yet
    starts.set_failures(torch.tensor([250, 30]))
    t = starts.sample(torch.zeros(2000, dtype=torch.long), g)
    assert 190 <= int(t.min()) <= 192 and 287 <= int(t.max()) < 290
    t = starts.sample(torch.ones(2000, dtype=torch.long), g)
    assert int(t.min()) == 0 and int(t.max()) < 70
    starts.set_failures(torch.tensor([-1, 30]))
    t = starts.sample(torch.zeros(2000, dtype=torch.long), g)
    assert int(t.min()) < 5 and int(t.max()) > 350
    assert StartFrames(torch.tensor([400]), 0.98, window=60).window is None  # no frontier: the paper's draw
    with pytest.raises(ValueError, match="start_window"):
        StartFrames(torch.tensor([400]), 0.98, frontier=40, window=0)
