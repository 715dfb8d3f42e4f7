"""Environment throughput vs raw physics, side by side in one run (bimanual Inspire scene with an object).

For each ``num_envs`` the env runs ``--frames`` frames with zero actions (no policy), resetting finished envs as
TorchRL's collectors do (``step_and_maybe_reset``). A fresh persistent ``mujoco.batch.Batch`` on the same scene
replays exactly the physics calls of that run (``physics_replay.py``): the same start states, the same controls
before every step, the same resets to the same states (``reset`` + ``forward`` of those simulations), the same
per-simulation gravity and object friction as the curriculum sets them (``expand``), the same ``step`` stage. It
replays them every 16 frames of the env's run (about a second at 256 envs; the replay's time is not the env's), so
that both see the same minute of a VM whose speed drifts. The replay must end in the env's final state bit for bit,
or the script stops. Columns:

- ``raw frames/s``: that replay, physics only: the ceiling for this workload;
- ``raw fixed-ctrl``: the same batch stepped from the env's start states with constant controls and no resets
  (the cheaper motion of hands that neither move their fingers nor restart);
- ``env frames/s`` and ``env/raw``: our env (observations, rewards, terminations, resets, TensorDicts) over the
  replay; ``overhead``: the env's time per frame beyond the replay's physics (ms);
- ``in-run``: the share of the env's own run spent inside the physics calls (``batch.step``, ``reset``,
  ``forward``), timed in that run: env/raw without a second batch (the env's physics, whose data the env's own work
  between steps may have pushed out of the caches, counts as physics here, and as overhead in ``env/raw``);
- ``resets/frame``: envs reset per frame (with zero actions most episodes fail at the first check);
- ``MB/env``: resident memory per env.

``--compile`` sets ``env.compile`` (the step's terms through ``torch.compile``; compiling is not timed).
``--no-terminations`` holds the early terminations off, so episodes run to the end of the sequence as in a
well-trained rollout and resets are rare. Target (issue #4): env/raw >= 0.7 at 256 envs.

Usage: python benchmarks/env_throughput.py [--num-envs 64 256 1024] [--frames 64] [--task residual]
                                            [--no-terminations] [--compile] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import torch
from omegaconf import OmegaConf
from physics_replay import PhysicsRecorder, Replayer, fixed_ctrl_seconds

from maniptrans.config import EnvConfig, SimConfig, SyntheticDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv

#: frames the env runs before its replay catches up (about a second at 256 bimanual envs)
BLOCK = 16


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


def make_env(emb, seq, sim, task: str, num_envs: int, terminations: bool, compile: bool = False) -> TrackingEnv:
    cfg = EnvConfig(task=task, num_envs=num_envs, check_after=None if terminations else 10**9, compile=compile)
    return TrackingEnv(emb, [seq], OmegaConf.structured(cfg), sim)


def run_env(
    env: TrackingEnv, frames: int, threads: int | None = None, block: int = BLOCK
) -> tuple[float, float | None, int, PhysicsRecorder]:
    """Time ``frames`` zero-action frames with partial resets, recording every physics call; with ``threads``,
    replay them on a fresh batch of that many threads every ``block`` frames (:class:`Replayer`), so that the env
    and its replay run in the same minutes.

    Returns:
        The env's seconds, the replay's seconds (None without ``threads``), envs reset and the recording
        (:class:`PhysicsRecorder`: a copy of the controls per step, of the new states per reset, inside the timing,
        so the env's time is if anything overstated).
    """
    zeros = torch.zeros(env.cfg.num_envs, env.action_dim)
    td = env.reset()
    with PhysicsRecorder(env.backend) as recorder:
        replayer = None if threads is None else Replayer(env.scene.model, recorder, threads)
        env._applied_scales = None  # the curriculum's current per-env gravity and object friction are recorded
        env._apply_curriculum()
        resets, seconds = 0, 0.0
        for first in range(0, frames, block):
            t = time.perf_counter()
            for _ in range(min(block, frames - first)):
                td["action"] = zeros
                out, td = env.step_and_maybe_reset(td)  # as TorchRL's collectors step and reset
                resets += int(out["next", "done"].sum())
            seconds += time.perf_counter() - t
            if replayer is not None:
                replayer.catch_up()
    if replayer is not None:
        replayer.check(env.backend.qpos.numpy())
    return seconds, None if replayer is None else replayer.seconds, resets, recorder


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--num-envs", type=int, nargs="+", default=[64, 256, 1024])
    ap.add_argument("--frames", type=int, default=64)
    ap.add_argument("--task", default="residual", choices=["imitator", "residual"])
    ap.add_argument("--no-terminations", action="store_true", help="episodes end only at the end of the sequence")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each; the medians are printed")
    ap.add_argument("--compile", action="store_true", help="env.compile=true: the step's terms via torch.compile")
    args = ap.parse_args()
    torch.set_num_threads(1)  # the physics thread pool uses the cores; the env's torch work is small
    emb, sim, seq = load_embodiment("inspire"), OmegaConf.structured(SimConfig()), bimanual_sequence()
    threads = sim.threads
    print(
        f"bimanual inspire + {seq.object_names}, task={args.task}, compile={args.compile}, terminations "
        f"{'off' if args.no_terminations else 'on'}, {os.cpu_count()} CPUs, {sim.substeps} substeps of "
        f"{sim.timestep:.4f} s per frame, medians of {args.repeats} runs of {args.frames} frames"
    )
    print(
        f"{'num_envs':>9}{'raw frames/s':>14}{'raw fixed-ctrl':>16}{'env frames/s':>14}{'env/raw':>9}"
        f"{'in-run':>8}{'overhead ms':>13}{'resets/frame':>14}{'MB/env':>8}"
    )
    for n in args.num_envs:
        before = rss_mb()
        env = make_env(emb, seq, sim, args.task, n, not args.no_terminations, args.compile)
        per_env = (rss_mb() - before) / n
        run_env(env, 4)  # warm-up (and compilation with --compile)
        env_s, raw_s, fixed_s, in_run, resets = [], [], [], [], 0
        for _ in range(args.repeats):
            seconds, replayed, resets, recorder = run_env(env, args.frames, threads)
            env_s.append(seconds)
            in_run.append(recorder.physics_s / seconds)
            raw_s.append(replayed)
            fixed_s.append(fixed_ctrl_seconds(env.scene.model, recorder, threads, args.frames, sim.substeps))
        frames = n * args.frames
        env_t, raw_t, fixed_t = (statistics.median(x) for x in (env_s, raw_s, fixed_s))
        print(
            f"{n:>9}{frames / raw_t:>14,.0f}{frames / fixed_t:>16,.0f}{frames / env_t:>14,.0f}"
            f"{raw_t / env_t:>9.2f}{statistics.median(in_run):>8.2f}{(env_t - raw_t) / args.frames * 1e3:>13.2f}"
            f"{resets / args.frames:>14.1f}"
            f"{per_env:>8.3f}"
        )
        del env


if __name__ == "__main__":
    main()
