"""Preprocessing: velocities, resampling, mirroring, the ManipTrans wrist shift, cropping, noise, distances.

Every function takes and returns :class:`~maniptrans.data.schema.Sequence` (or builds its parts), so they
compose; :func:`preprocess` applies the configured chain.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import torch

from maniptrans.config import TIPS
from maniptrans.data.schema import HandTrajectory, ObjectTrajectory, Sequence, make_sequence
from maniptrans.geometry import (
    matrix_to_quat,
    quat_conj,
    quat_mul,
    quat_slerp,
    quat_to_matrix,
    quat_to_rotvec,
)

MIRROR = torch.diag(torch.tensor([-1.0, 1.0, 1.0]))  # world reflection used for left/right mirroring (x -> -x)
_log = logging.getLogger(__name__)
MIDDLE_PROXIMAL = 9


def smooth(x: torch.Tensor, window: int) -> torch.Tensor:
    """Centred moving average over frames (dim 0) with edge padding; ``window`` <= 1 returns ``x``."""
    if window <= 1 or x.shape[0] < 3:
        return x
    w = min(window | 1, (x.shape[0] // 2) * 2 - 1)
    flat = x.reshape(x.shape[0], -1).T[:, None]  # (C, 1, T)
    padded = torch.nn.functional.pad(flat, (w // 2, w // 2), mode="replicate")
    kernel = torch.full((1, 1, w), 1.0 / w, dtype=x.dtype)
    return torch.nn.functional.conv1d(padded, kernel)[:, 0].T.reshape(x.shape)


def linear_velocity(x: torch.Tensor, fps: float, window: int = 3) -> torch.Tensor:
    """Velocities ``(T, ...)`` of positions ``x`` ``(T, ...)`` (central differences, ends one-sided), smoothed."""
    if x.shape[0] < 2:
        return torch.zeros_like(x)
    v = torch.gradient(x, spacing=1.0 / fps, dim=0)[0]
    return smooth(v, window)


def angular_velocity(q: torch.Tensor, fps: float, window: int = 3) -> torch.Tensor:
    """World-frame angular velocities ``(T, 3)`` (rad/s) of orientations ``q`` ``(T, 4)`` from relative rotations.

    ``w_t`` is the rotation vector of ``q_{t+1} q_{t-1}^-1`` over the two frames' time (one-sided at the ends).
    """
    T = q.shape[0]
    if T < 2:
        return torch.zeros(T, 3, dtype=q.dtype)
    nxt = torch.cat([q[1:], q[-1:]])
    prv = torch.cat([q[:1], q[:-1]])
    steps = torch.full((T, 1), 2.0, dtype=q.dtype)
    steps[0] = steps[-1] = 1.0
    w = quat_to_rotvec(quat_mul(nxt, quat_conj(prv))) * fps / steps
    return smooth(w, window)


def continuous_quats(q: torch.Tensor) -> torch.Tensor:
    """Flip signs so consecutive quaternions ``(T, 4)`` lie in the same hemisphere."""
    q = q.clone()
    for t in range(1, q.shape[0]):
        if (q[t] * q[t - 1]).sum() < 0:
            q[t] = -q[t]
    return q


def make_hand(
    joints: torch.Tensor,
    wrist_quat: torch.Tensor,
    fps: float,
    side: str,
    window: int = 3,
    wrist_pos: torch.Tensor | None = None,
) -> HandTrajectory:
    """Build a :class:`HandTrajectory` from keypoints and wrist orientation, with velocities.

    Args:
        joints: ``(T, 21, 3)`` keypoints (m).
        wrist_quat: ``(T, 4)`` wrist orientation (wxyz).
        fps: frames per second.
        side: ``"right"`` or ``"left"``.
        window: smoothing window (frames) for the velocities.
        wrist_pos: ``(T, 3)``; defaults to keypoint 0.
    """
    joints = joints.float()
    wrist_quat = continuous_quats(wrist_quat.float())
    wrist_pos = joints[:, 0].clone() if wrist_pos is None else wrist_pos.float()
    T = joints.shape[0]
    return HandTrajectory(
        wrist_pos=wrist_pos,
        wrist_quat=wrist_quat,
        wrist_lin_vel=linear_velocity(wrist_pos, fps, window),
        wrist_ang_vel=angular_velocity(wrist_quat, fps, window),
        joints=joints,
        joints_vel=linear_velocity(joints, fps, window),
        tip_object_dist=torch.full((T, 5), math.inf),
        side=side,
        batch_size=[T],
    )


def make_object(
    pos: torch.Tensor,
    quat: torch.Tensor,
    fps: float,
    mesh_path: str = "",
    name: str = "object",
    mass: float = float("nan"),
    articulation: torch.Tensor | None = None,
    window: int = 3,
    part_mesh_path: str = "",
    joint: str = "",
) -> ObjectTrajectory:
    """Build an :class:`ObjectTrajectory` from poses ``(T, 3)``/``(T, 4)`` (and an optional ``(T,)`` joint value,
    with the articulated object's ``part_mesh_path`` and ``joint``)."""
    pos, quat = pos.float(), continuous_quats(quat.float())
    art = None if articulation is None else articulation.float()
    return ObjectTrajectory(
        pos=pos,
        quat=quat,
        lin_vel=linear_velocity(pos, fps, window),
        ang_vel=angular_velocity(quat, fps, window),
        articulation=art,
        articulation_vel=None if art is None else linear_velocity(art, fps, window),
        mesh_path=mesh_path,
        mass=float(mass),
        name=name,
        part_mesh_path=part_mesh_path,
        joint=joint,
        batch_size=[pos.shape[0]],
    )


def wrist_frame_from_keypoints(joints: torch.Tensor, side: str = "right") -> torch.Tensor:
    """Estimate the wrist orientation ``(T, 4)`` from palm keypoints ``(T, 21, 3)`` (MANO wrist frame).

    MANO's right wrist frame has the fingers along -x, the palm facing -y and the index side at +z; for the left
    hand (the mirror image) the fingers run along +x. The frame is built from the wrist -> middle-MCP direction
    and the index-MCP -> pinky-MCP direction, orthonormalised.
    """
    wrist, middle = joints[:, 0], joints[:, MIDDLE_PROXIMAL]
    across = joints[:, 5] - joints[:, 17]  # pinky -> index MCP: MANO +z
    fingers = torch.nn.functional.normalize(middle - wrist, dim=-1)
    x = -fingers if side == "right" else fingers
    z = torch.nn.functional.normalize(across - (across * x).sum(-1, keepdim=True) * x, dim=-1)
    y = torch.linalg.cross(z, x)
    return matrix_to_quat(torch.stack([x, y, z], dim=-1))


def wrist_shift(joints: torch.Tensor, amount: float = 0.25) -> torch.Tensor:
    """The ManipTrans wrist keypoint: ``J0 - amount * (middle_proximal - J0)`` (``(T, 21, 3)`` -> same)."""
    out = joints.clone()
    out[:, 0] = joints[:, 0] - amount * (joints[:, MIDDLE_PROXIMAL] - joints[:, 0])
    return out


def apply_wrist_shift(seq: Sequence, amount: float = 0.25) -> Sequence:
    """Shift every hand's wrist keypoint (and wrist position) as ManipTrans does; velocities follow."""
    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        joints = wrist_shift(h.joints, amount)
        new = make_hand(joints, h.wrist_quat, seq.fps, side, wrist_pos=joints[:, 0])
        new.tip_object_dist = h.tip_object_dist
        hands[side] = new
    return _replace_hands(seq, hands)


def _replace_hands(seq: Sequence, hands: dict[str, HandTrajectory]) -> Sequence:
    return make_sequence(
        hands,
        {k: seq.objects[k] for k in seq.object_names},
        name=seq.name,
        fps=seq.fps,
        source=seq.source,
        description=seq.description,
    )


def resample(seq: Sequence, fps: float = 60.0, window: int = 3) -> Sequence:
    """Resample to ``fps``: positions linearly, rotations by slerp; velocities recomputed.

    The new frames cover ``[0, (T - 1) / fps_in]`` at the new rate. Articulation angles interpolate linearly.
    """
    if math.isclose(seq.fps, fps):
        return seq
    T = seq.num_frames
    t_new = torch.arange(0.0, (T - 1) / seq.fps + 1e-9, 1.0 / fps, dtype=torch.float64) * seq.fps
    lo = t_new.floor().long().clamp(max=T - 2) if T > 1 else torch.zeros_like(t_new, dtype=torch.long)
    hi = (lo + 1).clamp(max=T - 1)
    a = (t_new - lo).float().clamp(0, 1)

    def lerp(x: torch.Tensor) -> torch.Tensor:
        w = a.reshape(-1, *([1] * (x.dim() - 1)))
        return x[lo] * (1 - w) + x[hi] * w

    def slerp(q: torch.Tensor) -> torch.Tensor:
        return quat_slerp(q[lo], q[hi], a)

    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        new = make_hand(lerp(h.joints), slerp(h.wrist_quat), fps, side, window, wrist_pos=lerp(h.wrist_pos))
        new.tip_object_dist = torch.nan_to_num(lerp(h.tip_object_dist), nan=math.inf)  # inf * 0 -> inf
        hands[side] = new
    objects = {}
    for name in seq.object_names:
        o = seq.objects[name]
        objects[name] = make_object(
            lerp(o.pos),
            slerp(o.quat),
            fps,
            o.mesh_path,
            o.name,
            o.mass,
            None if o.articulation is None else lerp(o.articulation),
            window,
            o.part_mesh_path,
            o.joint,
        )
    return make_sequence(hands, objects, name=seq.name, fps=fps, source=seq.source, description=seq.description)


def mirror(seq: Sequence) -> Sequence:
    """Mirror the whole scene in the world plane x = 0: right hands become left hands and vice versa.

    Positions reflect (``M p``), orientations conjugate (``M R M``, which maps MANO's right wrist frame onto its
    mirrored left frame), velocities follow. Object meshes are NOT mirrored: mirrored data with a chiral object
    describe a mirrored object (same file; the name gets ``_mirrored``). Mirroring twice is the identity.
    """
    M = MIRROR

    def refl_pos(x):
        return x * torch.tensor([-1.0, 1.0, 1.0])

    def refl_quat(q):
        return matrix_to_quat(M @ quat_to_matrix(q) @ M)

    def refl_ang(w):  # angular velocity is a pseudo-vector: M w det(M) = -M w
        return -refl_pos(w)

    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        other = "left" if side == "right" else "right"
        hands[other] = HandTrajectory(
            wrist_pos=refl_pos(h.wrist_pos),
            wrist_quat=continuous_quats(refl_quat(h.wrist_quat)),
            wrist_lin_vel=refl_pos(h.wrist_lin_vel),
            wrist_ang_vel=refl_ang(h.wrist_ang_vel),
            joints=refl_pos(h.joints),
            joints_vel=refl_pos(h.joints_vel),
            tip_object_dist=h.tip_object_dist.clone(),
            side=other,
            batch_size=h.batch_size,
        )
    objects = {}
    for name in seq.object_names:
        o = seq.objects[name]
        objects[name] = ObjectTrajectory(
            pos=refl_pos(o.pos),
            quat=continuous_quats(refl_quat(o.quat)),
            lin_vel=refl_pos(o.lin_vel),
            ang_vel=refl_ang(o.ang_vel),
            articulation=o.articulation,
            articulation_vel=o.articulation_vel,
            mesh_path=o.mesh_path,
            mass=o.mass,
            name=o.name,
            part_mesh_path=o.part_mesh_path,
            joint=_mirror_joint(o.joint) if o.articulated else o.joint,
            batch_size=o.batch_size,
        )
    tag, suffix = " [mirrored]", "_mirrored"
    desc = seq.description[: -len(tag)] if seq.description.endswith(tag) else seq.description + tag
    name = seq.name[: -len(suffix)] if seq.name.endswith(suffix) else seq.name + suffix
    return make_sequence(hands, objects, name=name, fps=seq.fps, source=seq.source, description=desc)


def _mirror_joint(joint: str) -> str:
    """An articulated object's joint in the mirrored object frame (points ``M x``): anchor and part placement
    ``M x``, axis ``-M a`` (a reflection turns rotations the other way), so the angles keep their sign."""
    import json

    spec = json.loads(joint)
    m = [-1.0, 1.0, 1.0]
    spec["anchor"] = [a * b for a, b in zip(spec["anchor"], m, strict=True)]
    spec["part_pos"] = [a * b for a, b in zip(spec.get("part_pos", [0.0, 0.0, 0.0]), m, strict=True)]
    spec["axis"] = [-a * b if spec["type"] == "hinge" else a * b for a, b in zip(spec["axis"], m, strict=True)]
    return json.dumps(spec)


def crop(seq: Sequence, start: int = 0, stop: int | None = None) -> Sequence:
    """Frames ``[start, stop)``."""
    return seq[start:stop]


def long_enough(seq: Sequence, min_frames: int) -> bool:
    """Length filter: at least ``min_frames`` frames."""
    return seq.num_frames >= min_frames


def add_keypoint_noise(seq: Sequence, sigma: float, generator: torch.Generator | None = None) -> Sequence:
    """Gaussian noise ``N(0, sigma^2)`` (m) on every hand keypoint (the robustness study); velocities recomputed."""
    if sigma <= 0:
        return seq
    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        noisy = h.joints + sigma * torch.randn(h.joints.shape, generator=generator)
        new = make_hand(noisy, h.wrist_quat, seq.fps, side, wrist_pos=noisy[:, 0])
        new.tip_object_dist = h.tip_object_dist
        hands[side] = new
    return _replace_hands(seq, hands)


def tip_object_distances(seq: Sequence, meshes: dict[str, object]) -> Sequence:
    """Fill every hand's ``tip_object_dist`` ``(T, 5)`` from the object meshes.

    The value is the signed distance (m, positive outside) from each fingertip keypoint to the nearest object
    surface, min over objects (``inf`` without objects).

    Args:
        seq: the sequence.
        meshes: ``{object name: trimesh.Trimesh}`` in each object's frame.
    """
    from maniptrans.data.objects import signed_distance

    for side in seq.sides:
        h = seq.hands[side]
        tips = h.joints[:, TIPS]  # (T, 5, 3)
        best = torch.full(tips.shape[:2], math.inf)
        for name in seq.object_names:
            o = seq.objects[name]
            frames = [(o.pos, quat_to_matrix(o.quat), meshes[name])]  # (T, 3), (T, 3, 3), mesh in that frame
            if o.articulated:  # the part at each frame's joint value: a finger on a lid touches the object
                from maniptrans.data.articulated import parse_joint, part_mesh_in_base, part_poses

                pos, rot = part_poses(o)
                part = part_mesh_in_base(o)
                part.apply_translation(-np.asarray(parse_joint(o.joint, name)["anchor"]))
                frames.append((torch.as_tensor(pos), torch.as_tensor(rot), part))
            for pos, R, mesh in frames:
                R, pos = R.to(tips.dtype), pos.to(tips.dtype)
                local = torch.einsum("tji,tkj->tki", R, tips - pos[:, None])  # R^T (p - pos)
                d = signed_distance(mesh, local.reshape(-1, 3).double().numpy())
                best = torch.minimum(best, torch.as_tensor(d, dtype=torch.float32).reshape(best.shape))
        h.tip_object_dist = best
    return seq


def held_weight(height: torch.Tensor, fps: float, lift: float = 0.005, lead: float = 0.25, lag: float = 0.1):
    """``(T,)`` in [0, 1]: 1 while an object is off its support, ramping up over ``lead`` s before each lift-off
    and down over ``lag`` s after each touchdown, 0 otherwise.

    Args:
        height: ``(T,)`` the object's height (m); its lowest value is taken as resting.
        fps: frames per second.
        lift: m above the lowest height that count as off the support.
        lead: s of the ramp before a lift-off (the grip forms before the object leaves the table).
        lag: s of the ramp after a touchdown.
    """
    held = (height - height.min()) > lift
    T = len(held)
    if not bool(held.any()):
        return torch.zeros(T)
    t = torch.arange(T, dtype=torch.float64)
    frames = t[held]
    nxt = frames[torch.searchsorted(frames, t).clamp(max=len(frames) - 1)]  # the next held frame (or the last)
    prev = frames[(torch.searchsorted(frames, t, right=True) - 1).clamp(min=0)]  # the last held frame (or the first)
    before = torch.where(nxt >= t, 1 - (nxt - t) / max(lead * fps, 1e-9), torch.zeros(()))
    after = torch.where(prev <= t, 1 - (t - prev) / max(lag * fps, 1e-9), torch.zeros(()))
    return torch.maximum(before, after).clamp(0, 1).float()


def press_tips(
    seq: Sequence,
    meshes: dict[str, object],
    depth: float,
    reach: float = 0.02,
    full: float = 0.012,
    while_held: bool = False,
    held_lead: float = 0.25,
) -> Sequence:
    """Move fingertip keypoints near an object onto it, ``depth`` (m) inside its surface; velocities follow.

    Capture keypoints are joint centres: in a firm grasp the fingertip keypoints sit several mm off the object, so
    a robot hand that tracks them exactly never squeezes. A tip whose distance ``d`` to the nearest object is
    below ``reach`` moves by ``w (target - tip)`` towards ``target`` = the nearest surface point minus ``depth``
    along that face's outward normal, with ``w`` rising linearly from 0 at ``reach`` to 1 at ``full`` and closer
    (also inside the object, so penetrating tips move out to ``depth``). The fingertip-to-object distances stay the
    human's: they time the contact reward and the contact termination (when the human touches), which pressing
    the targets must not move earlier.

    With ``while_held``, ``w`` is also scaled by that object's :func:`held_weight`: the tips press only while the
    object is off the table (from ``held_lead`` s before the lift), and let go of it once it is put down, where
    a squeeze that outlasts the human's carries the object away as the hand withdraws.

    Args:
        seq: the sequence; its ``tip_object_dist`` must be filled (:func:`tip_object_distances`).
        meshes: ``{object name: trimesh.Trimesh}`` in each object's frame.
        depth: m inside the surface; ``<= 0`` returns ``seq`` unchanged.
        reach: m: tips farther than this are left alone.
        full: m: tips this close or closer are fully pressed (``< reach``).
        while_held: press only around the frames where the nearest object is lifted.
        held_lead: s before each lift over which the press ramps up (``while_held``).
    """
    import trimesh

    if depth <= 0 or not seq.object_names:
        return seq
    if not 0 <= full < reach:
        raise ValueError(f"press_full must be in [0, press_range): got {full} and {reach}")
    ones = torch.ones(seq.num_frames)
    held = {
        n: held_weight(seq.objects[n].pos[:, 2], seq.fps, lead=held_lead) if while_held else ones
        for n in seq.object_names
    }
    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        joints = h.joints.clone()
        tips = joints[:, TIPS]  # (T, 5, 3)
        w = ((reach - h.tip_object_dist) / (reach - full)).clamp(0, 1)  # (T, 5); inf distance -> 0
        best = torch.full(tips.shape[:2], math.inf)
        target = tips.clone()
        scale = torch.ones(tips.shape[:2])  # (T, 5) the nearest object's held weight
        for name in seq.object_names:
            o = seq.objects[name]
            mesh = meshes[name] if meshes[name].is_watertight else meshes[name].convex_hull  # as signed_distance
            R = quat_to_matrix(o.quat)  # (T, 3, 3)
            local = torch.einsum("tji,tkj->tki", R, tips - o.pos[:, None])  # R^T (p - pos)
            closest, dist, face = trimesh.proximity.closest_point(mesh, local.reshape(-1, 3).double().numpy())
            normal = torch.as_tensor(mesh.face_normals[face], dtype=torch.float32).reshape(local.shape)
            goal_local = torch.as_tensor(closest, dtype=torch.float32).reshape(local.shape) - depth * normal
            goal = torch.einsum("tij,tkj->tki", R, goal_local) + o.pos[:, None]
            dist = torch.as_tensor(dist, dtype=torch.float32).reshape(best.shape)
            nearer = dist < best
            best = torch.where(nearer, dist, best)
            target = torch.where(nearer[..., None], goal, target)
            scale = torch.where(nearer, held[name][:, None].expand_as(scale), scale)
        joints[:, TIPS] = tips + (w * scale)[..., None] * (target - tips)
        new = make_hand(joints, h.wrist_quat, seq.fps, side, wrist_pos=h.wrist_pos)
        new.tip_object_dist = h.tip_object_dist
        hands[side] = new
    return _replace_hands(seq, hands)


def squeeze_hands(seq: Sequence, depth: float, reach: float = 0.02, full: float = 0.012) -> Sequence:
    """Shift each hand that touches an object ``depth`` (m) towards it, the whole hand rigidly; velocities follow.

    A hand that tracks a capture exactly only touches the object: between two flat hands a box is held by the
    squeeze alone, which the keypoints (joint centres off the skin) do not carry. In frames where the hand's
    nearest fingertip is closer than ``reach`` to an object, every keypoint and the wrist move by
    ``w depth u``, ``u`` the unit vector from the hand's keypoint centroid to the nearest object's centre and
    ``w`` rising linearly from 0 at ``reach`` to 1 at ``full`` and closer; the wrist controller's error to that
    target is the squeeze. The fingertip-to-object distances stay the human's (they time the contact terms).

    Args:
        seq: the sequence; its ``tip_object_dist`` must be filled (:func:`tip_object_distances`).
        depth: m; ``<= 0`` returns ``seq`` unchanged.
        reach: m: hands whose tips are all farther than this are left alone.
        full: m: a tip this close or closer squeezes fully (``< reach``).
    """
    if depth <= 0 or not seq.object_names:
        return seq
    if not 0 <= full < reach:
        raise ValueError(f"press_full must be in [0, press_range): got {full} and {reach}")
    centres = torch.stack([seq.objects[n].pos for n in seq.object_names], 1)  # (T, K, 3)
    hands = {}
    for side in seq.sides:
        h = seq.hands[side]
        w = ((reach - h.tip_object_dist.min(-1).values) / (reach - full)).clamp(0, 1)  # (T,)
        centroid = h.joints.mean(1)  # (T, 3)
        to_centres = centres - centroid[:, None]  # (T, K, 3)
        nearest = to_centres.norm(dim=-1).argmin(-1)  # (T,)
        u = torch.nn.functional.normalize(to_centres[torch.arange(len(w)), nearest], dim=-1)
        shift = (w * depth)[:, None] * u  # (T, 3)
        new = make_hand(h.joints + shift[:, None], h.wrist_quat, seq.fps, side, wrist_pos=h.wrist_pos + shift)
        new.tip_object_dist = h.tip_object_dist
        hands[side] = new
    return _replace_hands(seq, hands)


def preprocess(seqs: list[Sequence], cfg, meshes_for=None) -> list[Sequence]:
    """Apply the configured chain (see :class:`maniptrans.config.PreprocessConfig`) to loaded sequences.

    Order: resample, wrist shift, crop, length filter, mirror (adds the mirrored copies), keypoint noise,
    fingertip-object distances, fingertip press (``press_depth`` > 0), whole-hand squeeze (``squeeze_depth`` > 0).

    Args:
        seqs: sequences at their native rate.
        cfg: a ``PreprocessConfig``.
        meshes_for: ``callable(seq) -> {object name: mesh}``; default loads ``ObjectTrajectory.mesh_path``.
    """
    from maniptrans.data.objects import object_mesh

    if meshes_for is None:

        def meshes_for(seq):
            return {n: object_mesh(seq.objects[n].mesh_path) for n in seq.object_names}

    gen = torch.Generator().manual_seed(cfg.noise_seed)
    out = []
    for seq in seqs:
        seq = resample(seq, cfg.fps, cfg.velocity_window)
        if cfg.wrist_shift:
            seq = apply_wrist_shift(seq)
        stop = None if cfg.max_frames is None else cfg.start_frame + cfg.max_frames
        seq = crop(seq, cfg.start_frame, stop)
        if not long_enough(seq, cfg.min_frames):
            _log.warning(
                "%s: dropped, %d frames at %g fps after cropping (data.preprocess.min_frames=%d)",
                seq.name,
                seq.num_frames,
                cfg.fps,
                cfg.min_frames,
            )
            continue
        variants = [seq, mirror(seq)] if cfg.mirror else [seq]
        for v in variants:
            v = add_keypoint_noise(v, cfg.keypoint_noise, gen)
            if (cfg.tip_distances or cfg.press_depth > 0 or cfg.squeeze_depth > 0) and v.object_names:
                meshes = meshes_for(v)
                v = tip_object_distances(v, meshes)
                v = press_tips(
                    v, meshes, cfg.press_depth, cfg.press_range, cfg.press_full, cfg.press_while_held, cfg.press_lead
                )
                v = squeeze_hands(v, cfg.squeeze_depth, cfg.press_range, cfg.press_full)
            out.append(v)
    return out


def single_side(seq: Sequence, side: str) -> Sequence:
    """The sequence's ``side`` hand alone (mirroring the other hand when it lacks one); objects dropped (imitator
    training data)."""
    if side not in seq.sides:
        seq = mirror(seq)
    return make_sequence(
        {side: seq.hands[side]}, name=seq.name, fps=seq.fps, source=seq.source, description=seq.description
    )
