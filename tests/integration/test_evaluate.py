"""The evaluation end to end: a trained residual checkpoint rebuilt for a fresh env, and ``stage=evaluate``."""

import csv
import json
from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf
from tensordict.nn import InteractionType, set_interaction_type

from maniptrans.config import (
    EnvConfig,
    ImitatorStageConfig,
    ResidualStageConfig,
    SimConfig,
)
from maniptrans.data.npz import save_sequence
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.evaluate import _find_sequence, evaluate_policy
from maniptrans.rl.checkpoint import load_checkpoint
from maniptrans.rl.loading import load_policy, method_name, resolve_checkpoints
from maniptrans.rl.train import build_imitator_policy, build_residual_policy
from tests.integration.test_cli import run_app
from tests.sequences import fk_sequence
from tests.tiny_training import tiny_algo, train_tiny

TINY = tiny_algo(minibatch_size=32)
T = 30


def _train(env, policy, stage, run_dir, meta, resolved):
    return train_tiny(env, policy, stage, run_dir, meta, resolved, algo=TINY)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """An imitator and a residual policy on a reachable grasp (one iteration each), the residual run dir with its
    ``result.json``, and the sequence saved as ``.npz``."""
    root = tmp_path_factory.mktemp("evaluate")
    emb = load_embodiment("mano")
    seq, init = fk_sequence(("right",), T=T, with_object=True, seed=3, return_init=True)
    sim = OmegaConf.structured(SimConfig(threads=1))
    env_cfg = OmegaConf.structured(EnvConfig(num_envs=4))
    env = TrackingEnv(emb, [seq], env_cfg, sim, ["right"], [init])
    imit = _train(
        env,
        build_imitator_policy(env, TINY.network),
        OmegaConf.structured(ImitatorStageConfig(total_frames=32)),
        root / "imitator",
        {"task": "imitator", "embodiment": "mano", "side": "right", "sequences": [seq.name]},
        {},
    )
    renv_cfg = OmegaConf.merge(env_cfg, {"task": "residual"})
    renv = TrackingEnv(emb, [seq], renv_cfg, sim, ["right"], [init])
    paths = {"right": imit["checkpoint"], "left": None}
    policy = build_residual_policy(renv, TINY.network, paths)
    meta = {"task": "residual", "embodiment": "mano", "sides": ["right"], "sequence": seq.name, "imitators": paths}
    resolved = {
        "stage": {"env": OmegaConf.to_container(renv_cfg)},
        "sim": OmegaConf.to_container(sim),
        "data": {"name": "npz", "path": str(root / "data")},
    }
    run_dir = root / "residual"
    res = _train(renv, policy, OmegaConf.structured(ResidualStageConfig(total_frames=32)), run_dir, meta, resolved)
    (run_dir / "result.json").write_text(json.dumps(res))
    save_sequence(seq, root / "data" / f"{seq.name}.npz")
    return {"seq": seq, "init": init, "policy": policy, "run_dir": run_dir, "ckpt": res["checkpoint"], "root": root}


def _eval_env(trained, num_envs=1):
    cfg = OmegaConf.structured(EnvConfig(task="residual", num_envs=num_envs, training=False))
    sim = OmegaConf.structured(SimConfig(threads=1))
    return TrackingEnv(load_embodiment("mano"), [trained["seq"]], cfg, sim, ["right"], [trained["init"]])


def test_loaded_residual_actor_acts_like_the_trained_one(trained):
    assert resolve_checkpoints(trained["run_dir"]) == [Path(trained["ckpt"])]
    env = _eval_env(trained)
    actor = load_policy(trained["ckpt"], env)
    td = env.reset()
    with torch.no_grad(), set_interaction_type(InteractionType.DETERMINISTIC):
        mine = actor(td.clone())["action"]
        theirs = trained["policy"].actor(td.clone())["action"]
    assert torch.allclose(mine, theirs, atol=1e-6)
    assert method_name({"task": "residual"}) == "maniptrans"
    assert method_name({"task": "residual", "base": "none"}) == "rl_only"
    assert method_name({"task": "residual", "base": "retarget", "method": "mine"}) == "mine"


