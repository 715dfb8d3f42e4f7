"""Constants and small helpers the synthetic generator's modules share."""

from __future__ import annotations

import torch

FPS = 60.0
KINDS = ("hand_only", "hand_object")
SHAPES = ("box", "cylinder", "sphere")
SIDES = ("right", "left")
PALM = (0, 1, 5, 9, 13, 17)  # keypoints inside the palm
#: parent of every keypoint (the 20 bones of the 21-keypoint skeleton)
PARENTS = (-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19)
#: hand-only wrist workspace (m): x per side, y, z above the table
WORKSPACE = {"right": (0.02, 0.32), "left": (-0.32, -0.02), "y": (-0.15, 0.15), "z": (0.05, 0.35)}
TABLE_MARGIN = 0.008  # m: keypoints (bone axes) stay at least this high above the table
GRASPABLE = (0.04, 0.08)  # m: graspable width of a one-hand object
LARGE = (0.15, 0.25)  # m: size of a bimanual object

# joint order of the mano embodiment: index, middle, ring, pinky (1y, 1z, 2, 3) then thumb (1x, 1y, 1z, 2y, 2z, 3)
_F = {"open": (0.0, 0.05, 0.05, 0.05), "relaxed": (0.0, 0.3, 0.4, 0.25), "curl": (0.0, 0.9, 1.0, 0.6)}
_FIST = (0.0, 1.45, 1.6, 1.1)
_THUMB = {
    "out": (0.0, 0.25, -0.2, 0.2, 0.0, 0.05),
    "relaxed": (0.2, 0.0, 0.2, 0.0, 0.2, 0.2),
    "over": (0.5, -0.3, 0.8, 0.0, 0.8, 0.9),
    "oppose": (0.5, -0.25, 0.6, 0.0, 0.4, 0.3),
}


def _pose(index, middle, ring, pinky, thumb, spread: float = 0.0) -> tuple[float, ...]:
    fingers = [list(index), list(middle), list(ring), list(pinky)]
    for f, s in zip(fingers, (1.0, 0.3, -0.4, -1.0), strict=True):
        f[0] = spread * s
    return tuple(v for f in fingers for v in f) + tuple(thumb)


#: natural hand poses in the 22-DoF joint space (rad), the keyframes of the finger motion
POSES: dict[str, tuple[float, ...]] = {
    "flat": _pose(_F["open"], _F["open"], _F["open"], _F["open"], _THUMB["out"]),
    "spread": _pose(_F["open"], _F["open"], _F["open"], _F["open"], _THUMB["out"], spread=0.17),
    "relaxed": _pose(_F["relaxed"], _F["relaxed"], _F["relaxed"], (0.0, 0.4, 0.5, 0.3), _THUMB["relaxed"]),
    "fist": _pose(_FIST, _FIST, _FIST, _FIST, _THUMB["over"]),
    "point": _pose(_F["open"], _FIST, _FIST, _FIST, _THUMB["over"]),
    "pinch": _pose((0.0, 0.6, 0.7, 0.4), (0.0, 0.4, 0.4, 0.3), _F["relaxed"], _F["relaxed"], _THUMB["oppose"]),
    "tripod": _pose((0.0, 0.6, 0.7, 0.4), (0.0, 0.6, 0.7, 0.4), _F["curl"], _F["curl"], _THUMB["oppose"]),
    "grasp": _pose(_F["curl"], _F["curl"], _F["curl"], _F["curl"], _THUMB["oppose"]),
    "hook": _pose((0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0), (0.0, 0.1, 1.4, 1.0),
                  _THUMB["relaxed"]),
}  # fmt: skip


class one_thread:
    """Run on one intra-op thread, then restore the previous count.

    The generator's tensors are small (at most a few thousand frames); on one thread they run several times faster
    than split over contended cores.
    """

    def __enter__(self):
        self.n = torch.get_num_threads()
        torch.set_num_threads(1)

    def __exit__(self, *exc):
        torch.set_num_threads(self.n)
