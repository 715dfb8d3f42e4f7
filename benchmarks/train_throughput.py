"""End-to-end PPO training frames/s over raw physics frames/s of the same workload, side by side in one run.

Each row trains for ``--iterations`` PPO iterations through the project's own ``train()`` (TorchRL collector, GAE,
ClipPPOLoss) while every physics call of its env is recorded; then a fresh ``mujoco.batch.Batch`` with the same
threads replays exactly those calls (``physics_replay.py``: same states, controls, resets, gravity and friction,
bit for bit). Columns:

- ``train frames/s``: frames trained per second of the training loop (collection and updates);
- ``raw frames/s``: the replay, physics only: the floor for this scene, env count and thread budget;
- ``train/raw``: the headline ratio (issue #15's targets: >= 0.4 single-hand residual, >= 0.35 bimanual, ppo_cpu);
- ``in-run``: the same ratio against the physics timed inside the training run itself (its ``batch.step``,
  ``reset`` and ``forward`` calls), free of the speed drift of a VM between the run and its replay;
- ``simulation``, ``inference``, ``update``: shares of the training loop's wall time (physics and env code, policy
  inference while collecting, PPO update with GAE).

Rows (Inspire): ``imitator`` on synthetic right-hand clips (``data=hand_only``); ``residual`` on the bundled
single-hand ``grasp_lift_box``; ``bimanual`` (residual) on the bundled two-hand ``bimanual_lift``; each with
``algo=ppo_cpu`` and the paper's network (``algo=ppo``). The residual rows stand on the bundled imitators (their
frozen forward is a small share of the update).

A row's figures depend on what its policy learns in those iterations (how often its episodes end, how much
contact its physics solves), so two revisions that round anything differently train different policies and their
frames/s differ by up to 10% for that reason alone. ``--seeds 0,1,2`` trains every row once per seed (network
initialisation, sampling and the env's start frames) and prints each run, then a last table of the medians over
the seeds: compare revisions on that.

Usage: python benchmarks/train_throughput.py [--iterations 4] [--num-envs 128] [--threads 0]
                                             [--rows imitator,residual,bimanual] [--nets ppo_cpu,ppo] [--compile]
                                             [--collect-threads N] [--seeds 0]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
from pathlib import Path

import torch
from omegaconf import OmegaConf
from physics_replay import PhysicsRecorder, replay_seconds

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
    from maniptrans.config import compose_config

    return compose_config([f"algo={name}", "algo.early_stop_slope=null"]).algo


def run(
    env, policy, algo, stage_cfg, meta: dict, iterations: int, run_dir: Path, threads: int, collect_threads=None
) -> dict:
    """Train for ``iterations`` PPO iterations (no checkpoints on the way, no evaluation), recording the physics;
    then replay it. Adds ``raw_frames_per_s`` to the training summary."""
    frames = env.cfg.num_envs * algo.horizon * iterations
    stage_cfg = OmegaConf.merge(stage_cfg, {"total_frames": frames, "checkpoint_every": 10**6})
    collector = OmegaConf.structured(CollectorConfig())
    if collect_threads is not None:
        collector.torch_threads = collect_threads or None
    logger = OmegaConf.structured(LoggerConfig(progress=False))
    with PhysicsRecorder(env.backend) as recorder:
        result = train(TrainingRun(env, policy, algo, collector, logger, stage_cfg, run_dir, meta))
    seconds = replay_seconds(env.scene.model, recorder, threads, env.backend.qpos.numpy())
    result["raw_frames_per_s"] = recorder.steps * env.cfg.num_envs / seconds
    result["in_run_raw_frames_per_s"] = recorder.steps * env.cfg.num_envs / recorder.physics_s
    return result


HEADER = (
    f"{'task':>9}{'network':>9}{'train frames/s':>16}{'raw frames/s':>14}{'train/raw':>11}{'in-run':>8}"
    f"{'simulation':>12}{'inference':>11}{'update':>9}"
)


def figures(result: dict) -> dict[str, float]:
    """A run's columns: frames/s trained and replayed, their ratio, the phases' shares of the loop."""
    t = result["time_s"]
    total = sum(t.values()) or 1.0
    fps, raw = result["frames_per_s"], result["raw_frames_per_s"]
    shares = {k: t[k] / total for k in ("simulation", "inference", "update")}
    return {"fps": fps, "raw": raw, "ratio": fps / raw, "in_run": fps / result["in_run_raw_frames_per_s"], **shares}


def row(task: str, net: str, f: dict[str, float], prefix: str = "") -> str:
    return (
        f"{prefix}{task:>9}{net:>9}{f['fps']:>16,.0f}{f['raw']:>14,.0f}{f['ratio']:>11.2f}{f['in_run']:>8.2f}"
        f"{f['simulation']:>12.0%}{f['inference']:>11.0%}{f['update']:>9.0%}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--iterations", type=int, default=4)
    ap.add_argument("--num-envs", type=int, default=128, help="envs per row (the main job trains 128)")
    ap.add_argument("--threads", type=int, default=0, help="physics and torch threads (0: all cores)")
    ap.add_argument("--rows", default="imitator,residual,bimanual")
    ap.add_argument("--nets", default="ppo_cpu,ppo")
    ap.add_argument("--compile", action="store_true", help="stage.env.compile=true (compiling is not timed)")
    ap.add_argument(
        "--collect-threads",
        type=int,
        default=None,
        help="collector.torch_threads (default: the collector's default; 0: null, torch's own setting throughout)",
    )
    ap.add_argument("--seeds", default="0", help="train every row once per seed; the last table has the medians")
    args = ap.parse_args()
    seeds = [int(x) for x in args.seeds.split(",") if x]
    threads = args.threads or os.cpu_count()
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    emb = load_embodiment("inspire")
    sim = OmegaConf.structured(SimConfig(threads=threads))
    rows = [r for r in args.rows.split(",") if r]
    samples = {"residual": "grasp_lift_box", "bimanual": "bimanual_lift"}
    data, inits = {}, {}
    if "imitator" in rows:
        data["imitator"] = [
            single_side(s, "right")
            for s in load_data(
                OmegaConf.structured(SyntheticDataConfig(kind="hand_only", num_sequences=8, seconds=4.0))
            )
        ]
        inits["imitator"] = retargeted_inits(emb, data["imitator"], ["right"])
    for r in rows:
        if r in samples:
            npz = NpzDataConfig(path=str(ROOT / "datasets" / "samples"), sequences=[samples[r]])
            data[r] = load_data(OmegaConf.structured(npz))
            inits[r] = retargeted_inits(emb, data[r], data[r][0].sides)
    imitators = {side: str(ROOT / "embodiments" / "inspire" / f"imitator_{side}.pt") for side in ("right", "left")}
    print(
        f"inspire, {args.num_envs} envs, {args.iterations} PPO iterations per row, {threads} threads, "
        f"{os.cpu_count()} CPUs"
    )
    print(HEADER if len(seeds) == 1 else f"{'seed':>5}{HEADER}")
    medians = []
    with tempfile.TemporaryDirectory() as tmp:
        for net in [n for n in args.nets.split(",") if n]:
            algo = algo_preset(net)
            for r in rows:
                runs = [
                    train_row(args, r, net, algo, seed, emb, sim, data, inits, imitators, threads, tmp)
                    for seed in seeds
                ]
                for seed, f in zip(seeds, runs, strict=True):
                    print(row(r, net, f, "" if len(seeds) == 1 else f"{seed:>5}"), flush=True)
                medians.append(row(r, net, {k: statistics.median(f[k] for f in runs) for k in runs[0]}))
    if len(seeds) > 1:
        print(f"\nmedians over seeds {args.seeds}:")
        print(HEADER)
        print("\n".join(medians))


def train_row(args, r, net, algo, seed, emb, sim, data, inits, imitators, threads, tmp) -> dict[str, float]:
    """Train row ``r`` with network preset ``net`` from ``seed``; its :func:`figures`."""
    torch.manual_seed(seed)
    sides = data[r][0].sides
    if r == "imitator":
        stage = ImitatorStageConfig()
    else:
        stage = ResidualStageConfig()
        stage.env.task = "residual"
    stage.env.num_envs, stage.env.compile, stage.env.seed = args.num_envs, args.compile, seed
    cfg = OmegaConf.structured(stage)
    env = TrackingEnv(emb, data[r], cfg.env, sim, sides, inits[r])
    if r == "imitator":
        policy = build_imitator_policy(env, algo.network)
        meta = {"task": "imitator", "embodiment": "inspire", "side": "right"}
    else:
        policy = build_residual_policy(env, algo.network, {s: imitators[s] for s in sides})
        meta = {"task": "residual", "embodiment": "inspire", "sides": sides}
    if args.compile:  # compile the step's terms outside the timing (later runs load Inductor's cache)
        with torch.no_grad():
            env.rollout(2, policy.actor, break_when_any_done=False)
    result = run(
        env,
        policy,
        algo,
        cfg,
        meta,
        args.iterations,
        Path(tmp) / f"{r}_{net}_{seed}",
        threads,
        args.collect_threads,
    )
    return figures(result)


if __name__ == "__main__":
    main()