def test_rl_only_checkpoint_loads_with_its_method_name(trained, tmp_path):
    env = _eval_env(trained, 4)
    policy = build_residual_policy(env, TINY.network, None, base="none")
    meta = {"task": "residual", "base": "none", "method": "rl_only", "embodiment": "mano", "sequence": "x"}
    ckpt = _train(env, policy, OmegaConf.structured(ResidualStageConfig(total_frames=32)), tmp_path, meta, {})
    ckpt = ckpt["checkpoint"]
    actor = load_policy(ckpt, _eval_env(trained))
    td = _eval_env(trained).reset()
    with torch.no_grad(), set_interaction_type(InteractionType.DETERMINISTIC):
        assert torch.allclose(actor(td.clone())["action"], policy.actor(td.clone())["action"], atol=1e-6)
    assert method_name(load_checkpoint(ckpt)["meta"]) == "rl_only"


def test_checkpoint_sequence_found_in_its_training_data(trained):
    ck = load_checkpoint(trained["ckpt"])
    seq = _find_sequence(trained["seq"].name, {}, ck, Path(trained["ckpt"]))
    assert seq.name == trained["seq"].name and seq.num_frames == T
    with pytest.raises(ValueError, match="neither in the evaluated data"):
        _find_sequence("nope", {}, ck, Path(trained["ckpt"]))


def test_checkpoint_for_another_env_is_refused(trained):
    cfg = OmegaConf.structured(EnvConfig(task="imitator", num_envs=1, training=False))
    env = TrackingEnv(
        load_embodiment("mano"),
        [trained["seq"]],
        cfg,
        OmegaConf.structured(SimConfig(threads=1)),
        ["right"],
        [trained["init"]],
    )
    with pytest.raises(ValueError, match="observation group"):
        load_policy(trained["ckpt"], env)


def test_evaluate_policy_gives_a_table_row(trained):
    env_factory = lambda: _eval_env(trained, 2)  # noqa: E731
    actor = load_policy(trained["ckpt"], env_factory())
    rows, rollouts = evaluate_policy(env_factory, actor, "maniptrans", [trained["seq"]], max_frames=10)
    assert len(rollouts) == 2 and all(r.num_frames <= 10 for r in rollouts)
    assert rollouts[0].objects[0].mesh_path.startswith("primitive:box")
    (row,) = rows
    assert row["method"] == "maniptrans" and row["rollouts"] == 2 and row["single"] == 2


def test_evaluate_stage_writes_tables(trained, tmp_path):
    """Retarget-Only on a bundled sample and the trained checkpoint (found from its run dir) in one table."""
    run_dir = tmp_path / "ev"
    proc = run_app(
        [
            "stage=evaluate",
            "embodiment=mano",
            f"data.path={trained['root'] / 'data'}",
            f"stage.checkpoints=[{trained['run_dir']}]",
            "stage.max_frames=12",
            "sim.threads=1",
            "logger.progress=false",
            f"hydra.run.dir={run_dir}",
        ],
        cwd=tmp_path,
    )
    assert "| retarget_only |" in proc.stdout and "| maniptrans |" in proc.stdout
    table = list(csv.DictReader((run_dir / "table.csv").open()))
    assert [r["method"] for r in table] == ["retarget_only", "maniptrans"]
    assert "| Method | E_r (deg) |" in (run_dir / "table.md").read_text()
    per = list(csv.DictReader((run_dir / "rollouts.csv").open()))
    assert len(per) == 2 and {r["sequence"] for r in per} == {trained["seq"].name}
    assert all(int(r["frames"]) <= 12 for r in per)
    result = json.loads((run_dir / "result.json").read_text())
    assert [r["method"] for r in result["table"]] == ["retarget_only", "maniptrans"]


def test_evaluate_stage_defaults_on_the_bundled_samples(tmp_path):
    """No overrides but the hand and short rollouts: Retarget-Only on the samples with objects, noise on."""
    run_dir = tmp_path / "ev"
    run_app(
        [
            "stage=evaluate",
            "embodiment=mano",
            "stage.max_frames=10",
            "stage.noise_sigma=0.005",
            "sim.threads=1",
            f"hydra.run.dir={run_dir}",
        ],
        cwd=tmp_path,
    )
    table = list(csv.DictReader((run_dir / "table.csv").open()))
    assert [r["method"] for r in table] == ["retarget_only"]
    assert table[0]["single"] == "1" and table[0]["bimanual"] == "2"
    per = {r["sequence"] for r in csv.DictReader((run_dir / "rollouts.csv").open())}
    assert per == {"grasp_lift_box", "bimanual_lift", "box_lid_open"}  # the articulated sample too (issue #16)
