"""Where a transfer's fingertip error (E_ft) comes from: per finger, touching the object or free, with and without
the residual, against the kinematic floor.

For each transfer run dir (``python -m maniptrans stage=transfer ...``, or a ``transfer_suite.py`` run under
``<out>/runs/<sequence>/<method>``), rolls out its policy deterministically from frame 0 on its sequence, with the
settings it was trained with (as ``stage=evaluate`` does), twice:

- ``policy``: the trained residual policy;
- ``base alone``: the same policy with its correction removed (the action is the base's: the frozen imitators for
  ManipTrans), which shows what the base tracks by itself over the frames it survives.

Per finger it prints the mean fingertip error (cm) over all frames, over the frames where that robot fingertip
touches the object (contact force above 0.05 N) and over the others, with the share of touching frames, and the
floor: the kinematic retargeting's error for that finger (``retarget_floor`` in the run's ``result.json``).

Usage: python benchmarks/tip_errors.py <run dir> [<run dir> ...] [--no-base]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, ObjectsConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.eval.evaluate import EnvSettings, Evaluation, checkpoint_jobs
from maniptrans.rl.residual import ResidualPolicyNet

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
TOUCH_N = 0.05  # contact force (N) above which a fingertip counts as touching


def rollout(run_dir: Path, base_only: bool):
    """The deterministic rollout of the run's checkpoint (its correction removed when ``base_only``)."""
    result = json.loads((run_dir / "result.json").read_text())
    ck_path = Path(result["checkpoint"])
    if not ck_path.is_absolute():
        ck_path = run_dir / ck_path
    emb = load_embodiment(
        OmegaConf.load(run_dir / "resolved_config.yaml").embodiment.name
        if (run_dir / "resolved_config.yaml").exists()
        else "inspire"
    )
    default = EnvSettings(
        OmegaConf.structured(EnvConfig()),
        OmegaConf.structured(SimConfig(threads=1)),
        OmegaConf.structured(ObjectsConfig()),
    )
    (method, seqs, make_policy, settings), *_ = checkpoint_jobs(
        OmegaConf.create({"checkpoints": [str(ck_path)]}), emb, {}, default
    )
    evaluation = Evaluation(emb, default)
    correct = ResidualPolicyNet.correct
    if base_only:
        ResidualPolicyNet.correct = lambda self, base, *groups: (base, correct(self, base, *groups)[1])
    try:
        evaluation.run(seqs, method, make_policy, settings)
    finally:
        ResidualPolicyNet.correct = correct
    return evaluation.rollouts[0], result.get("retarget_floor", {})


def report(name: str, r) -> dict[str, np.ndarray]:
    """Per hand and finger: all / touching / free fingertip errors (cm); returns each hand's ``(T, 5)`` errors."""
    state = f"terminated at frame {r.num_frames - 1} ({r.failure})" if r.terminated else "reached the end"
    print(f"  {name}: {r.num_frames} frames, {state}")
    errors = {}
    for side, hand in r.hands.items():
        err = errors[side] = np.linalg.norm(hand.tips - hand.ref_tips, axis=-1) * 100  # (T, 5) cm
        touch = np.linalg.norm(hand.tip_force, axis=-1) > TOUCH_N  # (T, 5)
        print(
            f"    {side}: E_ft {err.mean():.2f} cm; touching {touch.mean():.0%} of fingertip-frames "
            f"{_mean(err[touch]):.2f}, free {_mean(err[~touch]):.2f}"
        )
        for i, finger in enumerate(FINGERS):
            t = touch[:, i]
            print(
                f"      {finger:>7}: all {err[:, i].mean():5.2f}  touching ({t.mean():4.0%}) {_mean(err[t, i]):5.2f}  "
                f"free {_mean(err[~t, i]):5.2f}"
            )
    return errors


def _mean(x: np.ndarray) -> float:
    return float(x.mean()) if x.size else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path, help="transfer run dirs (with result.json and checkpoints/)")
    ap.add_argument("--no-base", action="store_true", help="skip the rollout of the base alone")
    args = ap.parse_args()
    torch.set_num_threads(1)
    for run_dir in args.runs:
        print(run_dir)
        r, floor = rollout(run_dir, base_only=False)
        errors = report("policy", r)
        if not args.no_base:
            base = rollout(run_dir, base_only=True)[0]
            report("base alone", base)
            T = base.num_frames
            same = ", ".join(f"{side} {err[:T].mean():.2f}" for side, err in errors.items())
            print(f"  policy over the base's {T} frames: E_ft {same} cm")
        per_finger = floor.get("E_ft_cm_per_finger")
        if per_finger:
            fingers = ", ".join(f"{f} {v:.2f}" for f, v in zip(FINGERS, per_finger, strict=False))
            print(f"  kinematic floor: E_ft {floor['E_ft_cm']:.2f} cm ({fingers})")


if __name__ == "__main__":
    main()
