"""End-to-end PPO training frames/s on this machine, imitator and residual, paper network vs ``ppo_cpu``.

Each row trains for ``--iterations`` PPO iterations through the project's own ``train()`` (TorchRL collector, GAE,
ClipPPOLoss) and prints frames/s and the share of wall time spent in simulation (physics and env code), policy
inference while collecting, and the PPO update, side by side in one run.

- imitator: Inspire right hand on synthetic hand-only clips (``data=hand_only``), ``--num-envs`` envs.
- residual: Inspire right hand on the bundled ``grasp_lift_box`` sample on top of a frozen imitator (the bundled
  ``embodiments/inspire/imitator_right.pt`` of the same network when it exists, else a one-iteration imitator
  trained here: its weights do not change the throughput).

Usage: python benchmarks/train_throughput.py [--iterations 4] [--num-envs 256] [--threads 0]
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import torch
from omegaconf import OmegaConf

from maniptrans.config import (
    CollectorConfig,
    ImitatorStageConfig,
    LoggerConfig,
    NpzDataConfig,
    ResidualStageConfig,
    SimConfig,
    SyntheticDataConfig,
)
from maniptrans.data.loaders import load_data
from maniptrans.data.preprocess import single_side
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.reference import retargeted_inits
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.rl.train import TrainingRun, build_imitator_policy, build_residual_policy, train

ROOT = Path(__file__).resolve().parents[1]


def algo_preset(name: str):
    """``algo=<name>`` as the app composes it (``conf/algo/<name>.yaml`` over its schema), without the early stop."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from maniptrans.config import conf_dir, register_configs

    register_configs()
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"algo={name}", "algo.early_stop_slope=null"])
    return cfg.algo


def run(env, policy, algo, stage_cfg, meta: dict, iterations: int, run_dir: Path) -> dict:
    """Train for ``iterations`` PPO iterations (no checkpoints on the way, no evaluation)."""
    frames = env.cfg.num_envs * algo.horizon * iterations
    stage_cfg = OmegaConf.merge(stage_cfg, {"total_frames": frames, "checkpoint_every": 10**6})
    collector, logger = OmegaConf.structured(CollectorConfig()), OmegaConf.structured(LoggerConfig(progress=False))
    return train(TrainingRun(env, policy, algo, collector, logger, stage_cfg, run_dir, meta))


def row(task: str, net: str, result: dict) -> str:
    t = result["time_s"]
    total = sum(t.values()) or 1.0
    return (
        f"{task:>9}{net:>9}{result['frames_per_s']:>12,.0f}"
        f"{t['simulation'] / total:>12.0%}{t['inference'] / total:>11.0%}{t['update'] / total:>9.0%}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--iterations", type=int, default=4)
    ap.add_argument("--num-envs", type=int, default=256)
    ap.add_argument("--threads", type=int, default=0, help="physics and torch threads (0: all cores)")
    args = ap.parse_args()
    threads = args.threads or os.cpu_count()
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    emb = load_embodiment("inspire")
    sim = OmegaConf.structured(SimConfig(threads=threads))
    hand_only = [
        single_side(s, "right")
        for s in load_data(OmegaConf.structured(SyntheticDataConfig(kind="hand_only", num_sequences=8, seconds=4.0)))
    ]
    sample = load_data(
        OmegaConf.structured(NpzDataConfig(path=str(ROOT / "datasets" / "samples"), sequences=["grasp_lift_box"]))
    )
    inits_imitator = retargeted_inits(emb, hand_only, ["right"])
    inits_residual = retargeted_inits(emb, sample, ["right"])
    print(
        f"inspire right hand, {args.num_envs} envs, {args.iterations} PPO iterations per row, {threads} threads, "
        f"{os.cpu_count()} CPUs"
    )
    print(f"{'task':>9}{'network':>9}{'frames/s':>12}{'simulation':>12}{'inference':>11}{'update':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for net in ("ppo_cpu", "ppo"):
            algo = algo_preset(net)
            stage = ImitatorStageConfig()
            stage.env.num_envs = args.num_envs
            icfg = OmegaConf.structured(stage)
            env = TrackingEnv(emb, hand_only, icfg.env, sim, ["right"], inits_imitator)
            meta = {"task": "imitator", "embodiment": "inspire", "side": "right"}
            policy = build_imitator_policy(env, algo.network)
            result = run(env, policy, algo, icfg, meta, args.iterations, Path(tmp) / f"imitator_{net}")
            print(row("imitator", net, result), flush=True)
            bundled = ROOT / "embodiments" / "inspire" / "imitator_right.pt"
            imitator = result["checkpoint"]
            if bundled.exists() and torch.load(bundled, weights_only=False)["meta"]["network"]["trunk"] == list(
                algo.network.trunk
            ):
                imitator = str(bundled)
            rstage = ResidualStageConfig()
            rstage.env.task, rstage.env.num_envs = "residual", args.num_envs
            rcfg = OmegaConf.structured(rstage)
            renv = TrackingEnv(emb, sample, rcfg.env, sim, ["right"], inits_residual)
            policy = build_residual_policy(renv, algo.network, {"right": imitator})
            rmeta = {"task": "residual", "embodiment": "inspire", "sides": ["right"]}
            result = run(renv, policy, algo, rcfg, rmeta, args.iterations, Path(tmp) / f"residual_{net}")
            print(row("residual", net, result), flush=True)


if __name__ == "__main__":
    main()
