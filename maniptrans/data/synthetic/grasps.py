"""Grasps: a small batched torch optimisation of the wrist pose and joint angles onto an object's surface."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from maniptrans.config import TIPS
from maniptrans.data.synthetic.common import PALM, TABLE_MARGIN, one_thread
from maniptrans.data.synthetic.hand import mano_hand, mano_keypoints, point_margins, random_pose, skeleton_points
from maniptrans.data.synthetic.motion import rotvec_matrix, wrist_frame
from maniptrans.data.synthetic.primitives import Primitive
from maniptrans.geometry import matrix_to_quat, quat_to_matrix


# --------------------------------------------------------------------------------------------- grasps
@dataclass
class GraspSpec:
    """Where and how a hand grasps an object (axes in the object frame).

    Attributes:
        mode: ``wrap`` (thumb against fingers across ``axis``, palm on the ``normal`` side), ``press`` (all five
            fingertips on the face whose outward normal is ``normal``) or ``flat`` (palm and finger pads flat on that
            face, every joint centre at its skin depth from the surface: how people hold a big box between two
            hands; the large bimanual objects).
        normal: ``(3,)`` unit object-frame direction from the object towards the palm.
        axis: ``(3,)`` wrap: the opposition axis (fingers on its + side, thumb on its - side); press and flat: the
            direction the fingers point.
        depth: wrap: how far (m) from the ``normal`` extreme of the object the contacts lie.
        fingers: wrap: how many of index, middle, ring, pinky touch (1-4); press: all do.
        avoid: ``(P, 3)`` world points (another hand) to keep at least 2 cm away from, or None.
        table: keep the hand above the table (the object rests on it at grasp time).
        pitch: wrap: tilt (rad) of the initial wrist pose's fingers from ``axis`` towards the object, about the
            hand's lateral axis (a lid's lip pinched with the fingers reaching over it, not pointing straight up).
    """

    mode: str
    normal: torch.Tensor
    axis: torch.Tensor
    depth: float = 0.02
    fingers: int = 4
    avoid: torch.Tensor | None = None
    table: bool = True
    pitch: float = 0.0


@dataclass
class Grasp:
    """A solved grasp (world frame at the object's pose of grasp time).

    Attributes:
        side: ``"right"`` or ``"left"``.
        q: ``(22,)`` joint angles (rad).
        wrist_pos: ``(3,)`` m.
        wrist_quat: ``(4,)`` wxyz.
        q_open: ``(22,)`` the pre-grasp (opened) joint angles at the same wrist pose.
        contacts: ``(5,)`` bool, which fingertips touch (thumb..pinky).
        tip_dist: ``(5,)`` signed fingertip-surface distances (m).
        palm_normal: ``(3,)`` world direction from the object towards the palm (the approach direction reversed).
        loss: the optimiser's final objective.
    """

    side: str
    q: torch.Tensor
    wrist_pos: torch.Tensor
    wrist_quat: torch.Tensor
    q_open: torch.Tensor
    contacts: torch.Tensor
    tip_dist: torch.Tensor
    palm_normal: torch.Tensor
    loss: float = 0.0


def surface_along(
    prim: Primitive, start: torch.Tensor, direction: torch.Tensor, max_dist: float = 0.5, steps: int = 40
) -> torch.Tensor:
    """Where rays from interior points ``start (N, 3)`` along unit ``direction (N, 3)`` leave the object (bisection)."""
    lo = torch.zeros(start.shape[0])
    hi = torch.full((start.shape[0],), max_dist)
    for _ in range(steps):
        mid = (lo + hi) / 2
        inside = prim.sdf(start + mid[:, None] * direction) < 0
        lo, hi = torch.where(inside, mid, lo), torch.where(inside, hi, mid)
    return start + ((lo + hi) / 2)[:, None] * direction


def extent_along(prim: Primitive, direction: torch.Tensor, start: torch.Tensor | None = None) -> float:
    """Distance (m) from ``start`` (default: the centre) to the surface along the unit ``direction`` (object frame)."""
    start = torch.zeros(3) if start is None else start
    return float((surface_along(prim, start[None], direction[None])[0] - start).norm())


def _wrap_targets(prim: Primitive, spec: GraspSpec, lateral: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Object-frame contact targets ``(5, 3)`` and mask ``(5,)`` of a wrap grasp (thumb opposite the fingers)."""
    n, g = spec.normal, spec.axis
    centre = n * (extent_along(prim, n) - spec.depth)
    width = min(extent_along(prim, lateral, centre), extent_along(prim, -lateral, centre))
    spacing = 0.019
    k = torch.arange(spec.fingers, dtype=torch.float32)
    offsets = ((spec.fingers - 1) / 2 - k) * spacing
    offsets = offsets.clamp(-(width - 0.007), width - 0.007)
    starts = torch.cat([centre[None], centre + offsets[:, None] * lateral])
    dirs = torch.cat([-g[None], g.expand(spec.fingers, 3)])
    pts = surface_along(prim, starts, dirs)
    targets = torch.zeros(5, 3)
    targets[: 1 + spec.fingers] = pts
    mask = torch.zeros(5, dtype=torch.bool)
    mask[: 1 + spec.fingers] = True
    return targets, mask


def _grasp_objective(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    spec: GraspSpec,
    goal: torch.Tensor,
    mask: torch.Tensor,
    q: torch.Tensor,
    pos: torch.Tensor,
    R: torch.Tensor,
    q_ref: torch.Tensor,
    pull: float = 0.3,
) -> torch.Tensor:
    """Per-candidate grasp cost ``(K,)`` (distances in cm, squared).

    ``goal`` is ``(5, 3)`` world contact targets (wrap; rows of ``mask``) or ``(3,)`` the point the fingertips'
    centroid is pulled to (press).
    """
    K = q.shape[0]
    kp = mano_keypoints(side, q, pos, R)
    pts = skeleton_points(kp)
    sd = prim.world_sdf(pts, obj_pos.expand(K, 3), obj_quat.expand(K, 4)) * 100.0
    tips = sd[:, list(TIPS)]
    cost = 30.0 * (tips[:, mask] ** 2).sum(-1)
    cost = cost + 30.0 * ((point_margins() * 100.0 - sd).clamp_min(0.0) ** 2).sum(-1)
    cost = cost + 30.0 * ((0.8 - tips[:, ~mask]).clamp_min(0.0) ** 2).sum(-1)  # free tips 8 mm clear
    tip_pos = kp[:, list(TIPS)]
    if goal.dim() == 2:
        cost = cost + pull * (((tip_pos[:, mask] - goal[mask]) * 100.0) ** 2).sum((-1, -2))
    else:  # press: the tips centre on the face; flat: the palm does, so that the grip spans the centre of mass
        centre = kp[:, list(PALM)].mean(1) if spec.mode == "flat" else tip_pos.mean(1)
        cost = cost + pull * (((centre - goal) * 100.0) ** 2).sum(-1)
    if spec.mode == "flat":  # palm and finger joints at skin depth: pressed onto the face, not hovering
        skin = point_margins() * 100.0
        skin[list(TIPS)] = 0.5  # tip keypoints are the pads' centres, 5 mm under the skin
        cost = cost + 10.0 * ((sd - skin).clamp_min(0.0) ** 2).sum(-1)
    if spec.table:
        cost = cost + 30.0 * ((TABLE_MARGIN - pts[..., 2]).clamp_min(0.0) * 100.0).pow(2).sum(-1)
    if spec.avoid is not None:
        d = torch.cdist(pts, spec.avoid.expand(K, *spec.avoid.shape)) * 100.0
        cost = cost + 10.0 * ((2.0 - d).clamp_min(0.0) ** 2).sum((-1, -2))
    return cost + 0.05 * ((q - q_ref) ** 2).sum(-1)


def solve_grasp(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    spec: GraspSpec,
    gen: torch.Generator,
    candidates: int = 6,
    iters: int = 160,
) -> Grasp:
    """Solve a grasp: wrist pose and 22 joint angles putting the contacting fingertips on the object surface.

    Batched Adam over ``candidates`` random starts (orientation jitter, natural grasp poses with noise) on: squared
    fingertip signed distances, weak pulls towards contact targets (thumb opposite the fingers) or the face centre,
    hinge penalties on skeleton points closer to the surface than their clearance (palm 12 mm, bones 6-10 mm), on
    non-contacting tips closer than 8 mm, on points below the table and near ``spec.avoid``; joints are clamped to
    their limits after every step. The best candidate wins.

    Args:
        side: ``"right"`` or ``"left"``.
        prim: the object shape.
        obj_pos: ``(3,)`` object position (m).
        obj_quat: ``(4,)`` object orientation (wxyz).
        spec: grasp type and placement.
        gen: random generator.
        candidates: parallel random starts.
        iters: optimiser steps.

    Returns:
        The solved :class:`Grasp`.
    """
    with one_thread():
        grasp = _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, candidates, iters)
        if float(grasp.tip_dist[grasp.contacts].abs().max()) > 0.003:  # rare: once more, wider and longer
            again = _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, 2 * candidates, 2 * iters)
            grasp = again if again.loss < grasp.loss else grasp
        return grasp


