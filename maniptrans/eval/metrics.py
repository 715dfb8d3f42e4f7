"""The paper's evaluation metrics (REFERENCE.md section 9) on :class:`~maniptrans.eval.rollout.Rollout` records.

Per rollout (means over its recorded frames):

- ``E_r`` (deg): geodesic angle between the simulated and the reference object rotation.
- ``E_t`` (cm): object position error.
- ``E_j`` (cm): keypoint error over the points of the embodiment's keypoint map (wrist included); rows where the
  simulated or reference point is not finite are left out.
- ``E_ft`` (cm): fingertip error over the 5 fingertips of each hand (10 bimanual).

- ``E_a`` (deg or cm): articulation error of an articulated object (a base and a part on one joint, issue #16):
  the mean over frames of ``|theta - theta_ref|`` of the part's joint value, in degrees for a hinge and in
  centimetres for a slide; frames where either value is not finite are left out.

With two objects, ``E_r``/``E_t`` are means over the objects too, and ``E_a`` over the articulated objects (each
in its own unit: a scene with a hinge and a slide mixes deg and cm; ``per_object`` keeps them apart). Hand-only
rollouts have no ``E_r``/``E_t`` (NaN); rollouts without an articulated object have no ``E_a`` (NaN), which
changes nothing else about them. The object errors of an articulated object are those of its base.

Success, our reading of the paper: the thresholds apply to these per-rollout means (as the paper's own criteria
are stated on its metrics, which are means over a rollout), not to every frame. A rollout succeeds when it was not
terminated early (before the frame 4 before its last, from which the official code counts an episode a success:
:func:`~maniptrans.eval.rollout.record_rollouts`) and each hand has ``E_j < 8 cm`` and ``E_ft < 6 cm`` (so a
bimanual rollout fails when either hand fails) and each object has ``E_r < 30 deg`` and ``E_t < 3 cm``; hand-only
rollouts use the hand criteria only. An articulated object must also have ``E_a < 15 deg`` (hinge) or
``E_a < 3 cm`` (slide). These two thresholds are our choice (the paper defines no articulation criterion): 15 deg
is half the rotation threshold, as a lid's opening is a finer motion than the object's pose; 3 cm is the position
threshold.

:func:`summarize` makes one row of the paper's Table 1: errors averaged over the successful rollouts only, success
rates for single-hand and bimanual rollouts separately (NaN where there are none).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from maniptrans.eval.rollout import ObjectRollout, Rollout

METRICS: tuple[str, ...] = ("E_r", "E_t", "E_j", "E_ft", "E_a")
UNITS: dict[str, str] = {"E_r": "deg", "E_t": "cm", "E_j": "cm", "E_ft": "cm", "E_a": "deg/cm"}
#: the unit of ``E_a`` per joint type
ARTICULATION_UNITS: dict[str, str] = {"hinge": "deg", "slide": "cm"}


@dataclass(frozen=True)
class SuccessCriteria:
    """Success thresholds on the per-rollout means (REFERENCE.md section 9; ``E_a``'s are ours, see the module
    docstring)."""

    max_rot_deg: float = 30.0  # E_r
    max_pos_cm: float = 3.0  # E_t
    max_joint_cm: float = 8.0  # E_j
    max_tip_cm: float = 6.0  # E_ft
    max_articulation_deg: float = 15.0  # E_a of a hinge
    max_articulation_cm: float = 3.0  # E_a of a slide

    def max_articulation(self, joint_type: str) -> float:
        """The ``E_a`` threshold (deg or cm) of a ``"hinge"`` or ``"slide"``."""
        if joint_type not in ARTICULATION_UNITS:
            raise ValueError(f"joint type must be 'hinge' or 'slide', got {joint_type!r}")
        return self.max_articulation_deg if joint_type == "hinge" else self.max_articulation_cm


PAPER_CRITERIA = SuccessCriteria()


def quat_angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Geodesic angle (deg) between quaternions ``(..., 4)`` (wxyz, normalised here): ``(...)``.

    Computed as ``2 atan2(|v|, |w|)`` of ``a b^*``, accurate for small and large angles alike.
    """
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    w = np.abs((a * b).sum(-1))
    v = -a[..., :1] * b[..., 1:] + b[..., :1] * a[..., 1:] - np.cross(a[..., 1:], b[..., 1:])
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(v, axis=-1), w))


