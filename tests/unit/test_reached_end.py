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


def test_evaluation_counts_a_failure_after_the_success_frame_as_completed():
    """A rollout that fails only within ``success_margin`` frames of the end has reached the frame from which the
    official code counts an episode a success: it completed and Table 1 counts it; one that fails before it did not."""
    from maniptrans.eval.baselines import RetargetOnlyPolicy
    from maniptrans.rl.train import evaluate

    seq, init = fk_sequence(("right",), T=40, seed=2, return_init=True)
    sim = OmegaConf.structured(SimConfig())

    def make(**kw):
        cfg = OmegaConf.structured(EnvConfig(num_envs=1, training=False, **kw))
        return TrackingEnv(load_embodiment("mano"), [seq], cfg, sim, ["right"], [init])

    env = make()
    ev = evaluate(lambda: env, RetargetOnlyPolicy(env))
    assert ev["completed_rate"] == 1.0 and ev["reached_end_rate"] == 1.0 and ev["success_rate"] == 1.0

    def throws_the_hand_from(frame: int, env, base):
        def policy(td):
            td = base(td)
            if int(env.t[0]) >= frame:
                td["action"] = torch.ones_like(td["action"])
            return td

        return policy

    env = make(success_margin=4)
    late = evaluate(lambda: env, throws_the_hand_from(36, env, RetargetOnlyPolicy(env)))  # fails in the last 3 frames
    assert late["completed_rate"] == 1.0 and late["success_rate"] == 1.0, late
    early = evaluate(lambda: env, throws_the_hand_from(26, env, RetargetOnlyPolicy(env)))
    assert early["completed_rate"] == 0.0 and early["reached_end_rate"] == 0.0 and early["success_rate"] == 0.0, early
