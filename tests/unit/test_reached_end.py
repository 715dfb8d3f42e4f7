"""Training's "reached the end" counts only episodes that were checked: one that starts within ``check_after``
frames of its reference's end never faced a termination, and used to count as a success at any error."""

import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence


def test_episodes_too_short_to_be_checked_do_not_reach_the_end():
    seq, init = fk_sequence(("right",), T=30, seed=5, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(num_envs=32, training=True, check_after=20, seed=3))
    env = TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])
    with torch.no_grad():
        td = env.rollout(60, break_when_any_done=False)  # random actions: far off the reference
    nxt = td["next"]
    ends = nxt["truncated"].squeeze(-1)
    steps = nxt["info", "episode_steps"].squeeze(-1)
    reached = nxt["info", "reached_end"].squeeze(-1)
    assert bool((ends & (steps < 20)).any())  # most starts are within 20 frames of the end of a 30-frame clip
    assert not bool((reached & (steps < 20)).any())
    assert float(nxt["info", "tip_error"].mean()) > 0.03  # random actions do not track: nothing here succeeded
