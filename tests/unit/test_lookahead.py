"""The look-ahead observation: the reference k frames past the next one, packed in the bank's rows."""

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.observations import lookahead
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence

T, K = 30, 5


def _env(task: str, frames: int) -> TrackingEnv:
    seq, init = fk_sequence(("right",), T=T, seed=1, with_object=True, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(task=task, num_envs=3, training=False, lookahead_frames=frames))
    return TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])


def test_each_row_carries_the_frame_k_ahead_clamped_to_the_last():
    env = _env("residual_lookahead", K)
    bank = env.bank
    rows = bank.unpack(bank.lookup(torch.tensor([0, 0, 0]), torch.tensor([0, 10, T - 2])))
    for i, t in enumerate([0, 10, T - 2]):
        ahead = min(t + K, T - 1)
        assert torch.allclose(rows["ahead_tip_dist"][i], bank.tip_dist[0, ahead].to(rows["ahead_tip_dist"]))
        assert torch.allclose(rows["ahead_q"][i], bank.init_q[0, ahead].to(rows["ahead_q"]))
        assert torch.allclose(rows["ahead_root_pos"][i], bank.root_pos[0, ahead].to(rows["ahead_root_pos"]))
    assert not torch.allclose(rows["ahead_q"][0], rows["q"][0])  # the clip moves within k frames


def test_the_observation_shows_the_root_offset_the_distances_and_the_joints_ahead():
    env = _env("residual_lookahead", K)
    td = env.reset()
    n = env.n_joints
    obs = td["observation", "lookahead"]
    assert obs.shape == (3, 3 + 5 + n)
    ref = env.bank.unpack(env.next_reference_rows())
    offset = (ref["ahead_root_pos"] - env.state.root_pos).reshape(3, -1)
    assert torch.allclose(obs[:, :3], offset.float(), atol=1e-6)
    assert obs[:, 8:].abs().max() <= 1.0  # joints in action units


def test_without_packed_rows_the_observation_says_what_to_set():
    env = _env("residual", 0)
    assert "ahead_q" not in env.bank.unpack(env.next_reference_rows())
    with pytest.raises(KeyError, match="lookahead_frames"):
        lookahead(env.state, env.bank.unpack(env.next_reference_rows()), env.obs_ctx)
    with pytest.raises(ValueError, match="env.lookahead_frames"):
        type(env.bank)(env.sequences, env.sides, {"right": env.embodiment.hand("right")}, lookahead=-1)
