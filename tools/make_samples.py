"""Regenerate the bundled sample sequences in ``datasets/samples/`` with the project's synthetic generator.

Samples (60 fps): a 60-frame single-hand grasp-and-lift, a bimanual lift, a hand-only clip, and an articulated
box whose lid one hand opens while the other holds the box.
Usage: python tools/make_samples.py
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

from maniptrans.config import SyntheticDataConfig
from maniptrans.data.loaders import load_data
from maniptrans.data.npz import save_sequence
from maniptrans.data.preprocess import crop
from maniptrans.data.summary import format_table, summarize
from maniptrans.data.synthetic import hand_object_sequence, sequence_generator

OUT = Path(__file__).resolve().parents[1] / "datasets" / "samples"
SAMPLES = {
    "bimanual_lift": SyntheticDataConfig(
        kind="hand_object", tasks=["bimanual_lift"], shapes=["box"], seconds=4.0, seed=1, num_sequences=1
    ),
    "hand_only": SyntheticDataConfig(kind="hand_only", sides=["right"], seconds=2.0, seed=2, num_sequences=1),
}


def grasp_and_lift(frames: int = 60, lead: int = 15):
    """A 60-frame single-hand grasp-and-lift: a 4 s synthetic single-hand box task cropped to the frames from
    just before the grasp closes through the lift."""
    seq, info = hand_object_sequence(
        "single", sequence_generator(3, 0), seconds=4.0, shapes=("box",), name="grasp_lift_box"
    )
    first = info.hold["right"][0]
    return crop(seq, max(first - lead, 0), max(first - lead, 0) + frames)


def box_lid_open(lead: int = 15, hold: float = 0.25):
    """Both hands on a lidded box: from just before the right hand's pinch closes on the lid's lip, through the
    lid swinging open, until ``hold`` s after it is fully open (the left hand holds the box throughout)."""
    seq, info = hand_object_sequence("box_lid_open", sequence_generator(4, 0), seconds=4.0, name="box_lid_open")
    first = info.hold["right"][0]
    angle = seq.objects["object"].articulation
    opened = int((angle >= angle.max() - 1e-4).nonzero()[0])
    return crop(seq, max(first - lead, 0), opened + int(hold * seq.fps) + 1)


def main() -> None:
    seq = grasp_and_lift()
    seq.name = "grasp_lift_box"
    save_sequence(seq, OUT / "grasp_lift_box.npz")
    rows = [summarize(seq)]
    seq = box_lid_open()
    save_sequence(seq, OUT / "box_lid_open.npz")
    rows.append(summarize(seq))
    for name, cfg in SAMPLES.items():
        cfg = OmegaConf.structured(cfg)
        cfg.preprocess.wrist_shift = False  # stored as generated; loading through data=npz applies the chain
        seq = load_data(cfg)[0]
        seq.name = name
        save_sequence(seq, OUT / f"{name}.npz")
        rows.append(summarize(seq))
    print(format_table(rows))


if __name__ == "__main__":
    main()
