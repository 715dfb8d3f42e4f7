"""Settings of the keypoint retargeting optimiser (a plain dataclass; the app maps it onto its Hydra config)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import torch

#: REFERENCE.md section 8: fingertip weights (thumb, index, middle, ring, pinky); every other keypoint weighs 1.
TIP_WEIGHTS: tuple[float, ...] = (25.0, 20.0, 10.0, 7.0, 5.0)


@dataclass
class RetargetSettings:
    """How the batched keypoint IK runs.

    All frames of a hand are optimised together in one batch (``B = T``). Frame 0 is solved first from a few
    starting poses (``first_frame_iterations``, ``restarts``); every frame then starts from frame 0's solution
    (the sequential warm start), and after each of the ``passes`` batch passes every frame may take over the
    solution of its neighbour ``t - 1`` (or ``t + 1``) when that fits it better, so good solutions travel along
    time.

    Attributes:
        iterations: Adam steps of each batch pass over all frames.
        passes: batch passes (each followed by the neighbour hand-over, except the last).
        first_frame_iterations: Adam steps for frame 0 (all restarts in one batch).
        restarts: starting joint poses tried for frame 0 and for rescued frames (the default pose, then
            fractions of the joint ranges).
        hand_over_rounds: rounds of the neighbour hand-over between passes (each moves a solution one frame).
        rescue_fraction: fraction of the worst-fitting frames re-solved from the restarts between passes.
        rescue_iterations: Adam steps of that re-solve.
        lr: initial Adam step for joint angles (rad) and the root rotation delta (rad).
        lr_position: initial Adam step for the root position delta (m).
        lr_final_ratio: the step decays (cosine) to ``lr * lr_final_ratio`` by the end of each pass.
        tip_weights: keypoint weights of the fingertips (thumb..pinky); REFERENCE.md section 8.
        other_weight: weight of every other keypoint.
        smoothness: weight of the squared frame-to-frame differences of the parameters (joint angles in rad,
            root rotation delta in rad, root position delta in units of ``position_scale``), relative to the
            weighted mean squared keypoint error in cm^2.
        regularization: weight of the squared distance to the pass's initial (previous) solution, same units.
        position_scale: metres of root position delta that count like one radian in the two terms above.
        warm_start: start frame 0 from the restarts and every frame from frame 0's solution and its neighbours
            (False: every frame starts at the default pose, for comparison).
        human_scale: scale the human keypoints about the wrist keypoint before fitting (1.0 = off, as the paper;
            errors are then reported against the scaled keypoints).
        dtype: ``"float64"`` or ``"float32"``.
        clearance_weight: weight of the object clearance term (:mod:`maniptrans.retarget.clearance`; 0: off, the
            paper's keypoint-only fit), relative to the weighted mean squared keypoint error (cm^2).
        clearance_free_depth: how deep (m) the hand's collision shapes may reach into an object that rests.
        clearance_held_depth: how deep (m) they may reach into an object held off its support (the grip).
        clearance_lead: s of the ramp from the free to the held depth before each lift-off.
        clearance_lag: s of the ramp back after each touchdown.
        coupling_weight: weight of the squared deviation (rad^2) of each coupled joint from its ratio of the joint
            that drives it on the real hand (URDF ``<mimic>``, the embodiment's ``actuation.mimic``), relative to
            the weighted mean squared keypoint error (cm^2); 0: off (the paper's fit treats the joints as free).
    """

    # a quarter of the earlier 150/400/150 steps: 4.0-4.3x faster for +0.05-0.07 cm mean fingertip error (Inspire,
    # a 400-frame MANO stand-in and the 1241-frame real track; benchmarks/retarget_speed.py)
    iterations: int = 40
    passes: int = 2
    first_frame_iterations: int = 100
    restarts: int = 4
    hand_over_rounds: int = 10
    rescue_fraction: float = 0.1
    rescue_iterations: int = 40
    lr: float = 0.05
    lr_position: float = 0.005
    lr_final_ratio: float = 0.01
    tip_weights: tuple[float, ...] = field(default_factory=lambda: TIP_WEIGHTS)
    other_weight: float = 1.0
    smoothness: float = 1.0
    regularization: float = 0.001
    position_scale: float = 0.1
    warm_start: bool = True
    human_scale: float = 1.0
    dtype: str = "float32"
    clearance_weight: float = 0.0
    clearance_free_depth: float = 0.002
    clearance_held_depth: float = 0.015
    clearance_lead: float = 0.25
    clearance_lag: float = 0.1
    coupling_weight: float = 0.0

    def __post_init__(self) -> None:
        """Validate eagerly.

        Raises:
            ValueError: a count below 1 (``passes``, ``restarts``) or negative, a non-positive step, a wrong
                number of tip weights, or an unknown dtype.
        """
        for name in ("iterations", "first_frame_iterations", "hand_over_rounds", "rescue_iterations"):
            if getattr(self, name) < 0:
                raise ValueError(f"RetargetSettings.{name} must be >= 0, got {getattr(self, name)}")
        for name in ("passes", "restarts"):
            if getattr(self, name) < 1:
                raise ValueError(f"RetargetSettings.{name} must be >= 1, got {getattr(self, name)}")
        for name in ("lr", "lr_position", "lr_final_ratio", "position_scale", "human_scale"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RetargetSettings.{name} must be > 0, got {getattr(self, name)}")
        for name in (
            "smoothness",
            "regularization",
            "other_weight",
            "rescue_fraction",
            "clearance_weight",
            "clearance_free_depth",
            "clearance_held_depth",
            "clearance_lead",
            "clearance_lag",
            "coupling_weight",
        ):
            if getattr(self, name) < 0:
                raise ValueError(f"RetargetSettings.{name} must be >= 0, got {getattr(self, name)}")
        self.tip_weights = tuple(float(w) for w in self.tip_weights)
        if len(self.tip_weights) != 5:
            raise ValueError(f"RetargetSettings.tip_weights needs 5 values (thumb..pinky), got {self.tip_weights}")
        if self.dtype not in ("float64", "float32"):
            raise ValueError(f"RetargetSettings.dtype must be 'float64' or 'float32', got {self.dtype!r}")

    @property
    def torch_dtype(self) -> torch.dtype:
        """The torch dtype of the optimisation."""
        return torch.float64 if self.dtype == "float64" else torch.float32

    def to_dict(self) -> dict:
        """Plain values (JSON-serialisable; used in the cache key)."""
        d = asdict(self)
        d["tip_weights"] = list(self.tip_weights)
        if not self.clearance_weight:  # off: the keys (and cached results) of the keypoint-only fit
            for k in [k for k in d if k.startswith("clearance_")]:
                del d[k]
        if not self.coupling_weight:  # off: the keys of the fit without it
            del d["coupling_weight"]
        return d
