"""Both stages train for a few iterations with tiny settings; checkpoints, resume and the residual policy."""

from pathlib import Path

import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, ImitatorStageConfig, ResidualStageConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.checkpoint import latest_checkpoint, load_checkpoint
from maniptrans.rl.train import build_imitator_policy, build_residual_policy
from tests.sequences import fk_sequence
from tests.tiny_training import tiny_algo, train_tiny

TINY = tiny_algo()


def test_imitator_then_residual(tmp_path: Path):
    emb = load_embodiment("mano")
    seq, init = fk_sequence(("right",), T=30, with_object=True, return_init=True)
    sim = OmegaConf.structured(SimConfig())
    env = TrackingEnv(emb, [seq], OmegaConf.structured(EnvConfig(num_envs=8)), sim, ["right"], [init])
    policy = build_imitator_policy(env, TINY.network)
    stage = OmegaConf.structured(ImitatorStageConfig(total_frames=8 * 8 * 3, checkpoint_every=1))
    res = train_tiny(
        env, policy, stage, tmp_path / "imitator", {"task": "imitator", "embodiment": "mano", "side": "right"}
    )
    assert res["iterations"] == 3 and res["frames"] == 192
    ckpt = latest_checkpoint(tmp_path / "imitator" / "checkpoints")
    assert ckpt is not None and load_checkpoint(ckpt)["ppo_state"]["iteration"] == 3
    assert list((tmp_path / "imitator" / "tensorboard").glob("events.*"))

    # resume continues from the latest checkpoint
    stage2 = OmegaConf.merge(stage, {"resume": True, "total_frames": 8 * 8 * 5})
    env2 = TrackingEnv(emb, [seq], OmegaConf.structured(EnvConfig(num_envs=8)), sim, ["right"], [init])
    res2 = train_tiny(
        env2,
        build_imitator_policy(env2, TINY.network),
        stage2,
        tmp_path / "imitator",
        {"task": "imitator", "embodiment": "mano", "side": "right"},
    )
    assert res2["iterations"] == 5 and res2["frames"] == 320

    # residual on top of the frozen imitator: starts as the imitator (zero-mean residual head)
    renv = TrackingEnv(emb, [seq], OmegaConf.structured(EnvConfig(task="residual", num_envs=8)), sim, ["right"], [init])
    rpol = build_residual_policy(renv, TINY.network, {"right": res2["checkpoint"]})
    td = renv.reset()
    net = rpol.actor_net
    groups = [td["observation", g] for g in rpol.groups]
    assert torch.allclose(net(*groups)[0], net.base_action(*groups), atol=0.05)
    frozen = [p.clone() for p in net.base.parameters()]
    rstage = OmegaConf.structured(ResidualStageConfig(total_frames=8 * 8 * 2, checkpoint_every=1))
    res3 = train_tiny(renv, rpol, rstage, tmp_path / "residual", {"task": "residual", "embodiment": "mano"})
    assert res3["iterations"] == 2
    assert all(torch.equal(a, b) for a, b in zip(frozen, net.base.parameters(), strict=True))
