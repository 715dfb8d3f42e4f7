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


def test_the_run_keeps_its_best_evaluated_policy_when_the_final_one_is_worse(tmp_path: Path, monkeypatch):
    """Scripted evaluations: the one after iteration 2 survives longest, the final one less: the run's checkpoint and
    in-memory policy are those of iteration 2. With ``keep_best=false`` the final policy stays."""
    import maniptrans.rl.train as train_module
    from maniptrans.config import CollectorConfig, LoggerConfig

    emb = load_embodiment("mano")
    seq, init = fk_sequence(("right",), T=30, with_object=True, return_init=True)
    sim = OmegaConf.structured(SimConfig())

    def run(keep_best: bool, out: Path):
        survived = iter([10.0, 25.0, 12.0, 8.0, 12.0])  # iterations 1, 2, 3, 4, then the final evaluation
        weights = []

        def scripted(env_factory, actor):
            weights.append([p.detach().clone() for p in policy.actor_net.parameters()])
            ev = {
                "success_rate": 0.0,
                "completed_rate": 0.0,
                "frames_survived": next(survived),
                "E_ft_cm": 2.0,
                "E_j_cm": 2.0,
            }
            return ev, {seq.name: int(ev["frames_survived"]) - 1}

        monkeypatch.setattr(train_module, "evaluate_with_failures", scripted)
        env = TrackingEnv(emb, [seq], OmegaConf.structured(EnvConfig(num_envs=8)), sim, ["right"], [init])
        policy = build_imitator_policy(env, TINY.network)
        stage = ImitatorStageConfig(total_frames=8 * 8 * 4, checkpoint_every=10, eval_every=1, eval_initial=False)
        stage.keep_best = keep_best
        collector = OmegaConf.structured(CollectorConfig())
        logger = OmegaConf.structured(LoggerConfig(progress=False))
        meta = {"task": "imitator", "embodiment": "mano", "side": "right"}
        run = train_module.TrainingRun(env, policy, TINY, collector, logger, OmegaConf.structured(stage), out, meta)
        run.eval_env_factory = lambda: env
        result = train_module.train(run)
        return result, weights, policy

    result, weights, policy = run(True, tmp_path / "best")
    assert result["eval"]["frames_survived"] == 25.0 and result["eval_final"]["frames_survived"] == 12.0
    assert result["best"] == {"iteration": 2, "frames": 128} and Path(result["checkpoint"]).name == "best.pt"
    kept = load_checkpoint(result["checkpoint"])["actor_net"]
    now = policy.actor_net.state_dict()
    assert all(torch.equal(kept[k], now[k]) for k in kept)  # the in-memory policy is the kept one
    assert all(torch.equal(a, b) for a, b in zip(weights[1], policy.actor_net.parameters(), strict=True))
    assert not all(torch.equal(a, b) for a, b in zip(weights[-1], policy.actor_net.parameters(), strict=True))
    assert latest_checkpoint(tmp_path / "best" / "checkpoints").name == "ckpt_000004.pt"  # resume: the last one

    result, _, _ = run(False, tmp_path / "final")
    assert result["eval"]["frames_survived"] == 12.0 and "best" not in result
    assert Path(result["checkpoint"]).name == "ckpt_000004.pt"


def test_a_start_frontier_without_periodic_evaluations_leaves_the_starts_uniform(tmp_path: Path, monkeypatch):
    """``stage.env.start_frontier`` follows the periodic evaluations; without them (a dataset sweep with
    ``stage.eval_every=null``) the initial evaluation must not bound the starts for the whole run."""
    import maniptrans.rl.train as train_module
    from maniptrans.config import CollectorConfig, LoggerConfig

    seq, init = fk_sequence(("right",), T=30, return_init=True)
    env_cfg = OmegaConf.structured(EnvConfig(num_envs=8, start_frontier=20))
    env = TrackingEnv(load_embodiment("mano"), [seq], env_cfg, OmegaConf.structured(SimConfig()), ["right"], [init])
    policy = build_imitator_policy(env, TINY.network)
    stage = OmegaConf.structured(ImitatorStageConfig(total_frames=8 * 8 * 2, eval_initial=True))
    collector, logger = OmegaConf.structured(CollectorConfig()), OmegaConf.structured(LoggerConfig(progress=False))
    run = train_module.TrainingRun(env, policy, TINY, collector, logger, stage, tmp_path, {"task": "imitator"})
    ev_env = TrackingEnv(
        load_embodiment("mano"),
        [seq],
        OmegaConf.structured(EnvConfig(num_envs=1, training=False)),
        OmegaConf.structured(SimConfig()),
        ["right"],
        [init],
    )
    run.eval_env_factory = lambda: ev_env
    seen = []
    real = train_module.evaluate_with_failures

    def spy(env_factory, actor):
        ev, failures = real(env_factory, actor)
        seen.append(failures)
        return ev, {name: 3 for name in failures}  # as if every rollout failed at frame 3

    monkeypatch.setattr(train_module, "evaluate_with_failures", spy)
    result = train_module.train(run)
    assert seen and result["iterations"] == 2
    assert int(env.starts.failure_frame[0]) == -1  # never bounded
