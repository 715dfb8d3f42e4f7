"""Wall time until the residual policy first succeeds, on the bundled 60-frame single-hand sample (Inspire).

Runs the main job's training (``python -m maniptrans stage=transfer``: the residual stage on ``grasp_lift_box``
on top of the bundled imitator) with a deterministic evaluation rollout every ``--eval-every`` PPO iterations,
and stops at the first one that succeeds by the paper's criteria (REFERENCE.md section 9: E_r < 30 deg,
E_t < 3 cm, E_j < 8 cm, E_ft < 6 cm, no early termination). Prints that wall time (of training, the periodic
evaluations included), the frames it took, and the final policy's E_r/E_t/E_j/E_ft. The paper reports about
15 minutes on an RTX 4090 for such a sequence.

Usage: python benchmarks/transfer_time.py [--embodiment inspire] [--max-frames 1000000] [--eval-every 2]
                                          [overrides ...]   (extra Hydra overrides, e.g. stage.base=imitator_wrist)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--embodiment", default="inspire")
    ap.add_argument("--sequence", default="grasp_lift_box")
    ap.add_argument("--max-frames", type=int, default=1_000_000)
    ap.add_argument("--eval-every", type=int, default=2)
    ap.add_argument("--num-envs", type=int, default=None, help="default: the transfer stage's")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides of the transfer (e.g. stage.base=...)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "transfer"
        cmd = [
            sys.executable,
            "-m",
            "maniptrans",
            "stage=transfer",
            f"embodiment={args.embodiment}",
            f"stage.sequence={args.sequence}",
            f"stage.total_frames={args.max_frames}",
            f"stage.eval_every={args.eval_every}",
            "stage.stop_on_success=true",
            "stage.outputs=[]",
            "logger.progress=false",
            f"hydra.run.dir={run_dir}",
        ]
        if args.num_envs:
            cmd.append(f"stage.env.num_envs={args.num_envs}")
        cmd += args.overrides
        t = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, env={**os.environ, "HYDRA_FULL_ERROR": "1"}, text=True)
        total = time.perf_counter() - t
        if proc.returncode != 0:
            raise SystemExit(f"transfer failed (exit {proc.returncode})")
        result = json.loads((run_dir / "result.json").read_text())
    first, ev = result.get("first_success"), result["eval"]
    fps = result["frames_per_s"]
    print(f"\n{args.embodiment}, {args.sequence}: {os.cpu_count()} CPUs, {fps:.0f} training frames/s")
    if first:
        print(
            f"first successful deterministic rollout after {first['wall_s']:.0f} s of training "
            f"({first['frames']:,} frames, iteration {first['iteration']}); whole run {total:.0f} s"
        )
    else:
        print(f"no successful rollout within {result['frames']:,} frames ({result['wall_s']:.0f} s of training)")
    print(
        f"final policy: E_r {ev.get('E_r_deg', float('nan')):.2f} deg, E_t {ev.get('E_t_cm', float('nan')):.2f} cm, "
        f"E_j {ev['E_j_cm']:.2f} cm, E_ft {ev['E_ft_cm']:.2f} cm, reached the end {ev['reached_end_rate']:.0%}"
    )
    print("paper: about 15 min on an RTX 4090 for a 60-frame single-hand sequence")
    # the last whitespace table, for benchmarks/revision_compare.py (nan: no success within the budget)
    print(f"\n{'sequence':>16}{'success_s':>11}{'success_frames':>16}{'train_fps':>11}{'run_s':>8}")
    hit_s, hit_frames = (first["wall_s"], first["frames"]) if first else (float("nan"), float("nan"))
    print(f"{args.sequence:>16}{hit_s:>11.1f}{hit_frames:>16.0f}{fps:>11.0f}{total:>8.1f}")


if __name__ == "__main__":
    main()
