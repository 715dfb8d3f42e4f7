"""Write the imitators' training set: capture-like ``tracks`` clips of many tasks, rates and hand sizes.

The bundled imitators first saw only free hand motion (``data=hand_only``); on capture-like hand-object clips
(the transfer suite's) their wrists lagged or spun within 10 frames. This set gives them what users bring:

- hand-object task clips from the generator (single, bimanual lift, two objects, handover; 3-10 s, the hand
  motion only matters to the imitator), written by :func:`maniptrans.data.realism.write_capture_clip` with a
  random rate (30/60/120 fps), hand size (0.9-1.1), lost end frames and fingertip offsets;
- free hand-only motion clips;
- optionally a real 21-keypoint hand track (``--human``, an OpenPose/MediaPipe-order ``.npy`` at 30 fps in m).

Seeds start at 1000, apart from the transfer suite's (11-42). Every clip is in mm. Train with, per side::

    python tools/make_imitator_data.py --out imitator_data [--human track.npy]
    python -m maniptrans stage=imitator data=tracks data.path=imitator_data data.unit_scale=0.001 \
        data.preprocess.mirror=true stage.side=right stage.total_frames=10000000 sim.threads=1

Usage: python tools/make_imitator_data.py --out DIR [--clips 60] [--hand-only 12] [--seed 1000] [--human FILE]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf
from tqdm import tqdm

from maniptrans.config import KeypointsDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.realism import INVALID_KINDS, CaptureRealism, write_capture_clip
from maniptrans.data.synthetic import SHAPES, hand_object_sequence, hand_only_sequence, sequence_generator

#: task mix, cycled: bimanual tasks carry twice the hands per clip
TASK_CYCLE = ("single", "bimanual_lift", "single", "bimanual_two", "handover", "bimanual_lift")


def clip_realism(rng: np.random.Generator, seed: int) -> CaptureRealism:
    """A random but seeded capture setting: rate, hand size, lost frames and their kind."""
    return CaptureRealism(
        fps=float(rng.choice([30.0, 60.0, 120.0], p=[0.5, 0.3, 0.2])),
        hand_scale=float(rng.uniform(0.9, 1.1)),
        invalid_start=int(rng.integers(0, 6)),
        invalid_end=int(rng.integers(0, 6)),
        invalid_kind=str(rng.choice(INVALID_KINDS)),
        seed=seed,
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--clips", type=int, default=60, help="hand-object task clips")
    p.add_argument("--hand-only", type=int, default=12, help="free hand-motion clips (both hands)")
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--human", type=Path, default=None, help="a real (T, 21, 3) keypoint track, m, 30 fps")
    a = p.parse_args()
    rng = np.random.default_rng(a.seed)
    jobs = [("task", i) for i in range(a.clips)] + [("hand_only", i) for i in range(a.hand_only)]
    for kind, i in tqdm(jobs, desc="clips", unit="clip"):
        seed = a.seed + i if kind == "task" else a.seed + 500 + i
        realism = clip_realism(rng, seed)
        seconds = float(rng.uniform(3.0, 10.0))
        task = TASK_CYCLE[i % len(TASK_CYCLE)]
        shapes = (str(rng.choice(SHAPES)),) if task != "bimanual_two" else SHAPES
        if (a.out / f"{kind}_{i:03d}.npz").is_file():  # resumable: every draw above happens either way
            continue
        gen = sequence_generator(seed, 0)
        if kind == "task":
            seq, _ = hand_object_sequence(task, gen, seconds, shapes=shapes, name=f"task_{i:03d}")
        else:
            seq = hand_only_sequence(gen, seconds, sides=("right", "left"), name=f"hand_only_{i:03d}")
        write_capture_clip(seq, a.out, realism)
    if a.human is not None:
        cfg = OmegaConf.structured(KeypointsDataConfig(path=str(a.human), fps=30.0))
        cfg.preprocess.wrist_shift = False  # the tracks loader applies the chain again
        for seq in load_data(cfg):
            seq.name = f"human_{seq.name}"
            write_capture_clip(seq, a.out, CaptureRealism(fps=30.0, invalid_start=0, invalid_end=0, seed=a.seed))
    print(f"{len(list(a.out.glob('*.npz')))} clips in {a.out}")


if __name__ == "__main__":
    main()
