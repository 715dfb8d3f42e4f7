"""Environment throughput vs raw physics, side by side in one run (bimanual Inspire scene with an object).

For each ``num_envs``: raw ``mujoco.batch`` physics frames/s on the env's own scene from the env's own start
states (``substeps`` physics steps per frame, the env's initial controls), our env's frames/s (zero actions, no
policy, resets of finished envs included), and their ratio; the same physics timed inside the env (its own
trajectory: "in-env physics") and the env's share of it; plus the memory per env. Target: env/raw >= 0.7 at 256 envs.

Usage: python benchmarks/env_throughput.py [--num-envs 64 256 1024] [--frames 64] [--task residual]
"""

from __future__ import annotations

import argparse
import os
import time

import mujoco.batch
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig, SyntheticDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv


def rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def bimanual_sequence():
    cfg = OmegaConf.structured(
        SyntheticDataConfig(kind="hand_object", tasks=["bimanual_lift"], num_sequences=1, seconds=3.0, seed=0)
    )
    return load_data(cfg)[0]


def raw_frames_per_s(env: TrackingEnv, frames: int, substeps: int) -> float:
    """Raw physics from the env's own states (hands and objects where its episodes start), zero controls."""
    num_envs = env.cfg.num_envs
    env.reset()
    batch = mujoco.batch.Batch(env.scene.model, num_envs, nthread=0, persistent=True)
    for name in ("qpos", "qvel", "ctrl"):
        batch.bind(name)[:] = getattr(env.backend, name).numpy()
    batch.forward()
    t = time.perf_counter()
    for _ in range(frames):
        batch.step(nstep=substeps)
    return num_envs * frames / (time.perf_counter() - t)


def env_frames_per_s(env: TrackingEnv, frames: int) -> tuple[float, float]:
    """Env frames/s, and the frames/s of the physics calls inside it (the same trajectory, physics only)."""
    physics = [0.0]
    step = env.backend.step

    def timed_step(nsub):
        t0 = time.perf_counter()
        out = step(nsub)
        physics[0] += time.perf_counter() - t0
        return out

    env.backend.step = timed_step
    td = env.reset()
    zeros = torch.zeros(env.cfg.num_envs, env.action_dim)
    for _ in range(4):
        td["action"] = zeros
        td = env.step(td)["next"]
    physics[0] = 0.0
    t = time.perf_counter()
    for _ in range(frames):
        td["action"] = zeros
        out = env.step(td)["next"]
        td = env.reset(out.select("done").update({"_reset": out["done"]})) if out["done"].any() else out
    n = env.cfg.num_envs * frames
    return n / (time.perf_counter() - t), n / physics[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--num-envs", type=int, nargs="+", default=[64, 256, 1024])
    ap.add_argument("--frames", type=int, default=64)
    ap.add_argument("--task", default="residual", choices=["imitator", "residual"])
    args = ap.parse_args()
    torch.set_num_threads(1)  # the physics thread pool uses the cores; torch work here is small
    emb, sim, seq = load_embodiment("inspire"), OmegaConf.structured(SimConfig()), bimanual_sequence()
    print(
        f"bimanual inspire + {seq.object_names}, task={args.task}, {os.cpu_count()} CPUs, "
        f"{sim.substeps} substeps of {sim.timestep:.4f} s per frame"
    )
    print(
        f"{'num_envs':>9}{'raw frames/s':>15}{'in-env physics':>16}{'env frames/s':>15}{'env/raw':>9}"
        f"{'env/physics':>13}{'MB/env':>9}"
    )
    for n in args.num_envs:
        before = rss_mb()
        env = TrackingEnv(emb, [seq], OmegaConf.structured(EnvConfig(task=args.task, num_envs=n)), sim)
        per_env = (rss_mb() - before) / n
        env_fps, physics_fps = env_frames_per_s(env, args.frames)
        raw_fps = raw_frames_per_s(env, args.frames, sim.substeps)
        print(
            f"{n:>9}{raw_fps:>15,.0f}{physics_fps:>16,.0f}{env_fps:>15,.0f}{env_fps / raw_fps:>9.2f}"
            f"{env_fps / physics_fps:>13.2f}{per_env:>9.3f}"
        )
        del env


if __name__ == "__main__":
    main()