def _mean_distance_cm(x: np.ndarray, y: np.ndarray) -> float:
    """Mean over the finite rows of ``|x - y|`` (cm) for points ``(T, P, 3)``; NaN when no row is finite."""
    d = np.linalg.norm(np.asarray(x, dtype=np.float64) - np.asarray(y, dtype=np.float64), axis=-1)
    d = d[np.isfinite(d)]
    return float(100.0 * d.mean()) if d.size else math.nan


def articulation_scale(joint_type: str) -> float:
    """Factor from a joint value (rad or m) to its ``E_a`` unit: degrees for a ``"hinge"``, cm for a ``"slide"``."""
    if joint_type not in ARTICULATION_UNITS:
        raise ValueError(f"joint type must be 'hinge' or 'slide', got {joint_type!r}")
    return 180.0 / math.pi if joint_type == "hinge" else 100.0


def articulation_error(obj: ObjectRollout) -> float:
    """``E_a`` of one articulated object: the mean over the finite frames of ``|theta - theta_ref|``, in deg
    (hinge) or cm (slide); NaN for a rigid object or when no frame is finite."""
    if obj.articulation is None or obj.ref_articulation is None:
        return math.nan
    d = np.abs(np.asarray(obj.articulation, dtype=np.float64) - np.asarray(obj.ref_articulation, dtype=np.float64))
    d = d[np.isfinite(d)]
    return float(articulation_scale(obj.joint_type) * d.mean()) if d.size else math.nan


@dataclass
class RolloutMetrics:
    """The metrics of one rollout.

    Attributes:
        sequence: reference sequence name.
        method: what produced the rollout.
        embodiment: hand name.
        bimanual: two hands.
        frames: recorded frames ``T``.
        seq_len: frames in the reference.
        terminated: ended early.
        failure: which terminations ended it (see :attr:`Rollout.failure`).
        E_r: deg (NaN without objects).
        E_t: cm (NaN without objects).
        E_j: cm, over all hands' keypoints.
        E_ft: cm, over all hands' fingertips.
        E_a: deg (hinge) or cm (slide), over the articulated objects (NaN without one).
        success: by :class:`SuccessCriteria`.
        per_hand: ``{side: {"E_j": cm, "E_ft": cm}}``.
        per_object: ``{name: {"E_r": deg, "E_t": cm}}``, and ``"E_a"`` (deg or cm) for an articulated object.
    """

    sequence: str
    method: str
    embodiment: str
    bimanual: bool
    frames: int
    seq_len: int
    terminated: bool
    failure: str
    E_r: float
    E_t: float
    E_j: float
    E_ft: float
    E_a: float
    success: bool
    per_hand: dict[str, dict[str, float]] = field(default_factory=dict)
    per_object: dict[str, dict[str, float]] = field(default_factory=dict)

    def as_row(self) -> dict[str, object]:
        """A flat dict (per-hand and per-object values as ``E_j_right``, ``E_t_<object>``, ...)."""
        row = {k: v for k, v in asdict(self).items() if k not in ("per_hand", "per_object")}
        for side, m in self.per_hand.items():
            row.update({f"{k}_{side}": v for k, v in m.items()})
        for name, m in self.per_object.items():
            row.update({f"{k}_{name}": v for k, v in m.items()})
        return row

    @property
    def articulated(self) -> bool:
        """The rollout has an articulated object (``E_a`` is defined for it, if not necessarily finite)."""
        return any("E_a" in m for m in self.per_object.values())


