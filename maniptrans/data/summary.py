"""A summary table of sequences: frames, rate, hands, objects, fingertip-object distances while grasping."""

from __future__ import annotations

import math

import torch

from maniptrans.data.schema import Sequence

GRASP_DISTANCE = 0.01  # m: a fingertip this close to a surface counts as touching
GRASP_TIPS = 2  # a hand grasps in a frame where at least this many fingertips touch


def grasp_frames(tip_dist: torch.Tensor) -> torch.Tensor:
    """``(T,)`` bool: frames where at least two fingertips are within 1 cm of an object surface."""
    return (tip_dist <= GRASP_DISTANCE).sum(-1) >= GRASP_TIPS


def summarize(seq: Sequence) -> dict:
    """One row: name, frames, fps, seconds, hands, objects, grasp frames and the touching tips' distances (mm).

    ``tip_mm_min``/``tip_mm_max`` are the min and max signed distance of the touching fingertips over grasp
    frames (negative = inside the object); NaN without grasps.
    """
    grasp_n, dmin, dmax = 0, math.inf, -math.inf
    for side in seq.sides:
        d = seq.hands[side].tip_object_dist
        g = grasp_frames(d)
        grasp_n += int(g.sum())
        if g.any():
            touching = d[g][d[g] <= GRASP_DISTANCE]
            dmin, dmax = min(dmin, float(touching.min())), max(dmax, float(touching.max()))
    return {
        "name": seq.name,
        "frames": seq.num_frames,
        "fps": seq.fps,
        "seconds": round(seq.duration, 2),
        "hands": "+".join(seq.sides),
        "objects": ",".join(seq.object_names) or "-",
        "grasp_frames": grasp_n,
        "tip_mm_min": round(dmin * 1000, 2) if grasp_n else float("nan"),
        "tip_mm_max": round(dmax * 1000, 2) if grasp_n else float("nan"),
    }


def format_table(rows: list[dict]) -> str:
    """Rows as a fixed-width text table."""
    if not rows:
        return "(no sequences)"
    cols = list(rows[0])
    widths = {c: max(len(c), *(len(str(r[c])) for r in rows)) for c in cols}
    line = "  ".join(c.ljust(widths[c]) for c in cols)
    body = ["  ".join(str(r[c]).ljust(widths[c]) for c in cols) for r in rows]
    return "\n".join([line, "-" * len(line), *body])