def _solve_grasp(side, prim, obj_pos, obj_quat, spec, gen, candidates, iters) -> Grasp:
    R_o = quat_to_matrix(obj_quat)
    n_w, a_w = R_o @ spec.normal, R_o @ spec.axis
    R0 = wrist_frame(side, -n_w, a_w)
    if spec.pitch:  # fingers a_w tilted towards the palm's side -n_w, about a_w x (-n_w)
        R0 = rotvec_matrix(torch.nn.functional.normalize(torch.linalg.cross(a_w, -n_w), dim=0) * spec.pitch) @ R0
    lo, hi = mano_hand(side).joint_limits.unbind(-1)
    K = candidates
    if spec.mode == "wrap":
        lateral = R_o.T @ R0[:, 2]  # thumb side, object frame: the index finger sits nearest the thumb
        targets, mask = _wrap_targets(prim, spec, lateral)
        goal = obj_pos + targets @ R_o.T
        centre = goal[mask].mean(0)
        names = ("grasp", "tripod", "pinch")
    elif spec.mode in ("press", "flat"):
        mask = torch.ones(5, dtype=torch.bool)
        goal = obj_pos + R_o @ (spec.normal * extent_along(prim, spec.normal))
        centre = goal + 0.01 * n_w
        names = ("relaxed",) if spec.mode == "press" else ("flat",)
    else:
        raise ValueError(f"unknown grasp mode {spec.mode!r}; expected wrap, press or flat")
    q_ref = torch.stack([random_pose(gen, names, noise=0.05) for _ in range(K)])
    jitter = 0.12 * torch.randn(K, 3, generator=gen)
    jitter[0] = 0.0
    R_init = rotvec_matrix(jitter) @ R0
    # place the wrist so that the reference pose's contacting tips centre on the contacts
    kp0 = mano_keypoints(side, q_ref, torch.zeros(K, 3), torch.eye(3).expand(K, 3, 3))
    anchor = kp0[:, list(PALM)].mean(1) if spec.mode == "flat" else kp0[:, list(TIPS)][:, mask].mean(1)
    pos_init = centre - (R_init @ anchor[..., None]).squeeze(-1)
    dp = torch.zeros(K, 3, requires_grad=True)  # cm
    rv = torch.zeros(K, 3, requires_grad=True)
    q = q_ref.clone().requires_grad_(True)
    opt = torch.optim.Adam([dp, rv, q], lr=0.03)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, iters, eta_min=0.002)
    args = (side, prim, obj_pos, obj_quat, spec, goal, mask)
    for i in range(iters):
        opt.zero_grad()
        pull = 0.3 * max(1.0 - 1.5 * i / iters, 0.03)  # the targets guide early on, then the surface decides
        cost = _grasp_objective(*args, q, pos_init + 0.01 * dp, rotvec_matrix(rv) @ R_init, q_ref, pull)
        cost.sum().backward()
        opt.step()
        sched.step()
        with torch.no_grad():
            q.copy_(torch.maximum(torch.minimum(q, hi), lo))
    with torch.no_grad():
        pos, R = pos_init + 0.01 * dp, rotvec_matrix(rv) @ R_init
        cost = _grasp_objective(*args, q, pos, R, q_ref, 0.0)
        best = int(cost.argmin())
        quat = matrix_to_quat(R[best])
        tips = mano_keypoints(side, q[best : best + 1], pos[best : best + 1], quat[None])[:, list(TIPS)]
        tip_dist = prim.world_sdf(tips, obj_pos[None], obj_quat[None])[0]
        q_best = q[best].detach().clone()
    q_open = open_pose(side, prim, obj_pos, obj_quat, q_best, pos[best], quat)
    return Grasp(side, q_best, pos[best].clone(), quat, q_open, mask, tip_dist, n_w, float(cost[best]))


