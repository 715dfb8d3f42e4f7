"""Can a hand hold the object by tracking the reference alone? Retarget-Only per clip and hand, no learning.

For each sequence with objects and each hand, the retargeted reference is replayed through the PD controller
(``RetargetOnlyPolicy``, terminations off) and the script prints:

- ``fails at``: the first frame where an object is more than 2 cm from its reference (the evaluation's object
  termination threshold);
- ``held``: the share of the frames where the reference lifts an object (more than 1 cm above its first pose) in
  which the simulated object is within 2 cm of it;
- ``contacts``: mean whole-hand contact points with the objects over those frames.

A clip whose object no hand holds, not even the articulated MANO hand (the human's own), gives the residual policy
a grasp to invent rather than to correct: a check of a dataset's grasps before spending training on it.

    python benchmarks/reference_hold.py                                   # the bundled samples, inspire and mano
    python benchmarks/reference_hold.py --hands inspire,mano,shadow data=tracks data.path=clips/ data.unit_scale=0.001
    python benchmarks/reference_hold.py --hands inspire --closure-bias 0.3 --skip-joints 0   # squeeze while grasping
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "egl")


def hold_stats(
    env, lift: float = 0.01, tolerance: float = 0.02, closure_bias: float = 0.0, skip_joints: tuple[int, ...] = ()
) -> dict[str, float | int | None]:
    """Roll out Retarget-Only in a one-env evaluation env; see the module docstring for the fields.

    ``closure_bias`` (action units, joint range / 2 each) is added to every finger joint's action except
    ``skip_joints`` (indices into the hand's joints, e.g. a thumb's sideways yaw) while at least two reference
    fingertips of that hand are within 2 cm of the object: a uniform squeeze on top of the capture's grasp.
    """
    import torch

    from maniptrans.eval.baselines import RetargetOnlyPolicy

    policy, td = RetargetOnlyPolicy(env), env.reset()
    start_z = env.reference(env.t)["obj_pos"][0, :, 2].clone()
    fails_at, lifted, held, contacts = None, 0, 0, 0.0
    H = len(env.sides)
    mask = torch.ones(env.n_joints, dtype=torch.bool)
    mask[list(skip_joints)] = False
    with torch.no_grad():
        for _ in range(int(env.bank.length[0]) - 1):
            td = policy(td)
            if closure_bias:
                a = td["action"].view(H, 6 + env.n_joints)
                grasping = (env.reference(env.t + 1)["tip_dist"][0] < 0.02).sum(-1) >= 2  # (H,)
                joints = a[:, 6:]
                joints[:, mask] = torch.where(
                    grasping[:, None], (joints[:, mask] + closure_bias).clamp(-1, 1), joints[:, mask]
                )
                td["action"] = a.reshape(1, -1)
            td = env.step(td)["next"]
            ref, s = env.reference(env.t), env.state
            err = float((s.obj_pos[0] - ref["obj_pos"][0]).norm(dim=-1).max())
            if fails_at is None and err > tolerance:
                fails_at = int(env.t[0])
            if bool((ref["obj_pos"][0, :, 2] - start_z > lift).any()):
                lifted += 1
                held += err <= tolerance
                contacts += float(s.hand_contacts[0].sum()) if s.hand_contacts is not None else 0.0
    return {
        "fails_at": fails_at,
        "length": int(env.bank.length[0]),
        "lifted": lifted,
        "held": held / lifted if lifted else float("nan"),
        "contacts": contacts / lifted if lifted else float("nan"),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hands", default="inspire,mano", help="comma-separated embodiments")
    ap.add_argument("--only", default="", help="comma-separated sequence names (default: every one with objects)")
    ap.add_argument("--closure-bias", type=float, default=0.0, help="squeeze (action units) while grasping")
    ap.add_argument("--skip-joints", default="", help="comma-separated joint indices the squeeze leaves alone")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides choosing the data (default: the bundled samples)")
    args = ap.parse_args()

    from omegaconf import OmegaConf

    from maniptrans.app import load_embodiment_from_cfg
    from maniptrans.config import compose_config
    from maniptrans.data.loaders import load_data
    from maniptrans.envs.config import evaluation_env_config
    from maniptrans.envs.reference import retargeted_inits
    from maniptrans.envs.tracking import TrackingEnv

    only = [n for n in args.only.split(",") if n]
    print(f"{'sequence':<22}{'hand':<10}{'fails at':>10}{'lifted frames':>15}{'held':>7}{'contacts':>10}")
    seqs = None
    for hand in args.hands.split(","):
        cfg = compose_config(["stage=transfer", f"embodiment={hand}", *args.overrides])
        emb = load_embodiment_from_cfg(cfg)
        if seqs is None:
            seqs = [s for s in load_data(cfg.data) if s.object_names and (not only or s.name in only)]
            if not seqs:
                raise SystemExit(f"no sequence with objects in data '{cfg.data.name}' (filter: {only or 'none'})")
        env_cfg = OmegaConf.merge(evaluation_env_config(cfg.stage.env, 1), {"check_after": 10**9})
        for seq in seqs:
            env = TrackingEnv(
                emb, [seq], env_cfg, cfg.sim, seq.sides, retargeted_inits(emb, [seq], seq.sides), cfg.objects
            )
            skip = tuple(int(i) for i in args.skip_joints.split(",") if i)
            r = hold_stats(env, closure_bias=args.closure_bias, skip_joints=skip)
            fails = f"{r['fails_at']}/{r['length']}" if r["fails_at"] is not None else f"-/{r['length']}"
            print(
                f"{seq.name:<22}{hand:<10}{fails:>10}{r['lifted']:>15}{r['held']:>7.0%}{r['contacts']:>10.1f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
