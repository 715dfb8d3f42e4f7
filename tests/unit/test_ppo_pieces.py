"""PPO's small pieces: the KL used by the adaptive learning rate, the bounds loss and the early-stop slope."""

import math

import torch

from maniptrans.rl.ppo import bounds_loss, gaussian_kl, reward_slope, stop_early


def test_gaussian_kl_is_the_closed_form_summed_over_dimensions():
    loc0, scale0 = torch.zeros(4, 3), torch.ones(4, 3)
    assert gaussian_kl(loc0, scale0, loc0, scale0).item() == 0.0
    # per dimension: log(s1/s0) + (s0^2 + (m0 - m1)^2) / (2 s1^2) - 1/2 = log 2 + (1 + 1) / 8 - 1/2
    kl = gaussian_kl(loc0, scale0, torch.ones(4, 3), torch.full((4, 3), 2.0)).item()
    assert math.isclose(kl, 3 * (math.log(2) + 2 / 8 - 0.5), rel_tol=1e-6)


def test_bounds_loss_counts_only_the_excess():
    assert bounds_loss(torch.tensor([[0.5, -1.0, 1.0]])).item() == 0.0
    assert math.isclose(bounds_loss(torch.tensor([[1.5, -3.0]])).item(), 0.25 + 4.0)


def test_reward_slope_of_a_line():
    assert math.isclose(reward_slope([0.0, 1.0, 2.0, 3.0, 4.0], 4), 1.0, rel_tol=1e-9)


def test_a_flat_reward_stops_training_only_once_the_evaluations_stop_improving():
    assert stop_early(True, 100, None)  # no periodic evaluations: the reward decides
    assert not stop_early(False, 100, None)
    assert not stop_early(True, 100, 40)  # an evaluation improved 60 iterations ago: go on
    assert stop_early(True, 104, 40)  # 64 iterations without improvement
    assert not stop_early(False, 104, 40)
