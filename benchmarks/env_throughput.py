"""Environment throughput vs raw physics, side by side in one run (bimanual Inspire scene with an object).

For each ``num_envs`` the env runs ``--frames`` frames with zero actions (no policy), resetting finished envs as a
collector does. Then a fresh persistent ``mujoco.batch.Batch`` on the same scene replays exactly the physics calls
of that run: the same start states, the same controls before every step, the same resets to the same states
(``reset`` + ``forward`` of those simulations), the same per-simulation gravity and object friction as the
curriculum sets them (``expand``), the same ``step`` stage. The replay must end in the env's final state bit for
bit, or the script stops. Columns:

- ``raw frames/s``: that replay, physics only: the ceiling for this workload;
- ``raw fixed-ctrl``: the same batch stepped from the env's start states with constant controls and no resets
  (the cheaper motion of hands that neither move their fingers nor restart);
- ``env frames/s`` and ``env/raw``: our env (observations, rewards, terminations, resets, TensorDicts) over the
  replay; ``overhead``: the env's time per frame beyond the replay's physics (ms);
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

import mujoco
import mujoco.batch
import numpy as np
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig, SyntheticDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv

STAGE = mujoco.mjtStage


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


def run_env(env: TrackingEnv, frames: int) -> tuple[float, int, tuple[np.ndarray, ...], list[tuple]]:
    """Time ``frames`` zero-action frames with partial resets, recording every physics call.

    Returns:
        Seconds, envs reset, the state after the initial full reset ``(qpos, qvel, ctrl)`` and the calls (steps,
        resets, gravity and friction changes): the recording (a copy of the controls per step, of the new states
        per reset) is inside the timing, so the env's time is if anything overstated.
    """
    b, log = env.backend, []
    step, reset, set_gravity, set_friction = b.step, b.reset, b.set_gravity, b.set_geom_friction

    def logged_gravity(gravity):
        log.append(("gravity", gravity.numpy().copy()))
        set_gravity(gravity)

    def logged_friction(geoms, friction):
        log.append(("friction", geoms.numpy().copy(), friction.numpy().copy()))
        set_friction(geoms, friction)

    def logged_step(nsub):
        log.append(("step", b.ctrl.numpy().copy(), nsub))
        return step(nsub)

    def logged_reset(ids, qpos, qvel):
        reset(ids, qpos, qvel)
        idx = ids.numpy().copy()
        log.append(("reset", idx, b.qpos.numpy()[idx].copy(), b.qvel.numpy()[idx].copy()))

    zeros = torch.zeros(env.cfg.num_envs, env.action_dim)
    td = env.reset()
    start_state = tuple(getattr(b, k).numpy().copy() for k in ("qpos", "qvel", "ctrl"))
    # the curriculum's current per-env gravity and object friction, then every change of them
    env._applied_scales = None
    b.set_gravity, b.set_geom_friction = logged_gravity, logged_friction
    env._apply_curriculum()
    b.step, b.reset = logged_step, logged_reset
    resets, t = 0, time.perf_counter()
    for _ in range(frames):
        td["action"] = zeros
        out = env.step(td)["next"]
        done = out["done"]
        if done.any():
            resets += int(done.sum())
            td = env.reset(out.select("done").update({"_reset": done}))
        else:
            td = out
    seconds = time.perf_counter() - t
    b.step, b.reset, b.set_gravity, b.set_geom_friction = step, reset, set_gravity, set_friction
    return seconds, resets, start_state, log


def replay_batch(model, num_envs: int, start, log, threads: int) -> tuple[mujoco.batch.Batch, list[tuple]]:
    """A fresh persistent batch in the recorded start state, with per-simulation gravity and friction (as the env's
    curriculum has them), and the log of the calls to replay."""
    batch = mujoco.batch.Batch(model, num_envs, nthread=threads, persistent=True)
    gravity, friction = batch.expand("opt.gravity"), batch.expand("geom_friction")
    while log and log[0][0] in ("gravity", "friction"):  # the settings in force at the start
        apply_setting(log.pop(0), gravity, friction)
    for name, value in zip(("qpos", "qvel", "ctrl"), start, strict=True):
        batch.bind(name)[:] = value
    batch.forward()
    return batch, log


def apply_setting(entry: tuple, gravity: np.ndarray, friction: np.ndarray) -> None:
    if entry[0] == "gravity":
        gravity[:] = entry[1]
    else:
        friction[:, entry[1], 0] = entry[2]


def replay_seconds(model, num_envs: int, start, log, threads: int) -> tuple[float, np.ndarray]:
    """Seconds of raw physics for the recorded calls, and the final ``qpos`` (it matches the env's bit for bit)."""
    batch, log = replay_batch(model, num_envs, start, list(log), threads)
    qpos, qvel, ctrl = batch.bind("qpos"), batch.bind("qvel"), batch.bind("ctrl")
    gravity, friction = batch.expand("opt.gravity"), batch.expand("geom_friction")
    t = time.perf_counter()
    for entry in log:
        if entry[0] == "step":
            ctrl[:] = entry[1]
            batch.step(nstep=entry[2], stage=STAGE.mjSTAGE_VEL)
        elif entry[0] == "reset":
            _, idx, q, v = entry
            batch.reset(idx, stage=STAGE.mjSTAGE_NONE)
            qpos[idx], qvel[idx] = q, v
            batch.forward(idx, stage=STAGE.mjSTAGE_VEL)
        else:
            apply_setting(entry, gravity, friction)
    return time.perf_counter() - t, qpos.copy()


def fixed_ctrl_seconds(model, num_envs: int, start, log, frames: int, substeps: int, threads: int) -> float:
    batch, _ = replay_batch(model, num_envs, start, list(log), threads)
    t = time.perf_counter()
    for _ in range(frames):
        batch.step(nstep=substeps, stage=STAGE.mjSTAGE_VEL)
    return time.perf_counter() - t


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
        f"{'overhead ms':>13}{'resets/frame':>14}{'MB/env':>8}"
    )
    for n in args.num_envs:
        before = rss_mb()
        env = make_env(emb, seq, sim, args.task, n, not args.no_terminations, args.compile)
        per_env = (rss_mb() - before) / n
        run_env(env, 4)  # warm-up (and compilation with --compile)
        env_s, raw_s, fixed_s, resets = [], [], [], 0
        for _ in range(args.repeats):
            seconds, resets, start, log = run_env(env, args.frames)
            env_s.append(seconds)
            raw, final_qpos = replay_seconds(env.scene.model, n, start, log, threads)
            if not np.array_equal(final_qpos, env.backend.qpos.numpy()):
                raise RuntimeError("the replay did not reproduce the env's trajectory: the comparison is invalid")
            raw_s.append(raw)
            fixed_s.append(fixed_ctrl_seconds(env.scene.model, n, start, log, args.frames, sim.substeps, threads))
        frames = n * args.frames
        env_t, raw_t, fixed_t = (statistics.median(x) for x in (env_s, raw_s, fixed_s))
        print(
            f"{n:>9}{frames / raw_t:>14,.0f}{frames / fixed_t:>16,.0f}{frames / env_t:>14,.0f}"
            f"{raw_t / env_t:>9.2f}{(env_t - raw_t) / args.frames * 1e3:>13.2f}{resets / args.frames:>14.1f}"
            f"{per_env:>8.3f}"
        )
        del env


if __name__ == "__main__":
    main()
