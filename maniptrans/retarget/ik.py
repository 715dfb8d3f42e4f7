"""Batched keypoint IK: human keypoints -> robot root pose + joint angles, every frame of a hand at once.

Per frame ``t`` the unknowns are the joint angles ``q_t`` (kept within limits by projection after every Adam
step), a rotation-vector delta ``r_t`` and a position delta ``d_t`` applied to the initial root pose
``(R0_t, p0_t)`` that :meth:`~maniptrans.embodiments.Hand.root_pose_from_wrist` gives for the human wrist:

    R_t = R0_t exp([r_t]x),    p_t = p0_t + R0_t d_t.

Both deltas live in the initial root frame, so they carry over from one frame to the next (the alignment error
between a human wrist and a robot root changes slowly). The objective (REFERENCE.md section 8) is

    sum_t [ sum_p w_p |x_p(q_t, R_t, p_t) - y_{k(p), t}|^2 / sum_p w_p ]  (cm^2)
      + smoothness * sum_t |theta_t - theta_{t-1}|^2 + regularization * sum_t |theta_t - theta_t^init|^2
      [+ the object clearance term of :mod:`maniptrans.retarget.clearance`, when given],

with ``x_p`` the body points of the keypoint map, ``y_k`` the human keypoints, ``w_p`` the weight of the point's
keypoint, ``theta = (q, r, d / position_scale)`` and ``theta^init`` the pass's starting (previous) solution.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import torch

from maniptrans.config import FINGERS, KEYPOINT_NAMES
from maniptrans.embodiments import Hand
from maniptrans.geometry import matrix_to_quat, quat_to_matrix
from maniptrans.retarget.clearance import ObjectClearance
from maniptrans.retarget.result import RetargetResult
from maniptrans.retarget.settings import RetargetSettings

#: indices of the fingertip keypoints (thumb..pinky) in ``KEYPOINT_NAMES``
TIP_KEYPOINTS: tuple[int, ...] = tuple(KEYPOINT_NAMES.index(f"{f}_tip") for f in FINGERS)
WRIST_KEYPOINT = KEYPOINT_NAMES.index("wrist")
_CM2 = 1.0e4  # m^2 -> cm^2
_log = logging.getLogger(__name__)


def keypoint_weights(settings: RetargetSettings) -> torch.Tensor:
    """``(21,)`` weight of each human keypoint: the fingertips per ``settings.tip_weights``, others 1."""
    w = torch.full((len(KEYPOINT_NAMES),), float(settings.other_weight), dtype=torch.float64)
    for k, tw in zip(TIP_KEYPOINTS, settings.tip_weights, strict=True):
        w[k] = tw
    return w


def point_weights(hand: Hand, settings: RetargetSettings) -> torch.Tensor:
    """``(P,)`` weight of each body point of the keypoint map (the weight of its keypoint)."""
    kp, _, _ = hand.keypoint_points
    return keypoint_weights(settings)[kp]


def scale_about_wrist(joints: torch.Tensor, scale: float) -> torch.Tensor:
    """Keypoints ``(T, 21, 3)`` scaled by ``scale`` about each frame's wrist keypoint (m)."""
    if scale == 1.0:
        return joints
    wrist = joints[:, WRIST_KEYPOINT : WRIST_KEYPOINT + 1]
    return wrist + scale * (joints - wrist)


def so3_exp(r: torch.Tensor) -> torch.Tensor:
    """Rotation matrices ``(B, 3, 3)`` of rotation vectors ``(B, 3)`` (rad); Rodrigues, smooth at zero."""
    theta2 = r.square().sum(-1, keepdim=True)[..., None]  # (B, 1, 1)
    small = theta2 < 1e-6
    theta = torch.where(small, torch.ones_like(theta2), theta2).sqrt()
    a = torch.where(small, 1 - theta2 / 6, torch.sin(theta) / theta)
    b = torch.where(small, 0.5 - theta2 / 24, (1 - torch.cos(theta)) / theta.square())
    zero = torch.zeros_like(r[:, 0])
    K = torch.stack([zero, -r[:, 2], r[:, 1], r[:, 2], zero, -r[:, 0], -r[:, 1], r[:, 0], zero], -1).reshape(-1, 3, 3)
    eye = torch.eye(3, dtype=r.dtype, device=r.device)
    return eye + a * K + b * (K @ K)


