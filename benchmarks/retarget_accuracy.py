"""Retargeting accuracy per embodiment: fingertip and keypoint errors (cm) and wall time.

Two human inputs: (a) the real MediaPipe track (``../shared/data/human/dex_retargeting_mediapipe``, skipped with a
message when absent) and (b) a MANO stand-in (the articulated MANO hand's keypoints along a smooth random in-limit
motion). Errors are absolute (metres as the paper; no scaling of the human data): a hand that cannot reach the
human keypoints (Allegro is about 2x human size and has no pinky) keeps the error of its best fit.

    python benchmarks/retarget_accuracy.py [--track PATH] [--embodiments inspire shadow allegro mano]
                                           [--coupling-weight W]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch
from omegaconf import OmegaConf

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.synthetic.fk_motion import mano_standin
from maniptrans.embodiments import load_embodiment
from maniptrans.retarget import RetargetSettings, retarget_sequence

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_TRACK = ROOT.parent / "shared" / "data" / "human" / "dex_retargeting_mediapipe" / "human_joint_right.npy"
EMBODIMENTS = ("inspire", "shadow", "allegro", "mano")


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--track", type=Path, default=DEFAULT_TRACK, help="21-keypoint track (.npy, MediaPipe order)")
    p.add_argument("--embodiments", nargs="+", default=list(EMBODIMENTS))
    p.add_argument("--max-frames", type=int, default=None, help="crop the real track (default: all frames)")
    p.add_argument("--standin-frames", type=int, default=600, help="frames of the MANO stand-in (60 fps)")
    p.add_argument("--seed", type=int, default=0, help="seed of the MANO stand-in motion")
    p.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's choice)")
    p.add_argument("--iterations", type=int, default=None, help="override RetargetSettings.iterations")
    p.add_argument(
        "--coupling-weight",
        type=float,
        default=0.0,
        help="RetargetSettings.coupling_weight: pull coupled joints towards the real hand's ratios (0: off, the paper)",
    )
    p.add_argument("--device", default="cpu")
    return p.parse_args()


def inputs(args: argparse.Namespace):
    """``[(label, Sequence)]``: the real track (when present) and the MANO stand-in."""
    out = []
    if args.track.exists():
        cfg = KeypointsDataConfig(path=str(args.track))
        cfg.preprocess.max_frames = args.max_frames
        out.append((f"real track ({args.track.name})", load_data(OmegaConf.structured(cfg))[0]))
    else:
        print(f"[skip] real track not found at {args.track} (pass --track PATH)")
    out.append((f"MANO-FK stand-in (seed {args.seed})", mano_standin(args.standin_frames, seed=args.seed)))
    return out


def main() -> None:
    args = parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    settings = RetargetSettings()
    if args.iterations is not None:
        settings.iterations = args.iterations
    settings.coupling_weight = args.coupling_weight
    print(f"settings: {settings.to_dict()}")
    print(f"torch threads: {torch.get_num_threads()}, device: {args.device}")
    header = f"{'input':<44}{'hand':<9}{'frames':>7}{'tip mean':>10}{'tip max':>9}{'kp mean':>9}{'time s':>8}"
    for label, seq in inputs(args):
        print()
        print(header)
        for name in args.embodiments:
            emb = load_embodiment(name)
            _ = emb.hand(seq.sides[0]).tree  # build the FK before timing
            start = time.perf_counter()
            res = retarget_sequence(seq, emb, settings, cache=False, device=args.device)[seq.sides[0]]
            wall = time.perf_counter() - start
            print(
                f"{label:<44}{name:<9}{res.num_frames:>7}{100 * res.mean_fingertip_error:>10.3f}"
                f"{100 * res.max_fingertip_error:>9.2f}{100 * res.mean_keypoint_error:>9.3f}{wall:>8.1f}",
                flush=True,
            )
    print("\nerrors in cm (mean over frames and the 5 fingertips / 21 keypoints, mapped ones); time = wall seconds")


if __name__ == "__main__":
    main()
