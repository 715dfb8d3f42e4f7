"""MP4 videos of rollouts: the simulated hand(s) and objects, the reference human keypoints, a ghost of the object
reference, and a text overlay.

The render-only model comes from the same scene builder as the simulation (:func:`maniptrans.sim.scene.build_scene`),
so the hands and objects look as simulated. Each frame's ``qpos`` is set from the rollout and only the kinematics
run (no physics). Two kinds of extra drawing:

- The object reference is a **mocap body** added to the render-only model: non-colliding (``contype = conaffinity =
  0``), massless to the renderer, with the object's own mesh geoms at ``alpha`` ~0.3. A body in the model (rather
  than user geoms) keeps MuJoCo's mesh rendering and transparency sorting for arbitrary meshes, and its pose is
  readable from ``data.xpos`` / ``data.xquat``, which the tests check.
- The human keypoints are **user geoms** (``mjvGeom`` spheres and capsules appended to the scene after
  ``update_scene``): they change length every frame (bones), which fixed-size model geoms cannot.

An articulated object (a base and a part on one hinge or slide) is built as in the simulation; each frame sets its
joint's ``qpos`` from the rollout's ``articulation`` too, so the part moves as simulated. Its ghost is two mocap
bodies, the base at the reference pose and the part at the forward kinematics of that pose and the reference joint
value (:meth:`~maniptrans.data.articulated.ArticulatedObject.part_pose`).

MP4 encoding uses PyAV (FFmpeg's libraries ship inside its wheels; no system package). H.264 in ``yuv420p`` needs
even width and height.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np

from maniptrans.atomic import temp_path
from maniptrans.config import ObjectsConfig, SimConfig
from maniptrans.data.articulated import ArticulatedObject, articulated_object_of, parse_joint
from maniptrans.data.objects import RigidObject, asset_settings, object_mesh
from maniptrans.embodiments import Embodiment
from maniptrans.eval.rollout import ObjectRollout, Rollout
from maniptrans.export.frame_errors import articulation_unit, frame_errors, running_mean
from maniptrans.export.render import make_renderer
from maniptrans.sim.scene import build_scene

#: Bones of the 21-keypoint hand (REFERENCE.md section 1): wrist to each finger's proximal joint, then the chains.
HAND_BONES: tuple[tuple[int, int], ...] = tuple(
    (0 if j == 0 else 4 * f + j, 4 * f + j + 1) for f in range(5) for j in range(4)
)
KEYPOINT_RGBA = np.array([0.9, 0.1, 0.35, 1.0], dtype=np.float32)
BONE_RGBA = np.array([0.95, 0.45, 0.6, 1.0], dtype=np.float32)
GHOST_PREFIX = "ghost/"
KEYPOINT_MODES = ("beside", "over", "none")


@dataclass
class RenderModel:
    """A render-only model built like the simulated scene, plus the reference ghosts.

    Attributes:
        model: compiled model (hands, table, objects, one ghost mocap body per object).
        data: its data.
        qpos_root: per side, the ``(7,)`` qpos addresses of the hand's free joint.
        qpos_joints: per side, ``{joint name: qpos address}``.
        qpos_objects: per object name, the ``(7,)`` qpos addresses of its free joint (an articulated object's base).
        ghost_mocap: per object name, the ghost body's mocap index.
        ghost_body: per object name, the ghost body id.
        qpos_articulation: per articulated object name, the qpos address of its part's joint.
        articulated: per articulated object name, the object (its joint, for the ghost part's pose).
        ghost_part_mocap: per articulated object name, the mocap index of its part's ghost.
        ghost_part_body: per articulated object name, the body id of its part's ghost.
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    qpos_root: dict[str, np.ndarray]
    qpos_joints: dict[str, dict[str, int]]
    qpos_objects: dict[str, np.ndarray]
    ghost_mocap: dict[str, int]
    ghost_body: dict[str, int]
    qpos_articulation: dict[str, int] = field(default_factory=dict)
    articulated: dict[str, ArticulatedObject] = field(default_factory=dict)
    ghost_part_mocap: dict[str, int] = field(default_factory=dict)
    ghost_part_body: dict[str, int] = field(default_factory=dict)


def rollout_objects(
    rollout: Rollout, objects_cfg: ObjectsConfig | None = None
) -> list[RigidObject | ArticulatedObject]:
    """The rollout's objects as scene objects (meshes from ``mesh_path``, convex parts as in the simulation; an
    articulated object from its ``mesh_path``, ``part_mesh_path`` and ``joint``, as the simulation builds it).

    Raises:
        ValueError: an object without a ``mesh_path``, or an articulated one without its part mesh or joint (pass
            the scene's objects to :func:`render_rollout` instead).
    """
    c = objects_cfg or ObjectsConfig()
    for o in rollout.objects:
        if not o.mesh_path or (o.articulated and not (o.part_mesh_path and o.joint)):
            what = "part_mesh_path or joint" if o.mesh_path else "mesh_path"
            raise ValueError(
                f"rollout '{rollout.sequence}': object '{o.name}' has no {what}; record it with the sequences "
                "(record_rollouts(..., sequences=...)) or pass objects= to render_rollout"
            )
    asset = asset_settings(c)
    return [
        _articulated_object(o, asset)
        if o.articulated
        else RigidObject.from_mesh(o.name, object_mesh(o.mesh_path), None, **asset)
        for o in rollout.objects
    ]


def _articulated_object(o: ObjectRollout, asset: dict) -> ArticulatedObject:
    """The scene object of an articulated record, built by the simulation's own
    :func:`~maniptrans.data.articulated.articulated_object_of` from the record's meshes and joint."""
    spec = parse_joint(o.joint, f"rollout object '{o.name}'")
    if o.joint_type and spec["type"] != o.joint_type:
        raise ValueError(f"rollout object '{o.name}': joint_type {o.joint_type!r} but its joint is {spec['type']!r}")
    traj = SimpleNamespace(
        name=o.name, mesh_path=o.mesh_path, part_mesh_path=o.part_mesh_path, joint=o.joint, mass=float("nan")
    )
    return articulated_object_of(traj, **asset)


def _add_ghost(spec: mujoco.MjSpec, name: str, obj: RigidObject, alpha: float) -> None:
    """A non-colliding, massless mocap body ``name`` with ``obj``'s convex parts (meshes ``<obj.name>/hull<i>``)."""
    body = spec.worldbody.add_body(name=name, mocap=True)
    for i in range(len(obj.hulls)):
        body.add_geom(
            name=f"{name}/hull{i}",
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"{obj.name}/hull{i}",
            contype=0,
            conaffinity=0,
            mass=0.0,
            density=0.0,
            rgba=[0.35, 0.6, 0.35, alpha],
            group=1,
        )


def build_render_model(
    embodiment: Embodiment,
    sides: Sequence[str],
    objects: Sequence[RigidObject | ArticulatedObject] = (),
    sim: SimConfig | None = None,
    ghost: bool = True,
    ghost_alpha: float = 0.3,
    hand_alpha: float = 1.0,
) -> RenderModel:
    """The scene of the simulation with a translucent, non-colliding ghost (mocap body) per object (two for an
    articulated object: its base and its part).

    Args:
        embodiment: the hand plugin.
        sides: hands, e.g. ``("right",)``.
        objects: the scene's objects, rigid or articulated (see :func:`rollout_objects`).
        sim: physics settings the scene was built with (table size, hull caps); defaults when None.
        ghost: add the ghosts.
        ghost_alpha: their opacity.
        hand_alpha: the robot hands' opacity (below 1 shows keypoints drawn inside them).

    Returns:
        The :class:`RenderModel`.
    """
    scene = build_scene(embodiment, tuple(sides), list(objects), sim)
    spec = scene.spec
    articulated = {o.name: o for o in objects if isinstance(o, ArticulatedObject)}
    for obj in objects if ghost else ():
        if obj.name in articulated:
            _add_ghost(spec, f"{GHOST_PREFIX}{obj.name}", obj.base, ghost_alpha)
            _add_ghost(spec, f"{GHOST_PREFIX}{obj.part.name}", obj.part, ghost_alpha)
        else:
            _add_ghost(spec, f"{GHOST_PREFIX}{obj.name}", obj, ghost_alpha)
    model = spec.compile()
    qpos_root, qpos_joints = {}, {}
    for side in sides:
        root = model.body(f"{side}/{embodiment.hand(side).root_body}").id
        model.geom_rgba[model.body_rootid[model.geom_bodyid] == root, 3] *= hand_alpha
        adr = model.joint(f"{side}/root").qposadr[0]
        qpos_root[side] = np.arange(adr, adr + 7)
        qpos_joints[side] = {
            jn: int(model.joint(f"{side}/{jn}").qposadr[0]) for jn in embodiment.hand(side).joint_names
        }
    qpos_objects = {}
    for obj in objects:
        adr = model.joint(f"{obj.name}/root").qposadr[0]
        qpos_objects[obj.name] = np.arange(adr, adr + 7)
    ghost_body = {o.name: model.body(f"{GHOST_PREFIX}{o.name}").id for o in objects if ghost}
    ghost_mocap = {n: int(model.body_mocapid[b]) for n, b in ghost_body.items()}
    # the scene's own joint addresses: the ghosts are mocap bodies (no joints), so recompiling moves no qpos
    qpos_articulation = {n: int(scene.objects[n].joint_qpos) for n in articulated}
    ghost_part_body = {n: model.body(f"{GHOST_PREFIX}{o.part.name}").id for n, o in articulated.items() if ghost}
    ghost_part_mocap = {n: int(model.body_mocapid[b]) for n, b in ghost_part_body.items()}
    return RenderModel(
        model,
        mujoco.MjData(model),
        qpos_root,
        qpos_joints,
        qpos_objects,
        ghost_mocap,
        ghost_body,
        qpos_articulation,
        articulated,
        ghost_part_mocap,
        ghost_part_body,
    )


def set_frame(rm: RenderModel, rollout: Rollout, i: int) -> None:
    """Put frame ``i`` of the rollout into ``rm.data`` (hands, objects and their parts' joints, ghosts at the
    reference) and run the kinematics (``mj_kinematics`` + ``mj_camlight``; no physics).

    Raises:
        KeyError: the rollout names a side, joint or object the render model lacks.
    """
    d = rm.data
    for side, h in rollout.hands.items():
        if side not in rm.qpos_root:
            raise KeyError(f"rollout has a '{side}' hand; the render model has {sorted(rm.qpos_root)}")
        d.qpos[rm.qpos_root[side]] = h.state[i, :7]
        joints = rm.qpos_joints[side]
        missing = [j for j in h.joint_names if j not in joints]
        if missing:
            raise KeyError(f"rollout joints {missing} of the {side} hand are not in the render model")
        d.qpos[[joints[j] for j in h.joint_names]] = h.q[i]
    for o in rollout.objects:
        if o.name not in rm.qpos_objects:
            raise KeyError(f"rollout object '{o.name}' is not in the render model (has {sorted(rm.qpos_objects)})")
        d.qpos[rm.qpos_objects[o.name]] = o.state[i, :7]
        if o.name in rm.qpos_articulation and o.articulated:
            d.qpos[rm.qpos_articulation[o.name]] = o.articulation[i]
        if o.name in rm.ghost_mocap:
            m = rm.ghost_mocap[o.name]
            d.mocap_pos[m] = o.ref_pos[i]
            d.mocap_quat[m] = o.ref_quat[i]
        if o.name in rm.ghost_part_mocap and o.ref_articulation is not None:
            m = rm.ghost_part_mocap[o.name]
            d.mocap_pos[m], d.mocap_quat[m] = _part_pose(rm.articulated[o.name], o, i)
    mujoco.mj_kinematics(rm.model, d)
    mujoco.mj_camlight(rm.model, d)


def _part_pose(obj: ArticulatedObject, o: ObjectRollout, i: int) -> tuple[np.ndarray, np.ndarray]:
    """The reference pose ``(pos (3,), quat wxyz (4,))`` of an articulated object's part at frame ``i``."""
    rot = np.zeros(9)
    quat = np.asarray(o.ref_quat[i], dtype=np.float64)
    mujoco.mju_quat2Mat(rot, quat / np.linalg.norm(quat))
    pos, part_rot = obj.part_pose(o.ref_pos[i], rot.reshape(3, 3), float(o.ref_articulation[i]))
    part_quat = np.zeros(4)
    mujoco.mju_mat2Quat(part_quat, np.ascontiguousarray(part_rot).ravel())
    return pos, part_quat


def add_skeleton(
    scene: mujoco.MjvScene,
    points: np.ndarray,
    radius: float = 0.006,
    bone_radius: float = 0.0035,
    rgba: np.ndarray = KEYPOINT_RGBA,
    bone_rgba: np.ndarray = BONE_RGBA,
) -> int:
    """Append a hand skeleton (spheres at the keypoints, capsules along :data:`HAND_BONES`) as user geoms.

    Args:
        scene: the scene after ``update_scene`` (its ``ngeom`` grows).
        points: ``(21, 3)`` keypoint positions (m, world); non-finite points and their bones are skipped.
        radius: sphere radius (m).
        bone_radius: capsule radius (m).
        rgba: sphere colour.
        bone_rgba: capsule colour.

    Returns:
        The number of geoms added.

    Raises:
        RuntimeError: the scene has no room left (``max_geom``).
    """
    ok = np.isfinite(points).all(-1)
    eye = np.eye(3).ravel()
    added = 0

    def slot() -> mujoco.MjvGeom:
        if scene.ngeom >= scene.maxgeom:
            raise RuntimeError(f"render scene is full ({scene.maxgeom} geoms); raise max_geom")
        return scene.geoms[scene.ngeom]

    for k in np.flatnonzero(ok):
        g = slot()
        size = np.array([radius, 0.0, 0.0])
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_SPHERE, size, points[k].astype(float), eye, rgba)
        g.category = mujoco.mjtCatBit.mjCAT_DECOR
        scene.ngeom += 1
        added += 1
    for a, b in HAND_BONES:
        if not (ok[a] and ok[b]) or np.linalg.norm(points[a] - points[b]) < 1e-6:
            continue
        g = slot()
        mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), eye, bone_rgba)
        mujoco.mjv_connector(
            g, mujoco.mjtGeom.mjGEOM_CAPSULE, bone_radius, points[a].astype(float), points[b].astype(float)
        )
        g.category = mujoco.mjtCatBit.mjCAT_DECOR
        scene.ngeom += 1
        added += 1
    return added