@dataclass
class Params:
    """Optimisation variables of ``B`` frames.

    Attributes:
        q: ``(B, n_joints)`` joint angles.
        r: ``(B, 3)`` root rotation delta (rotation vector in the initial root frame, rad).
        d: ``(B, 3)`` root position delta in the initial root frame (m).
    """

    q: torch.Tensor
    r: torch.Tensor
    d: torch.Tensor

    def detach(self) -> Params:
        """A detached copy."""
        return Params(self.q.detach().clone(), self.r.detach().clone(), self.d.detach().clone())

    def index(self, idx: torch.Tensor) -> Params:
        """The frames ``idx`` (a long or bool index over the batch)."""
        return Params(self.q[idx], self.r[idx], self.d[idx])

    def where(self, mask: torch.Tensor, other: Params) -> Params:
        """``other`` where ``mask`` ``(B,)`` is true, else self."""
        m = mask[:, None]
        return Params(torch.where(m, other.q, self.q), torch.where(m, other.r, self.r), torch.where(m, other.d, self.d))

    def flat(self, position_scale: float) -> torch.Tensor:
        """``(B, n_joints + 6)`` the parameters in comparable units (``d`` divided by ``position_scale``)."""
        return torch.cat([self.q, self.r, self.d / position_scale], dim=-1)


