import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from tests.sequences import fk_sequence


def test_retarget_only_replay_tracks_a_reachable_reference():
    """Replaying exact joint targets with PD (and a wrist PD) keeps the fingertips near a reachable reference."""
    seq, init = fk_sequence(("right",), T=40, seed=2, return_init=True)
    env = TrackingEnv(
        load_embodiment("mano"),
        [seq],
        OmegaConf.structured(EnvConfig(num_envs=2, training=False)),
        OmegaConf.structured(SimConfig()),
        ["right"],
        [init],
    )
    with torch.no_grad():
        td = env.rollout(38, RetargetOnlyPolicy(env), break_when_any_done=False)
    tip = td["next", "info", "tip_error"].squeeze(-1)
    assert not td["next", "terminated"].any()
    assert float(tip.mean()) < 0.01, float(tip.mean())  # under 1 cm on average
    # random actions drift away: the baseline is doing the tracking
    zero = env.rollout(38, break_when_any_done=False)  # no policy: random actions

    assert float(zero["next", "info", "tip_error"].mean()) > float(tip.mean())
