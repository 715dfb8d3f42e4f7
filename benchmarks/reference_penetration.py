"""How deep the retargeted reference puts the robot hand inside the objects, measured by MuJoCo's own contacts.

For each clip with objects and each hand, every frame's retargeted hand pose (the reference the env tracks and
starts its episodes from) is placed with the objects at their reference poses, and MuJoCo's collision detection
gives the deepest hand-object penetration. Frames are split by the object's state (``held_weight`` of its
height: 1, held off its support, or 0, resting; the ramps between are left out), and the script prints per clip
and hand the deepest and mean penetration in each state and the share of resting frames where the hand sits more
than ``--deep`` mm inside.

A PD-tracked hand pushes wherever its reference sits: a reference deep inside a resting object shoves it before
the grasp and drags it off after the human lets go. ``embodiment.retarget.clearance_weight`` (README, "Measured
departures") trades keypoint error for clearance; run the script with and without it to see the trade:

    python benchmarks/reference_penetration.py embodiment=shadow data=tracks data.path=<clips> data.unit_scale=0.001
    python benchmarks/reference_penetration.py embodiment=shadow ... embodiment.retarget.clearance_weight=1
    [--only single_cyl_4s,...] [--deep 5]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np


def penetration_per_frame(env) -> np.ndarray:
    """``(T,)`` the deepest penetration (m, 0 when none) of any hand geom into any object at each reference frame
    of the env's first sequence, with the hands at their retargeted poses and the objects at their reference."""
    qpos, _, _ = env._start_states(env.bank.unpack(env.bank.table()), noise=False)
    m = env.scene.model
    d = mujoco.MjData(m)
    objects = set(env.object_geoms.tolist())
    hand_bodies = {
        b
        for b in range(m.nbody)
        if any(n in (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) or "") for n in ("right/", "left/"))
    }
    T = int(env.bank.length[0])
    depth = np.zeros(T)
    for t in range(T):
        d.qpos[:] = qpos[t].numpy()
        mujoco.mj_forward(m, d)
        for c in d.contact[: d.ncon]:
            a, b = int(c.geom1), int(c.geom2)
            pair = (a in objects, b in objects)
            if pair[0] == pair[1]:
                continue
            hand_geom = b if pair[0] else a
            if m.geom_bodyid[hand_geom] in hand_bodies:
                depth[t] = max(depth[t], -float(c.dist))
    return depth


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", default="", help="comma-separated sequence names (default: every one with objects)")
    ap.add_argument("--deep", type=float, default=5.0, help="mm of penetration counted as deep while resting")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides choosing the hand and the data")
    args = ap.parse_args()

    import torch
    from omegaconf import OmegaConf

    from maniptrans.app import load_embodiment_from_cfg
    from maniptrans.config import compose_config
    from maniptrans.data.loaders import load_data
    from maniptrans.data.preprocess import held_weight
    from maniptrans.envs.config import evaluation_env_config
    from maniptrans.envs.reference import retargeted_inits
    from maniptrans.envs.tracking import TrackingEnv
    from maniptrans.retarget.sequence import embodiment_settings

    torch.set_num_threads(1)
    cfg = compose_config(["stage=transfer", *args.overrides])
    emb = load_embodiment_from_cfg(cfg)
    only = [n for n in args.only.split(",") if n]
    seqs = [s for s in load_data(cfg.data) if s.object_names and (not only or s.name in only)]
    if not seqs:
        raise SystemExit(f"no sequence with objects in data '{cfg.data.name}' (filter: {only or 'none'})")
    weight = embodiment_settings(emb).clearance_weight
    print(f"{emb.name}, object clearance weight {weight:g}: penetration (mm) of the retargeted hands into the objects")
    deep_col = f"rest >{args.deep:g}"
    print(f"{'sequence':<20}{'held max':>10}{'held mean':>11}{'rest max':>10}{'rest mean':>11}{deep_col:>10}")
    env_cfg = OmegaConf.merge(evaluation_env_config(cfg.stage.env, 1), {"check_after": 10**9})
    rest_all = []
    for seq in seqs:
        for side in seq.sides:
            env = TrackingEnv(emb, [seq], env_cfg, cfg.sim, [side], retargeted_inits(emb, [seq], [side]), cfg.objects)
            depth = penetration_per_frame(env) * 1000
            held = np.zeros(len(depth))
            for name in seq.object_names:
                held = np.maximum(held, held_weight(seq.objects[name].pos[:, 2].double(), seq.fps).numpy())
            h, r = depth[held >= 1.0], depth[held <= 0.0]
            deep = float((r > args.deep).mean()) if len(r) else float("nan")
            rest_all.append(r)
            print(
                f"{seq.name + ' ' + side[0]:<20}{_max(h):>10.1f}{_mean(h):>11.1f}{_max(r):>10.1f}{_mean(r):>11.1f}"
                f"{deep:>10.0%}",
                flush=True,
            )
    rest = np.concatenate(rest_all)
    print(
        f"all hands: resting mean {_mean(rest):.1f} mm, resting frames deeper than {args.deep:g} mm: "
        f"{float((rest > args.deep).mean()):.0%}"
    )


def _max(x: np.ndarray) -> float:
    return float(x.max()) if x.size else float("nan")


def _mean(x: np.ndarray) -> float:
    return float(x.mean()) if x.size else float("nan")


if __name__ == "__main__":
    main()