def _surface_normal(prim: Primitive, p: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
    """Outward unit normals ``(P, 3)`` (world) of the object's distance field at world points ``p (P, 3)``."""
    p = p.detach().clone().requires_grad_(True)
    with torch.enable_grad():
        prim.world_sdf(p[None], pos[None], quat[None]).sum().backward()
    return torch.nn.functional.normalize(p.grad, dim=-1)


def open_pose(
    side: str,
    prim: Primitive,
    obj_pos: torch.Tensor,
    obj_quat: torch.Tensor,
    q: torch.Tensor,
    wrist_pos: torch.Tensor,
    wrist_quat: torch.Tensor,
    clearance: float = 0.02,
    iters: int = 60,
) -> torch.Tensor:
    """The pre-grasp joint angles ``(22,)``: every fingertip backed off ``clearance`` (m) along the surface normal.

    Adam on the joints at the fixed wrist pose: fingertips towards their backed-off targets, and the skeleton kept
    clear of the object (as in :func:`solve_grasp`) at the open pose and at three points of the straight joint
    path back to ``q``, so that closing (and opening) the hand moves each tip onto the surface without cutting
    through the object.
    """
    lo, hi = mano_hand(side).joint_limits.unbind(-1)
    s = torch.tensor([0.25, 0.5, 0.75, 1.0])[:, None]
    n = len(s)
    wp, wq = wrist_pos.expand(n, 3), wrist_quat.expand(n, 4)
    op, oq = obj_pos.expand(n, 3), obj_quat.expand(n, 4)
    start = mano_keypoints(side, q[None], wp[:1], wq[:1])[0, list(TIPS)]
    target = start + clearance * _surface_normal(prim, start, obj_pos, obj_quat)
    margin = point_margins() * 100.0
    margin[list(TIPS)] = 0.3
    dq = torch.zeros(22, requires_grad=True)
    opt = torch.optim.Adam([dq], lr=0.03)
    for _ in range(iters):
        opt.zero_grad()
        x = (q + dq).clamp(lo, hi)
        kp = mano_keypoints(side, q + s * (x - q), wp, wq)
        sd = prim.world_sdf(skeleton_points(kp), op, oq) * 100.0
        cost = (((kp[-1, list(TIPS)] - target) * 100.0) ** 2).sum() + 30.0 * ((margin - sd).clamp_min(0) ** 2).sum()
        cost.backward()
        opt.step()
    return (q + dq).detach().clamp(lo, hi)