class KeypointProblem:
    """The fitting problem of one hand over ``T`` frames: targets, weights, initial root poses and limits.

    Args:
        hand: the robot hand (one side of an embodiment).
        joints: ``(T, 21, 3)`` human keypoints (m), world frame; NaN keypoints are ignored.
        wrist_pos: ``(T, 3)`` human wrist position (m).
        wrist_quat: ``(T, 4)`` human wrist orientation (wxyz, MANO wrist frame).
        settings: optimiser settings.
        device: where the optimisation runs.
        clearance: the object clearance term (None: keypoints only, as the paper).

    Raises:
        ValueError: arrays of the wrong shape.

    """

    def __init__(
        self,
        hand: Hand,
        joints: torch.Tensor,
        wrist_pos: torch.Tensor,
        wrist_quat: torch.Tensor,
        settings: RetargetSettings,
        device: str | torch.device = "cpu",
        clearance: ObjectClearance | None = None,
    ):
        if joints.ndim != 3 or joints.shape[1:] != (len(KEYPOINT_NAMES), 3) or joints.shape[0] == 0:
            raise ValueError(f"joints must be (T, 21, 3) with T >= 1, got {tuple(joints.shape)}")
        T = joints.shape[0]
        if wrist_pos.shape != (T, 3) or wrist_quat.shape != (T, 4):
            raise ValueError(
                f"wrist_pos/wrist_quat must be ({T}, 3)/({T}, 4), "
                f"got {tuple(wrist_pos.shape)}/{tuple(wrist_quat.shape)}"
            )
        dt, dev = settings.torch_dtype, torch.device(device)
        self.hand, self.settings, self.dtype, self.device = hand, settings, dt, dev
        self.joints = scale_about_wrist(joints.to(dev, dt), settings.human_scale)
        kp, links, offsets = hand.keypoint_points
        targets = self.joints[:, kp.to(dev)]  # (T, P, 3)
        self.clearance = None if clearance is None else clearance.to(dev, dt)
        if self.clearance is not None:  # the spheres ride along with the keypoint points in one FK pass
            links = torch.cat([links, self.clearance.spheres.links])
            offsets = torch.cat([offsets, self.clearance.spheres.offsets.to(offsets.dtype)])
        self._links, self._offsets, self._num_points = links.to(dev), offsets.to(dev, dt), len(kp)
        valid = torch.isfinite(targets).all(-1)  # a missing (NaN) human keypoint carries no weight
        self.targets = torch.where(valid[..., None], targets, torch.zeros_like(targets))
        w = point_weights(hand, settings).to(dev, dt) * valid
        self.weights = w / w.sum(-1, keepdim=True).clamp_min(1e-12)  # (T, P), each frame sums to 1
        p0, quat0 = hand.root_pose_from_wrist(wrist_pos.to(dev, dt), wrist_quat.to(dev, dt))
        self.p0, self.R0 = p0.to(dt), quat_to_matrix(quat0.to(dt))
        lim = hand.joint_limits.to(dev, dt)
        self.lo, self.hi = lim[:, 0], lim[:, 1]
        self._coupling = None  # (drivers (A,), matrix (n, A), offset (n,)): q = q[:, drivers] @ matrix.T + offset
        if settings.coupling_weight > 0:
            from maniptrans.deploy.coupling import coupling

            c = coupling(hand)
            if not c.is_identity:
                self._coupling = (
                    torch.as_tensor(c.driver_joints, dtype=torch.long, device=dev),
                    torch.as_tensor(c.matrix, dtype=dt, device=dev),
                    torch.as_tensor(c.offset, dtype=dt, device=dev),
                )

    @property
    def num_frames(self) -> int:
        """Number of frames ``T``."""
        return int(self.targets.shape[0])

    def root_pose(self, p: Params, frames: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Root ``(R (B, 3, 3), pos (B, 3))`` of parameters ``p`` placed at ``frames`` ``(B,)``."""
        R0, p0 = self.R0[frames], self.p0[frames]
        return R0 @ so3_exp(p.r), p0 + (R0 @ p.d[:, :, None])[..., 0]

    def world_points(self, p: Params, frames: torch.Tensor) -> torch.Tensor:
        """World positions ``(B, P + S, 3)`` of the keypoint-map body points, then the clearance spheres' centres
        (m)."""
        local = self.hand.tree.points(p.q, self._links, self._offsets)  # root frame
        R, pos = self.root_pose(p, frames)
        return local @ R.transpose(-1, -2) + pos[:, None]

    def points(self, p: Params, frames: torch.Tensor) -> torch.Tensor:
        """World positions ``(B, P, 3)`` of the keypoint-map body points (m)."""
        return self.world_points(p, frames)[:, : self._num_points]

    def data_loss(self, p: Params, frames: torch.Tensor) -> torch.Tensor:
        """``(B,)`` weighted mean squared distance of the body points to their keypoints (cm^2), plus the
        clearance and coupling terms when there are."""
        pts = self.world_points(p, frames)
        err = (pts[:, : self._num_points] - self.targets[frames]).square().sum(-1)
        loss = _CM2 * (err * self.weights[frames]).sum(-1)
        if self.clearance is not None:
            loss = loss + self.clearance.loss(pts[:, self._num_points :], frames)
        if self._coupling is not None:
            loss = loss + self.settings.coupling_weight * self.coupling_error(p.q).square().sum(-1)
        return loss

    def coupling_error(self, q: torch.Tensor) -> torch.Tensor:
        """``(B, n)`` how far each joint of ``q`` ``(B, n)`` is from its ratio of the joint that drives it on the real
        hand (rad; 0 for the drives themselves and for a hand without couplings)."""
        if self._coupling is None:
            return torch.zeros_like(q)
        drivers, matrix, offset = self._coupling
        return q - (q[:, drivers] @ matrix.T + offset)

    def clamp_(self, p: Params) -> None:
        """Project the joint angles onto the limits, in place."""
        with torch.no_grad():
            p.q.copy_(torch.maximum(torch.minimum(p.q, self.hi), self.lo))

    def start_poses(self, n: int) -> torch.Tensor:
        """``(n, n_joints)`` starting joint poses: the default pose, then 1/4, 3/4, 1/2, 1/8, ... of the ranges."""
        poses = [self.default_pose()]
        fractions = [0.25, 0.75, 0.5, 0.125, 0.375, 0.625, 0.875]
        for i in range(n - 1):
            f = fractions[i % len(fractions)]
            poses.append(self.lo + f * (self.hi - self.lo))
        return torch.stack(poses)

    def default_pose(self) -> torch.Tensor:
        """``(n_joints,)`` the hand's default pose."""
        return self.hand.default_pose().to(self.device, self.dtype)

    def frames(self) -> torch.Tensor:
        """``(T,)`` every frame index."""
        return torch.arange(self.num_frames, device=self.device)

    def identity(self, q: torch.Tensor) -> Params:
        """Parameters with joint angles ``q`` ``(B, n_joints)`` and zero root deltas."""
        z = torch.zeros(q.shape[0], 3, dtype=self.dtype, device=self.device)
        return Params(q.clone(), z, z.clone())


def optimise(
    problem: KeypointProblem,
    init: Params,
    frames: torch.Tensor,
    iterations: int,
    smooth: bool,
) -> Params:
    """Adam on the parameters of ``frames`` from ``init``, with a cosine step decay; joint limits projected.

    Args:
        problem: the fitting problem.
        init: starting parameters ``(B, ...)``; also the target of the regulariser.
        frames: ``(B,)`` frame index of each batch row.
        iterations: Adam steps.
        smooth: add the temporal smoothness term (rows are consecutive frames).

    Returns:
        The optimised parameters (detached).

    """
    s = problem.settings
    p = init.detach()
    p.q.requires_grad_(True)
    p.r.requires_grad_(True)
    p.d.requires_grad_(True)
    ref = init.flat(s.position_scale).detach()
    opt = torch.optim.Adam([{"params": [p.q, p.r], "lr": s.lr}, {"params": [p.d], "lr": s.lr_position}])
    base = [s.lr, s.lr_position]
    for it in range(iterations):
        decay = s.lr_final_ratio + (1 - s.lr_final_ratio) * 0.5 * (1 + math.cos(math.pi * it / max(iterations, 1)))
        for g, lr in zip(opt.param_groups, base, strict=True):
            g["lr"] = lr * decay
        opt.zero_grad(set_to_none=True)
        loss = objective(problem, p, frames, ref, smooth)
        loss.backward()
        opt.step()
        problem.clamp_(p)
    return p.detach()


def objective(
    problem: KeypointProblem, p: Params, frames: torch.Tensor, ref: torch.Tensor, smooth: bool
) -> torch.Tensor:
    """Scalar loss: summed data terms + regulariser toward ``ref`` ``(B, D)`` (+ temporal smoothness)."""
    s = problem.settings
    theta = p.flat(s.position_scale)
    loss = problem.data_loss(p, frames).sum()
    if s.regularization > 0:
        loss = loss + s.regularization * (theta - ref).square().sum()
    if smooth and s.smoothness > 0 and theta.shape[0] > 1:
        loss = loss + s.smoothness * (theta[1:] - theta[:-1]).square().sum()
    return loss


def solve_first_frame(problem: KeypointProblem) -> Params:
    """Frame 0 from ``settings.restarts`` starting poses in one batch; the best fit, ``(1, ...)``."""
    s = problem.settings
    frames = torch.zeros(s.restarts, dtype=torch.long, device=problem.device)
    cand = optimise(problem, problem.identity(problem.start_poses(s.restarts)), frames, s.first_frame_iterations, False)
    with torch.no_grad():
        best = int(problem.data_loss(cand, frames).argmin())
    return cand.index(torch.tensor([best], device=problem.device))


def hand_over(problem: KeypointProblem, p: Params, rounds: int = 1) -> tuple[Params, int]:
    """Let each frame take the solution of frame ``t - 1``, then ``t + 1``, where it fits that frame better.

    Each round moves a good solution by one frame in each direction (one batched forward pass per direction).

    Returns:
        The new parameters and how many frames changed.

    """
    T = problem.num_frames
    frames = problem.frames()
    changed = torch.zeros(T, dtype=torch.bool, device=problem.device)
    with torch.no_grad():
        own = problem.data_loss(p, frames)
        for _ in range(rounds):
            better_any = torch.zeros_like(changed)
            for shift in (1, -1):
                cand = p.index((frames - shift).clamp(0, T - 1))
                loss = problem.data_loss(cand, frames)
                better = loss < own * (1 - 1e-4)
                p = p.where(better, cand)
                own = torch.where(better, loss, own)
                better_any |= better
            changed |= better_any
            if not better_any.any():
                break
    return p, int(changed.sum())


def rescue(problem: KeypointProblem, p: Params) -> tuple[Params, int]:
    """Re-solve the worst-fitting frames from the restart poses, each frame on its own (no smoothness).

    The ``settings.rescue_fraction`` frames with the largest data loss are optimised from their current
    solution and from ``settings.restarts`` starting joint poses (keeping their root deltas), all in one batch;
    a frame takes the best candidate where it beats its current solution.

    Returns:
        The new parameters and how many frames changed.

    """
    s = problem.settings
    T = problem.num_frames
    n_bad = min(T, math.ceil(s.rescue_fraction * T))
    if n_bad == 0 or s.rescue_iterations == 0:
        return p, 0
    frames = problem.frames()
    with torch.no_grad():
        own = problem.data_loss(p, frames)
    bad = own.argsort(descending=True)[:n_bad]
    starts = problem.start_poses(s.restarts)  # (K, n)
    K = starts.shape[0] + 1
    cur = p.index(bad)
    q0 = torch.cat([cur.q[:, None], starts[None].expand(n_bad, -1, -1)], dim=1).reshape(n_bad * K, -1)
    init = Params(q0, cur.r.repeat_interleave(K, 0), cur.d.repeat_interleave(K, 0))
    rows = bad.repeat_interleave(K)
    cand = optimise(problem, init, rows, s.rescue_iterations, smooth=False)
    with torch.no_grad():
        loss = problem.data_loss(cand, rows).reshape(n_bad, K)
        best = loss.argmin(1)
        pick = torch.arange(n_bad, device=problem.device) * K + best
        better = loss.gather(1, best[:, None])[:, 0] < own[bad] * (1 - 1e-4)
    full = Params(p.q.clone(), p.r.clone(), p.d.clone())
    chosen = cand.index(pick[better])
    full.q[bad[better]], full.r[bad[better]], full.d[bad[better]] = chosen.q, chosen.r, chosen.d
    return full, int(better.sum())


def solve(problem: KeypointProblem) -> Params:
    """Every frame of ``problem``, in one batch with the warm start of :class:`RetargetSettings`."""
    s = problem.settings
    T = problem.num_frames
    frames = problem.frames()
    if s.warm_start:
        first = solve_first_frame(problem)
        p = first.index(torch.zeros(T, dtype=torch.long, device=problem.device))
    else:
        p = problem.identity(problem.default_pose().expand(T, -1))
    for k in range(s.passes):
        p = optimise(problem, p, frames, s.iterations, smooth=True)
        if s.warm_start and k < s.passes - 1:
            p, n_hand = hand_over(problem, p, s.hand_over_rounds)
            p, n_rescue = rescue(problem, p)
            if n_rescue:
                p, n_after = hand_over(problem, p, s.hand_over_rounds)
                n_hand += n_after
            _log.debug("pass %d: %d frames took a neighbour's solution, %d were rescued", k, n_hand, n_rescue)
    return p


def retarget_keypoints(
    hand: Hand,
    joints: torch.Tensor,
    wrist_pos: torch.Tensor,
    wrist_quat: torch.Tensor,
    settings: RetargetSettings | None = None,
    embodiment: str = "",
    device: str | torch.device = "cpu",
    clearance: ObjectClearance | None = None,
) -> RetargetResult:
    """Retarget one hand's keypoint track to the robot hand.

    Args:
        hand: the robot hand (``load_embodiment(name).hand(side)``).
        joints: ``(T, 21, 3)`` human keypoints (m), in the order of ``KEYPOINT_NAMES``.
        wrist_pos: ``(T, 3)`` human wrist position (m).
        wrist_quat: ``(T, 4)`` human wrist orientation (wxyz, MANO wrist frame).
        settings: optimiser settings (defaults when None).
        embodiment: embodiment name recorded in the result.
        device: where the optimisation runs (the result is on the CPU).
        clearance: keep the hand's collision shapes out of the objects (:func:`~maniptrans.retarget.clearance.
            object_clearance`); None fits the keypoints only.

    Returns:
        Root poses, joint angles and the errors left (float32 CPU tensors).

    """
    settings = settings or RetargetSettings()
    start = time.perf_counter()
    with torch.enable_grad():
        problem = KeypointProblem(hand, joints, wrist_pos, wrist_quat, settings, device, clearance)
        p = solve(problem)
    result = evaluate(problem, p, embodiment)
    result.solve_time = time.perf_counter() - start
    return result


def evaluate(problem: KeypointProblem, p: Params, embodiment: str = "") -> RetargetResult:
    """The result of parameters ``p`` of every frame: poses and keypoint/fingertip errors (m)."""
    hand = problem.hand
    frames = problem.frames()
    with torch.no_grad():
        R, pos = problem.root_pose(p, frames)
        quat = matrix_to_quat(R)
        kp = hand.keypoints(p.q, pos, quat)
        tips = hand.fingertips(p.q, pos, quat)
        kp_err = (kp - problem.joints).norm(dim=-1)
        tip_err = (tips - problem.joints[:, list(TIP_KEYPOINTS)]).norm(dim=-1)
    return RetargetResult(
        root_pos=pos.float().cpu(),
        root_quat=quat.float().cpu(),
        q=p.q.float().cpu(),
        keypoint_error=kp_err.float().cpu(),
        fingertip_error=tip_err.float().cpu(),
        embodiment=embodiment,
        side=hand.side,
        joint_names=list(hand.joint_names),
    )