def score(rollout: Rollout, criteria: SuccessCriteria = PAPER_CRITERIA) -> RolloutMetrics:
    """E_r, E_t, E_j, E_ft, E_a and success of one rollout (see the module docstring for the definitions)."""
    per_hand = {
        side: {"E_j": _mean_distance_cm(h.keypoints, h.ref_keypoints), "E_ft": _mean_distance_cm(h.tips, h.ref_tips)}
        for side, h in rollout.hands.items()
    }
    per_object = {
        o.name: {
            "E_r": float(np.nanmean(quat_angle_deg(o.state[:, 3:7], o.ref_quat))),
            "E_t": _mean_distance_cm(o.state[:, None, :3], o.ref_pos[:, None]),
        }
        for o in rollout.objects
    }
    for o in rollout.objects:
        if o.articulated:
            per_object[o.name]["E_a"] = articulation_error(o)
    hands = list(rollout.hands.values())
    E_j = _mean_distance_cm(
        np.concatenate([h.keypoints for h in hands], 1), np.concatenate([h.ref_keypoints for h in hands], 1)
    )
    E_ft = _mean_distance_cm(np.concatenate([h.tips for h in hands], 1), np.concatenate([h.ref_tips for h in hands], 1))
    E_r = float(np.mean([m["E_r"] for m in per_object.values()])) if per_object else math.nan
    E_t = float(np.mean([m["E_t"] for m in per_object.values()])) if per_object else math.nan
    arts = [m["E_a"] for m in per_object.values() if "E_a" in m]
    E_a = float(np.mean(arts)) if arts else math.nan
    hands_ok = all(m["E_j"] < criteria.max_joint_cm and m["E_ft"] < criteria.max_tip_cm for m in per_hand.values())
    objects_ok = all(m["E_r"] < criteria.max_rot_deg and m["E_t"] < criteria.max_pos_cm for m in per_object.values())
    parts_ok = all(
        per_object[o.name]["E_a"] < criteria.max_articulation(o.joint_type) for o in rollout.objects if o.articulated
    )
    return RolloutMetrics(
        sequence=rollout.sequence,
        method=rollout.method,
        embodiment=rollout.embodiment,
        bimanual=rollout.bimanual,
        frames=rollout.num_frames,
        seq_len=rollout.seq_len,
        terminated=rollout.terminated,
        failure=rollout.failure,
        E_r=E_r,
        E_t=E_t,
        E_j=E_j,
        E_ft=E_ft,
        E_a=E_a,
        success=bool(
            not rollout.terminated and hands_ok and objects_ok and parts_ok
        ),  # NaN errors compare False: a failure
        per_hand=per_hand,
        per_object=per_object,
    )


def _nanmean(values: list[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return float(np.mean(finite)) if finite else math.nan


def _rate(ms: list[RolloutMetrics]) -> float:
    """Success rate in percent; NaN for no rollouts."""
    return 100.0 * sum(m.success for m in ms) / len(ms) if ms else math.nan


def summarize(metrics: list[RolloutMetrics], method: str | None = None, successful_only: bool = True) -> dict:
    """One row of the paper's Table 1 from the metrics of one method's rollouts.

    Args:
        metrics: from :func:`score`.
        method: the row name (default: the rollouts' ``method``).
        successful_only: average the errors over successful rollouts only (the paper's convention); False averages
            over every rollout (its recorded frames).

    Returns:
        ``{"method", "E_r", "E_t", "E_j", "E_ft", "E_a", "SR_single", "SR_bimanual", "rollouts", "single",
        "bimanual"}``: errors in deg/cm (NaN when no rollout counts; ``E_a`` over the rollouts that have an
        articulated object), success rates in percent (NaN when there is no rollout of that kind), and rollout
        counts.
    """
    if method is None:
        names = sorted({m.method for m in metrics})
        method = ", ".join(names)
    pool = [m for m in metrics if m.success] if successful_only else list(metrics)
    single = [m for m in metrics if not m.bimanual]
    bimanual = [m for m in metrics if m.bimanual]
    return {
        "method": method,
        **{k: _nanmean([getattr(m, k) for m in pool]) for k in METRICS},
        "SR_single": _rate(single),
        "SR_bimanual": _rate(bimanual),
        "rollouts": len(metrics),
        "single": len(single),
        "bimanual": len(bimanual),
    }
