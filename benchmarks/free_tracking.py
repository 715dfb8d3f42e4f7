"""How well the simulated hand tracks a clip's hand motion with its object removed: the floor under E_ft that the
control leaves, apart from any grasp.

For each clip of a ``tracks`` folder (the transfer suite's, ``<suite out>/clips``) and each of its hands, the object
is removed and two deterministic rollouts run from frame 0, with the settings of the main job's evaluations:

- ``retarget PD``: Retarget-Only (the joints at the retargeted angles, the wrist PD-driven to the retargeted root);
- ``imitator``: the bundled imitator of that hand (``embodiments/<hand>/imitator_<side>.pt``, or ``--imitators``).

Per rollout it prints the frames survived, E_ft (cm; against the reference fingertips, as Table 1), the kinematic
floor (the retargeting's own fingertip error over the same frames, no physics), and how far the simulated hand sits
from the retargeted pose: the root position (cm) and rotation (deg), and the mean joint angle (rad). A rollout's E_ft
above the floor is what tracking with these actuators, gains and policies costs; a transfer's E_ft sits on it.

Usage: python benchmarks/free_tracking.py <tracks folder> [--only single_box_2s,...] [--embodiment inspire]
    [--imitators DIR] [--unit-scale 0.001]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf
from tensordict import TensorDict

from maniptrans.config import EnvConfig, SimConfig, TracksDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.preprocess import single_side
from maniptrans.data.schema import Sequence
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.config import evaluation_env_config
from maniptrans.envs.reference import retargeted_inits
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.eval.metrics import score
from maniptrans.eval.rollout import record_rollouts
from maniptrans.geometry import quat_angle
from maniptrans.retarget import retarget_sequence
from maniptrans.rl.loading import load_policy

ROOT = Path(__file__).resolve().parents[1]


def hand_alone(seq: Sequence, side: str) -> Sequence:
    """One hand of ``seq``, without its objects."""
    one = single_side(seq, side)
    empty = TensorDict({}, batch_size=one.batch_size)
    return Sequence(hands=one.hands, objects=empty, name=f"{seq.name}_{side}", fps=one.fps, batch_size=one.batch_size)


def track(emb, seq: Sequence, side: str, policy_of, retargeted) -> dict[str, float]:
    """One deterministic rollout of ``policy_of(env)`` on the hand-alone ``seq``, scored against the retargeting."""
    # the imitator task with the retargeted action as an extra group: what an imitator trained with
    # stage.base=retarget reads (the others ignore it)
    env_cfg = evaluation_env_config(OmegaConf.structured(EnvConfig(task="imitator_retarget")), 1)
    sim = OmegaConf.structured(SimConfig(threads=1))
    env = TrackingEnv(emb, [seq], env_cfg, sim, [side], retargeted_inits(emb, [seq], [side]))
    rollout = record_rollouts(env, policy_of(env), "probe", None, [seq])[0]
    hand, T = rollout.hands[side], rollout.hands[side].tips.shape[0]
    rot = quat_angle(torch.as_tensor(hand.state[:, 3:7]), retargeted.root_quat[:T].to(torch.float64))
    return {
        "frames": T,
        "E_ft": score(rollout).E_ft,
        "floor": 100 * float(retargeted.fingertip_error[:T].nanmean()),
        "root_cm": 100 * float(np.linalg.norm(hand.state[:, :3] - retargeted.root_pos[:T].numpy(), axis=-1).mean()),
        "rot_deg": float(torch.rad2deg(rot).mean()),
        "joint_rad": float(np.abs(hand.q - retargeted.q[:T].numpy()).mean()),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("clips", type=Path, help="a tracks folder (e.g. <transfer suite out>/clips)")
    ap.add_argument("--only", default="", help="comma-separated clip names (default: all)")
    ap.add_argument("--embodiment", default="inspire")
    ap.add_argument("--imitators", type=Path, default=None, help="folder with imitator_<side>.pt (default: bundled)")
    ap.add_argument("--unit-scale", type=float, default=0.001, help="the clips' unit (the suite's: mm)")
    args = ap.parse_args()
    torch.set_num_threads(1)
    emb = load_embodiment(args.embodiment)
    imitators = args.imitators or ROOT / "embodiments" / emb.name
    data = OmegaConf.structured(TracksDataConfig(path=str(args.clips), unit_scale=args.unit_scale))
    seqs = {s.name: s for s in load_data(data)}
    names = [n for n in args.only.split(",") if n] or sorted(seqs)
    if missing := [n for n in names if n not in seqs]:
        raise SystemExit(f"--only: no clips {missing} in {args.clips}; it has {sorted(seqs)}")
    methods = {
        "retarget PD": lambda side: RetargetOnlyPolicy,
        "imitator": lambda side: lambda env: load_policy(imitators / f"imitator_{side}.pt", env),
    }
    print(f"{emb.name}, hands alone (objects removed), deterministic rollouts from frame 0")
    cols = ("frames", "E_ft", "floor", "root_cm", "rot_deg", "joint_rad")
    print(f"{'clip':<20}{'side':<7}{'method':<13}" + "".join(f"{c:>11}" for c in cols))
    totals: dict[str, list[dict]] = {m: [] for m in methods}
    for name in names:
        for side in seqs[name].sides:
            seq = hand_alone(seqs[name], side)
            retargeted = retarget_sequence(seq, emb, None, sides=[side])[side]
            for method, policy in methods.items():
                r = track(emb, seq, side, policy(side), retargeted)
                totals[method].append(r)
                values = "".join(f"{r[c]:>11.0f}" if c == "frames" else f"{r[c]:>11.2f}" for c in cols)
                print(f"{name:<20}{side:<7}{method:<13}{values}", flush=True)
    for method, rows in totals.items():
        means = "".join(f"{'':>11}" if c == "frames" else f"{np.mean([r[c] for r in rows]):>11.2f}" for c in cols)
        print(f"{'mean':<27}{method:<13}{means}")


if __name__ == "__main__":
    main()
