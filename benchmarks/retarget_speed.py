"""Retargeting speed against accuracy: wall time and fingertip error of optimiser budgets, side by side.

Each row runs the same batched keypoint IK (``maniptrans.retarget``) with a different number of Adam steps, on
one thread, on (a) a MANO stand-in (the articulated MANO hand's keypoints along a smooth random in-limit motion,
60 fps) and (b) the real MediaPipe track in the reference folder when it is there. Printed: seconds, the speed-up
over the ``x1`` budget measured in the same run, and the mean / 95th-percentile fingertip error (cm).

    python benchmarks/retarget_speed.py [--embodiment inspire] [--frames 400] [--track PATH]
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import torch
from omegaconf import OmegaConf

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.synthetic.fk_motion import mano_standin
from maniptrans.embodiments import load_embodiment
from maniptrans.retarget import RetargetSettings, retarget_keypoints

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_TRACK = ROOT.parent / "shared" / "data" / "human" / "dex_retargeting_mediapipe" / "human_joint_right.npy"
#: budget name -> fraction of the x1 budget's Adam steps (iterations, first_frame_iterations, rescue_iterations)
BUDGETS = {"x1": 1.0, "x1/2": 0.5, "x1/4": 0.25, "x1/8": 0.125}
X1 = RetargetSettings(iterations=150, first_frame_iterations=400, rescue_iterations=150)


def budget(fraction: float) -> RetargetSettings:
    return dataclasses.replace(
        X1,
        iterations=max(int(X1.iterations * fraction), 1),
        first_frame_iterations=max(int(X1.first_frame_iterations * fraction), 1),
        rescue_iterations=max(int(X1.rescue_iterations * fraction), 1),
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--embodiment", default="inspire")
    p.add_argument("--frames", type=int, default=400, help="frames of the MANO stand-in")
    p.add_argument("--track", type=Path, default=DEFAULT_TRACK)
    a = p.parse_args()
    torch.set_num_threads(1)
    hand = load_embodiment(a.embodiment).hand("right")
    inputs = {f"stand-in ({a.frames} frames)": mano_standin(a.frames, seed=1).hands["right"]}
    if a.track.is_file():
        seq = load_data(OmegaConf.structured(KeypointsDataConfig(path=str(a.track))))[0]
        inputs[f"real track ({seq.num_frames} frames)"] = seq.hands["right"]
    else:
        print(f"(real track not found at {a.track}: stand-in only)")
    print(
        f"retargeting speed, {a.embodiment} right hand, 1 thread; defaults: {RetargetSettings().iterations} steps/pass"
    )
    print("| input | budget | Adam steps/pass | s | speed-up | tip error mean (cm) | tip error p95 (cm) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for label, h in inputs.items():
        base = None
        for name, fraction in BUDGETS.items():
            s = budget(fraction)
            t = time.perf_counter()
            r = retarget_keypoints(hand, h.joints, h.wrist_pos, h.wrist_quat, s)
            dt = time.perf_counter() - t
            base = base or dt
            err = r.fingertip_error[torch.isfinite(r.fingertip_error)] * 100
            print(
                f"| {label} | {name} | {s.iterations} | {dt:.2f} | {base / dt:.1f}x | {err.mean():.3f} | "
                f"{err.quantile(0.95):.2f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