def _auto_camera(rollout: Rollout, offsets: dict[str, np.ndarray], azimuth: float, elevation: float):
    """A free camera looking at the centre of everything drawn, far enough to keep it all in view."""
    pts = [h.state[:, :3] for h in rollout.hands.values()]
    pts += [h.human_keypoints.reshape(-1, 3) + offsets[s] for s, h in rollout.hands.items()]
    pts += [o.state[:, :3] for o in rollout.objects] + [o.ref_pos for o in rollout.objects]
    pts = np.concatenate(pts)
    pts = pts[np.isfinite(pts).all(-1)]
    lo, hi = pts.min(0), pts.max(0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = (lo + hi) / 2
    # the points are hand roots and keypoints: leave room for the hands' bodies around the roots (~0.2 m)
    cam.distance = max(0.3, 1.1 * float(np.linalg.norm(hi - lo)) + 0.3)
    cam.azimuth, cam.elevation = azimuth, elevation
    return cam


def _camera_right(rm: RenderModel, camera: str | int, azimuth: float) -> np.ndarray:
    """The camera's horizontal axis in the world (image left to right), ``(3,)``.

    Raises:
        ValueError: ``camera`` names no camera of the model.
    """
    m = rm.model
    if isinstance(camera, str) and camera != "auto":
        names = [m.camera(i).name for i in range(m.ncam)]
        if camera not in names:
            raise ValueError(f"camera={camera!r}: not a camera of the scene; expected 'auto', -1 or one of {names}")
        camera = m.camera(camera).id
    if isinstance(camera, int) and camera >= 0:
        if camera >= m.ncam:
            raise ValueError(f"camera={camera}: the scene has {m.ncam} cameras")
        mujoco.mj_kinematics(m, rm.data)
        mujoco.mj_camlight(m, rm.data)
        return rm.data.cam_xmat[camera].reshape(3, 3)[:, 0].copy()
    if camera != "auto":  # MuJoCo's default free camera
        azimuth = float(m.vis.global_.azimuth)
    a = math.radians(azimuth)  # a free camera looks along (cos a, sin a, .): its right is (sin a, -cos a, 0)
    return np.array([math.sin(a), -math.cos(a), 0.0])


def keypoint_offsets(
    rollout: Rollout, mode: str, offset: float | Sequence[float], right_axis: np.ndarray
) -> dict[str, np.ndarray]:
    """Where the drawn human keypoints go relative to the reference, per side, ``(3,)`` metres.

    ``mode="beside"`` with a scalar ``offset`` shifts along the camera's horizontal axis ``right_axis``, away from
    the rest of the scene: to the side of the image opposite the mean of the other hand's wrist and the objects'
    reference positions (so the keypoints land outside, not behind an object or over the other hand); with nothing
    else in the scene, or when it is straight behind, the right hand's keypoints go to the image's left and the
    left hand's to its right. A 3-vector ``offset`` is a world offset for every hand. ``"over"`` and ``"none"``
    give zeros.

    Raises:
        ValueError: an unknown mode or an offset that is neither a scalar nor a 3-vector.
    """
    sides = list(rollout.hands)
    if mode not in KEYPOINT_MODES:
        raise ValueError(f"keypoints={mode!r}: expected one of {KEYPOINT_MODES}")
    if mode != "beside":
        return {s: np.zeros(3) for s in sides}
    off = np.asarray(offset, dtype=float)
    if off.ndim == 1 and off.shape == (3,):
        return {s: off.copy() for s in sides}
    if off.ndim != 0:
        raise ValueError(f"keypoint_offset must be a distance (m) or a 3-vector, got shape {off.shape}")
    wrist = {s: np.nanmean(h.human_keypoints[:, 0], axis=0) for s, h in rollout.hands.items()}
    out = {}
    for side in sides:
        others = [wrist[s] for s in sides if s != side] + [np.nanmean(o.ref_pos, axis=0) for o in rollout.objects]
        d = float(np.dot(wrist[side] - np.mean(others, axis=0), right_axis)) if others else 0.0
        sign = float(np.sign(d)) if np.isfinite(d) and abs(d) > 1e-3 else (-1.0 if side == "right" else 1.0)
        out[side] = sign * float(off) * right_axis
    return out


def _overlay(frame: np.ndarray, lines: list[str]) -> np.ndarray:
    """Draw ``lines`` of text at the top left of an RGB frame (PIL; a dark box behind the text)."""
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    size = max(10, frame.shape[0] // 32)
    try:
        font = ImageFont.load_default(size=size)
    except (TypeError, OSError):  # Pillow without FreeType: the fixed bitmap font
        font = ImageFont.load_default()
    text = "\n".join(lines)
    box = draw.multiline_textbbox((6, 4), text, font=font)
    draw.rectangle((box[0] - 4, box[1] - 3, box[2] + 4, box[3] + 3), fill=(0, 0, 0))
    draw.multiline_text((6, 4), text, fill=(255, 255, 255), font=font)
    return np.asarray(img)


def render_frames(
    rollout: Rollout,
    rm: RenderModel,
    *,
    width: int = 640,
    height: int = 480,
    camera: str | int = "auto",
    keypoints: str = "beside",
    keypoint_offset: float | Sequence[float] = 0.15,
    overlay: bool = True,
    azimuth: float = 160.0,
    elevation: float = -35.0,
    max_frames: int | None = None,
) -> Iterator[np.ndarray]:
    """Render the rollout frame by frame (see :func:`render_rollout` for the arguments).

    Yields:
        ``(height, width, 3)`` uint8 RGB frames.

    Raises:
        RenderingUnavailable: no OpenGL backend works.
    """
    right = _camera_right(rm, camera, azimuth)
    offsets = keypoint_offsets(rollout, keypoints, keypoint_offset, right)
    cam = _auto_camera(rollout, offsets, azimuth, elevation) if camera == "auto" else camera
    errors = frame_errors(rollout) if overlay else {}
    so_far = {k: running_mean(v) for k, v in errors.items()}
    T = rollout.num_frames if max_frames is None else min(rollout.num_frames, max_frames)
    option = mujoco.MjvOption()
    option.sitegroup[:] = 0  # no sites (the wrist and world reference sites are not part of the picture)
    renderer = make_renderer(rm.model, width, height)
    try:
        for i in range(T):
            set_frame(rm, rollout, i)
            renderer.update_scene(rm.data, camera=cam, scene_option=option)
            if keypoints != "none":
                for side, h in rollout.hands.items():
                    add_skeleton(renderer.scene, h.human_keypoints[i] + offsets[side])
            frame = renderer.render()
            if overlay:
                frame = _overlay(frame, _overlay_lines(rollout, i, T, so_far))
            yield frame
    finally:
        renderer.close()


def _overlay_lines(rollout: Rollout, i: int, T: int, so_far: dict[str, np.ndarray]) -> list[str]:
    lines = [f"{rollout.sequence}  {rollout.embodiment}  {rollout.method}", f"frame {i}/{T - 1}"]
    errs = f"E_ft {so_far['E_ft'][i]:.2f} cm"
    if "E_t" in so_far:
        errs += f"  E_t {so_far['E_t'][i]:.2f} cm  E_r {so_far['E_r'][i]:.1f} deg"
    if "E_a" in so_far:
        errs += f"  E_a {so_far['E_a'][i]:.1f} {articulation_unit(rollout)}"
    lines.append(errs + " (so far)")
    return lines


def write_mp4(frames: Iterable[np.ndarray], path: str | Path, fps: float, crf: int = 23) -> tuple[Path, int]:
    """Encode RGB frames to an H.264 MP4 (written to a temporary name, then renamed).

    Args:
        frames: ``(H, W, 3)`` uint8 frames, all the same size; ``H`` and ``W`` even.
        path: output ``.mp4``.
        fps: frames per second.
        crf: H.264 quality (0 lossless .. 51 worst; 23 is FFmpeg's default).

    Returns:
        ``(path, number of frames written)``.

    Raises:
        ValueError: no frames, odd or changing frame sizes.
    """
    import av

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path, keep_suffix=True)
    n, size = 0, None
    try:
        with av.open(str(tmp), mode="w", format="mp4") as container:
            stream = None
            for frame in frames:
                frame = np.ascontiguousarray(frame, dtype=np.uint8)
                if stream is None:
                    size = frame.shape[:2]
                    if frame.ndim != 3 or frame.shape[2] != 3 or size[0] % 2 or size[1] % 2:
                        raise ValueError(f"{path}: frames must be (H, W, 3) with even H and W, got {frame.shape}")
                    stream = container.add_stream("libx264", rate=_rate(fps))
                    stream.width, stream.height = size[1], size[0]
                    stream.pix_fmt = "yuv420p"
                    stream.options = {"crf": str(crf)}
                elif frame.shape[:2] != size:
                    raise ValueError(f"{path}: frame {n} is {frame.shape[:2]}, the first was {size}")
                for packet in stream.encode(av.VideoFrame.from_ndarray(frame, format="rgb24")):
                    container.mux(packet)
                n += 1
            if stream is None:
                raise ValueError(f"{path}: no frames to write")
            for packet in stream.encode():
                container.mux(packet)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return path, n


def _rate(fps: float):
    from fractions import Fraction

    return Fraction(fps).limit_denominator(1001)


def render_rollout(
    rollout: Rollout,
    embodiment: Embodiment,
    path: str | Path,
    *,
    width: int = 640,
    height: int = 480,
    fps: float | None = None,
    camera: str | int = "auto",
    keypoints: str = "beside",
    keypoint_offset: float | Sequence[float] = 0.15,
    ghost: bool = True,
    ghost_alpha: float = 0.3,
    hand_alpha: float | None = None,
    overlay: bool = True,
    sim: SimConfig | None = None,
    objects: Sequence[RigidObject | ArticulatedObject] | None = None,
    objects_cfg: ObjectsConfig | None = None,
    max_frames: int | None = None,
    azimuth: float = 160.0,
    elevation: float = -35.0,
) -> Path:
    """Render a rollout to an MP4: the simulated hands and objects, the reference keypoints, the object ghosts.

    Args:
        rollout: the episode.
        embodiment: the hand it was simulated with (``rollout.embodiment``).
        path: output ``.mp4`` (parents are created; written atomically).
        width: pixels (even).
        height: pixels (even).
        fps: playback rate; default the rollout's control rate (real time).
        camera: a camera of the scene (``"overview"``), a camera id, ``-1`` for MuJoCo's default free camera, or
            ``"auto"``: a free camera at ``azimuth``/``elevation`` (deg) framing all hands, keypoints and objects.
        keypoints: the reference human keypoints (21 per hand: spheres and bone capsules in pink): ``"beside"``
            the robot hand (shifted by ``keypoint_offset``), ``"over"`` it (at the reference), or ``"none"``.
        keypoint_offset: for ``"beside"``: a distance (m) along the camera's horizontal axis, away from the rest of
            the scene (:func:`keypoint_offsets`), or a world 3-vector (m) for every hand.
        ghost: draw each object's reference pose as a translucent copy of it.
        ghost_alpha: the ghost's opacity.
        hand_alpha: the robot hands' opacity; default 0.5 with ``keypoints="over"`` (the skeleton shows through),
            else 1.
        overlay: text at the top left: sequence, method, frame index, E_ft (and E_t, E_r; E_a with an articulated
            object) averaged so far.
        sim: the simulation's physics settings (table size, hull caps), defaults when None.
        objects: the scene's objects; default built from the rollout's ``mesh_path``s (and an articulated object's
            ``part_mesh_path`` and ``joint``; :func:`rollout_objects`).
        objects_cfg: settings for building them (convex decomposition), defaults when None.
        max_frames: render at most this many frames.
        azimuth: for ``camera="auto"``.
        elevation: for ``camera="auto"``.

    Returns:
        The written path.

    Raises:
        RenderingUnavailable: no OpenGL backend works (the message says what to install).
        ValueError: odd frame size, unknown ``keypoints`` mode, an empty rollout.
    """
    if width % 2 or height % 2:
        raise ValueError(f"video size {width}x{height}: H.264 needs even width and height")
    if rollout.num_frames == 0:
        raise ValueError(f"rollout of '{rollout.sequence}' has no frames")
    objs = list(objects) if objects is not None else rollout_objects(rollout, objects_cfg)
    if hand_alpha is None:
        hand_alpha = 0.5 if keypoints == "over" else 1.0
    rm = build_render_model(embodiment, list(rollout.hands), objs, sim, ghost, ghost_alpha, hand_alpha)
    frames = render_frames(
        rollout,
        rm,
        width=width,
        height=height,
        camera=camera,
        keypoints=keypoints,
        keypoint_offset=keypoint_offset,
        overlay=overlay,
        azimuth=azimuth,
        elevation=elevation,
        max_frames=max_frames,
    )
    out, _ = write_mp4(frames, path, fps if fps is not None else rollout.fps)
    return out
