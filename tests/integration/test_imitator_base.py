"""``stage=imitator stage.base=retarget``: an imitator that corrects the Retarget-Only action, trained, saved,
loaded back, rolled out and used frozen under a residual policy."""

from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf
from tensordict.nn import InteractionType, set_interaction_type

from maniptrans.config import EnvConfig, ImitatorStageConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tasks import with_base_observations
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.rl.loading import load_policy, method_name
from maniptrans.rl.train import (
    build_imitator_policy,
    build_residual_policy,
    init_actor_from,
    load_imitator,
    residual_task,
)
from tests.sequences import fk_sequence
from tests.tiny_training import tiny_algo, train_tiny

TINY = tiny_algo()
SIM = OmegaConf.structured(SimConfig())
BUNDLED = Path(__file__).resolve().parents[2] / "embodiments" / "mano" / "imitator_right.pt"


def _env(task: str | dict, num_envs: int = 8, training: bool = True):
    seq, init = fk_sequence(("right",), T=30, seed=1, with_object=True, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(num_envs=num_envs, training=training))
    cfg.task = task
    return TrackingEnv(load_embodiment("mano"), [seq], cfg, SIM, ["right"], [init])


def _loc(policy, td):
    return policy.actor_net(*[td["observation", g] for g in policy.groups])[0]


def _trained(tmp_path: Path) -> tuple[Path, torch.nn.Module]:
    env = _env("imitator_retarget")
    policy = build_imitator_policy(env, TINY.network, base="retarget")
    stage = OmegaConf.structured(ImitatorStageConfig(total_frames=8 * 8 * 3, checkpoint_every=1))
    meta = {"task": "imitator", "embodiment": "mano", "side": "right", "base": "retarget", "env_task": env.task.config}
    result = train_tiny(env, policy, stage, tmp_path / "imitator", meta)
    return Path(result["checkpoint"]), policy.actor_net


def test_the_imitator_starts_as_retarget_only():
    """Before training its mean action is the Retarget-Only action (a near-zero correction head)."""
    env = _env("imitator_retarget", num_envs=3, training=False)
    policy = build_imitator_policy(env, TINY.network, base="retarget")
    td = env.reset()
    expected = RetargetOnlyPolicy(env)(td.clone())["action"]
    assert torch.allclose(_loc(policy, td), expected, atol=0.05)
    assert expected.abs().max() > 0.2  # the baseline's action is not trivially zero
    assert "retarget_action" in policy.groups


def test_the_base_needs_its_observation_and_a_known_name():
    with pytest.raises(ValueError, match="imitator_retarget"):
        build_imitator_policy(_env("imitator", num_envs=2), TINY.network, base="retarget")
    with pytest.raises(ValueError, match="expected one of"):
        build_imitator_policy(_env("imitator", num_envs=2), TINY.network, base="oracle")


def test_trained_it_loads_back_rolls_out_and_serves_frozen_under_a_residual(tmp_path: Path):
    ckpt, trained = _trained(tmp_path)
    loaded, meta = load_imitator(ckpt)
    assert meta["base"] == "retarget" and method_name(meta) == "imitator_retarget"

    # the checkpoint rebuilds the trained network: the same means on the same observations
    env = _env("imitator_retarget", num_envs=3, training=False)
    td = env.reset()
    groups = [td["observation", g] for g in meta["groups"]]
    torch.testing.assert_close(loaded(*groups)[0], trained(*groups)[0])
    # and evaluation's loader acts with it (deterministic: the mean)
    actor = load_policy(ckpt, env)
    with torch.no_grad(), set_interaction_type(InteractionType.DETERMINISTIC):
        action = actor(td.clone())["action"]
    torch.testing.assert_close(action, loaded(*groups)[0], atol=1e-6, rtol=0)

    # the residual stage adds the retargeted action its imitator reads, and feeds the imitator its own groups
    task = residual_task("residual", "imitator", {"right": str(ckpt)}, ["right"])
    assert "retarget_action" in task["observations"]
    renv = _env(task, num_envs=3, training=False)
    rpol = build_residual_policy(renv, TINY.network, {"right": str(ckpt)})
    rtd = renv.reset()
    base = rpol.actor_net.base_action(*[rtd["observation", g] for g in rpol.groups])
    torch.testing.assert_close(base, loaded(*[rtd["observation", g] for g in meta["groups"]])[0])

    # without that group the residual is refused with the file and the group
    with pytest.raises(ValueError, match="retarget_action"):
        build_residual_policy(_env("residual", num_envs=2), TINY.network, {"right": str(ckpt)})
    # an imitator that acts alone needs no extra group
    assert residual_task("residual", "imitator", {"right": str(BUNDLED)}, ["right"]) == "residual"
    assert (
        "retarget_action"
        in residual_task("residual", "imitator_wrist", {"right": str(BUNDLED)}, ["right"])["observations"]
    )


def test_fine_tuning_refuses_an_imitator_of_the_other_kind(tmp_path: Path):
    ckpt, _ = _trained(tmp_path)
    plain = build_imitator_policy(_env("imitator", num_envs=2), TINY.network)
    with pytest.raises(ValueError, match=r"meta\['base'\] is 'retarget'"):
        init_actor_from(plain, ckpt, "right", "mano", TINY.network)
    env = _env(with_base_observations("imitator", "imitator_retarget"), num_envs=2)
    on_retarget = build_imitator_policy(env, TINY.network, base="retarget")
    init_actor_from(on_retarget, ckpt, "right", "mano", TINY.network)  # the same kind: accepted
    loaded, _ = load_imitator(ckpt)
    td = env.reset()
    groups = [td["observation", g] for g in on_retarget.groups]
    torch.testing.assert_close(on_retarget.actor_net(*groups)[0], loaded(*groups)[0])


def test_the_cli_trains_one_and_the_residual_stage_runs_on_it(tmp_path: Path):
    """``stage=imitator stage.base=retarget``, then ``stage=residual`` on that imitator (a few iterations each)."""
    import json

    from maniptrans.rl.checkpoint import load_checkpoint
    from tests.integration.test_cli import run_app

    tiny = ["algo.network.encoder=[]", "algo.network.trunk=[32]", "algo.horizon=8", "algo.epochs=1"]
    tiny += ["logger.progress=false", "sim.threads=1", "stage.env.num_envs=8", "stage.total_frames=128"]
    imi, res = tmp_path / "imitator", tmp_path / "residual"
    data = ["data=npz", "data.sequences=[grasp_lift_box]"]
    run_app(["stage=imitator", "stage.base=retarget", *data, *tiny, f"hydra.run.dir={imi}"], tmp_path)
    ckpt = json.loads((imi / "result.json").read_text())["checkpoint"]
    meta = load_checkpoint(ckpt)["meta"]
    assert meta["base"] == "retarget" and "retarget_action" in meta["groups"]
    assert "retarget_action" in meta["env_task"]["observations"]
    run_app(
        ["stage=residual", "stage.sequence=grasp_lift_box", f"stage.imitator_ckpt.right={ckpt}", *tiny]
        + [f"hydra.run.dir={res}"],
        tmp_path,
    )
    result = json.loads((res / "result.json").read_text())
    rmeta = load_checkpoint(result["checkpoint"])["meta"]
    assert result["frames"] >= 128 and rmeta["base"] == "imitator"
    assert "retarget_action" in rmeta["env_task"]["observations"]  # added for the imitator, which reads it
