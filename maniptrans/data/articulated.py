"""Articulated objects: a base and a part joined by one revolute or prismatic joint (ARCTIC-style, issue #16).

An :class:`ArticulatedObject` holds two :class:`~maniptrans.data.objects.RigidObject` parts, each with its own
convex decomposition (CoACD, cached) and mass, and the joint: its type, its axis and a point on it (the
*anchor*) in the base frame, and its limits. The part's meshes are in the part frame, whose origin is the anchor
and whose axes are the base's at joint value 0, so that its pose at joint value ``q`` is

    R_part = R_base Rot(axis, q),  p_part = p_base + R_base anchor            (revolute)
    R_part = R_base,               p_part = p_base + R_base (anchor + q axis)  (prismatic)

Sources: :func:`from_arctic_template` (ARCTIC's ``top.obj``/``bottom.obj``, mm, the top rotating about the
object's -z axis through its origin), :func:`from_urdf` (two links and one joint, the form most
articulated-object repositories publish) and :func:`from_meshes` (the generator's).
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from maniptrans.data.objects import RigidObject, load_mesh, make_mesh, object_mesh

#: ARCTIC rotates an object's top part about the object frame's -z axis through its origin
ARCTIC_AXIS = np.array([0.0, 0.0, -1.0])
MM = 0.001


@dataclass
class ArticulatedObject:
    """A base and a part on one joint (see the module docstring).

    Attributes:
        name: unique name in the scene (the base body; the part is ``<name>/part``).
        base: the base (base frame, m).
        part: the moving part (part frame: origin at ``anchor``, the base's axes at joint value 0).
        joint: ``"hinge"`` (revolute, rad) or ``"slide"`` (prismatic, m).
        axis: ``(3,)`` unit joint axis in the base frame.
        anchor: ``(3,)`` a point on the axis, base frame (m).
        range: ``(lower, upper)`` joint limits (rad or m).
    """

    name: str
    base: RigidObject
    part: RigidObject
    joint: str
    axis: np.ndarray
    anchor: np.ndarray
    range: tuple[float, float]

    def part_pose(self, base_pos, base_rot, q: float) -> tuple[np.ndarray, np.ndarray]:
        """The part frame's world pose ``(pos (3,), rot (3, 3))`` for a base pose and joint value (forward
        kinematics of the module docstring)."""
        base_pos, base_rot = np.asarray(base_pos, dtype=np.float64), np.asarray(base_rot, dtype=np.float64)
        if self.joint == "hinge":
            return base_pos + base_rot @ self.anchor, base_rot @ _axis_angle(self.axis, q)
        return base_pos + base_rot @ (self.anchor + q * self.axis), base_rot


def whole_mesh(obj) -> trimesh.Trimesh:
    """A rigid object's mesh, or an articulated one's base and part together at joint value 0 (base frame)."""
    if not isinstance(obj, ArticulatedObject):
        return obj.mesh
    part = obj.part.mesh.copy()
    part.apply_translation(obj.anchor)
    return trimesh.util.concatenate([obj.base.mesh, part])


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix ``(3, 3)`` of ``angle`` (rad) about the unit ``axis``."""
    x, y, z = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    c, s, C = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return np.array(
        [
            [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
        ]
    )


def from_meshes(
    name: str,
    base_mesh: trimesh.Trimesh,
    part_mesh: trimesh.Trimesh,
    joint: str,
    axis,
    anchor,
    range: tuple[float, float],
    masses: tuple[float | None, float | None] = (None, None),
    **objects_cfg,
) -> ArticulatedObject:
    """An articulated object from two meshes in the base frame at joint value 0 (the part is moved into its own
    frame here); ``objects_cfg``: :meth:`RigidObject.from_mesh`'s decomposition and density settings."""
    if joint not in ("hinge", "slide"):
        raise ValueError(f"articulated object '{name}': joint must be 'hinge' or 'slide', got {joint!r}")
    axis = np.asarray(axis, dtype=np.float64)
    if not np.isfinite(axis).all() or np.linalg.norm(axis) < 1e-9:
        raise ValueError(f"articulated object '{name}': joint axis {axis.tolist()} is not a direction")
    axis = axis / np.linalg.norm(axis)
    anchor = np.asarray(anchor, dtype=np.float64)
    lo, hi = float(range[0]), float(range[1])
    if not lo < hi:
        raise ValueError(f"articulated object '{name}': joint range {range} is empty")
    part_local = part_mesh.copy()
    part_local.apply_translation(-anchor)
    base = RigidObject.from_mesh(name, base_mesh, masses[0], **objects_cfg)
    part = RigidObject.from_mesh(f"{name}/part", part_local, masses[1], **objects_cfg)
    return ArticulatedObject(name, base, part, joint, axis, anchor, (lo, hi))


def from_arctic_template(
    folder: str | Path, name: str = "object", range: tuple[float, float] = (-math.pi, math.pi), **objects_cfg
) -> ArticulatedObject:
    """ARCTIC's ``meta/object_vtemplates/<object>/``: ``bottom.obj`` (base) and ``top.obj`` (part) in mm, the top
    hinged about the object's -z axis through its origin (the angle of ARCTIC's ``.object.npy`` column 0).

    Raises:
        FileNotFoundError: the folder lacks ``top.obj`` or ``bottom.obj`` (the message names them).
    """
    folder = Path(folder)
    missing = [f for f in ("top.obj", "bottom.obj") if not (folder / f).is_file()]
    if missing:
        raise FileNotFoundError(f"{folder}: ARCTIC template without {missing} (expected top.obj and bottom.obj, mm)")
    meshes = []
    for f in ("bottom.obj", "top.obj"):
        mesh = load_mesh(folder / f)
        mesh.vertices = np.asarray(mesh.vertices) * MM
        meshes.append(mesh)
    return from_meshes(name, meshes[0], meshes[1], "hinge", ARCTIC_AXIS, np.zeros(3), range, **objects_cfg)


def _origin(el) -> np.ndarray:
    """The 4x4 transform of a URDF ``<origin xyz rpy>`` (identity when absent)."""
    T = np.eye(4)
    if el is None:
        return T
    xyz = [float(v) for v in el.get("xyz", "0 0 0").split()]
    r, p, y = [float(v) for v in el.get("rpy", "0 0 0").split()]
    T[:3, :3] = _axis_angle([0, 0, 1], y) @ _axis_angle([0, 1, 0], p) @ _axis_angle([1, 0, 0], r)
    T[:3, 3] = xyz
    return T


def _link_mesh(link, folder: Path, where: str) -> trimesh.Trimesh:
    """A link's collision (else visual) geometry merged into one mesh in the link frame."""
    parts = []
    for kind in ("collision", "visual"):
        for el in link.findall(kind):
            g = el.find("geometry")
            if g is None or len(g) == 0:
                continue
            shape = g[0]
            if shape.tag == "mesh":
                mesh = load_mesh(folder / shape.get("filename").replace("package://", ""))
                scale = [float(v) for v in shape.get("scale", "1 1 1").split()]
                mesh.apply_scale(scale)
            elif shape.tag == "box":
                mesh = make_mesh("box", [float(v) for v in shape.get("size").split()])
            elif shape.tag == "cylinder":
                mesh = make_mesh("cylinder", [float(shape.get("radius")), float(shape.get("length"))])
            elif shape.tag == "sphere":
                mesh = make_mesh("sphere", [float(shape.get("radius"))])
            else:
                raise ValueError(f"{where}: link '{link.get('name')}' has an unsupported geometry <{shape.tag}>")
            mesh.apply_transform(_origin(el.find("origin")))
            parts.append(mesh)
        if parts:
            break
    if not parts:
        raise ValueError(f"{where}: link '{link.get('name')}' has no collision or visual geometry")
    return trimesh.util.concatenate(parts)


@dataclass
class UrdfParts:
    """A two-link URDF's geometry and joint, before decomposition: ``base_mesh`` and ``part_mesh`` (the part in
    the base frame at joint value 0), and the joint's ``kind``, ``axis``, ``anchor`` (base frame) and ``range``."""

    base_mesh: trimesh.Trimesh
    part_mesh: trimesh.Trimesh
    kind: str
    axis: np.ndarray
    anchor: np.ndarray
    range: tuple[float, float]


def read_urdf(path: str | Path) -> UrdfParts:
    """The geometry and joint of a URDF with two links and one revolute/prismatic/continuous joint (fixed joints
    are not followed).

    Raises:
        ValueError: any other structure, geometry or joint type (the message names the file and the element).
    """
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise ValueError(f"{path}: not a readable URDF ({e})") from None
    links = {lk.get("name"): lk for lk in root.findall("link")}
    joints = [j for j in root.findall("joint") if j.get("type") != "fixed"]
    if len(links) != 2 or len(joints) != 1:
        raise ValueError(
            f"{path}: expected two links and one movable joint, found links {list(links)} and "
            f"{len(joints)} movable joints"
        )
    j = joints[0]
    kind = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slide"}.get(j.get("type"))
    if kind is None:
        raise ValueError(f"{path}: joint '{j.get('name')}' has type {j.get('type')!r}; expected revolute or prismatic")
    parent, child = j.find("parent").get("link"), j.find("child").get("link")
    T = _origin(j.find("origin"))  # child frame in the parent (base) frame at joint value 0
    axis_el = j.find("axis")  # in the child frame; URDF's default is x
    axis = T[:3, :3] @ np.array([float(v) for v in (axis_el.get("xyz") if axis_el is not None else "1 0 0").split()])
    limit = j.find("limit")
    if j.get("type") == "continuous" or limit is None:
        rng = (-math.pi, math.pi) if kind == "hinge" else None
    else:
        rng = (float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0)))
    if rng is None:
        raise ValueError(f"{path}: prismatic joint '{j.get('name')}' needs <limit lower upper>")
    base_mesh = _link_mesh(links[parent], path.parent, str(path))
    part_mesh = _link_mesh(links[child], path.parent, str(path))
    part_mesh.apply_transform(T)  # into the base frame at joint value 0
    return UrdfParts(base_mesh, part_mesh, kind, axis, T[:3, 3], rng)


def from_urdf(path: str | Path, name: str = "object", **objects_cfg) -> ArticulatedObject:
    """An articulated object from a two-link URDF (:func:`read_urdf`); ``objects_cfg``: as :func:`from_meshes`."""
    u = read_urdf(path)
    return from_meshes(name, u.base_mesh, u.part_mesh, u.kind, u.axis, u.anchor, u.range, **objects_cfg)


# --------------------------------------------------------------------------------------------- in a sequence
JOINT_KEYS = ("type", "axis", "anchor", "range")


def joint_json(
    joint: str,
    axis,
    anchor,
    range: tuple[float, float],
    part_mass: float = float("nan"),
    part_pos=(0.0, 0.0, 0.0),
) -> str:
    """The ``ObjectTrajectory.joint`` string of an articulated object.

    Args:
        joint: ``"hinge"`` or ``"slide"``.
        axis: ``(3,)`` joint axis in the base frame.
        anchor: ``(3,)`` a point on the axis, base frame (m).
        range: joint limits (rad or m).
        part_mass: the part's mass (kg); NaN: from the density.
        part_pos: ``(3,)`` where the part mesh file's origin sits in the base frame at joint value 0 (m): 0 for a
            mesh exported in the base frame (ARCTIC's ``top.obj``), the part's centre for a primitive.
    """
    return json.dumps(
        {
            "type": joint,
            "axis": [float(v) for v in axis],
            "anchor": [float(v) for v in anchor],
            "range": [float(range[0]), float(range[1])],
            "part_mass": None if not math.isfinite(part_mass) else float(part_mass),
            "part_pos": [float(v) for v in part_pos],
        }
    )


def parse_joint(text: str, where: str = "object") -> dict:
    """The fields of a :func:`joint_json` string, checked.

    Raises:
        ValueError: not JSON, or a key missing or malformed (the message names ``where`` and the key).
    """
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{where}: key 'joint' is not JSON ({e}); expected {{type, axis, anchor, range}}") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{where}: key 'joint' must be a JSON object, got {text!r}")
    missing = [k for k in JOINT_KEYS if k not in spec]
    if missing:
        raise ValueError(f"{where}: key 'joint' lacks {missing} (expected {list(JOINT_KEYS)})")
    for key, n in (("axis", 3), ("anchor", 3), ("range", 2), ("part_pos", 3)):
        value = spec.get(key, [0.0, 0.0, 0.0])
        if not isinstance(value, list) or len(value) != n:
            raise ValueError(f"{where}: key 'joint.{key}' must be a list of {n} numbers, got {value!r}")
    if spec["type"] not in ("hinge", "slide"):
        raise ValueError(f"{where}: key 'joint.type' is {spec['type']!r}, expected 'hinge' or 'slide'")
    mass = spec.get("part_mass")
    spec["part_mass"] = float("nan") if mass is None else float(mass)
    spec.setdefault("part_pos", [0.0, 0.0, 0.0])
    return spec


def part_mesh_in_base(traj) -> trimesh.Trimesh:
    """An articulated :class:`~maniptrans.data.schema.ObjectTrajectory`'s part mesh in the base frame at joint
    value 0 (m)."""
    spec = parse_joint(traj.joint, f"object '{traj.name}'")
    mesh = object_mesh(traj.part_mesh_path).copy()
    mesh.apply_translation(spec["part_pos"])
    return mesh


def articulated_object_of(traj, **objects_cfg) -> ArticulatedObject:
    """The :class:`ArticulatedObject` of an articulated ``ObjectTrajectory`` (its base mesh and mass, its part mesh
    and :func:`joint_json` joint); ``objects_cfg``: :meth:`RigidObject.from_mesh`'s settings."""
    spec = parse_joint(traj.joint, f"object '{traj.name}'")
    return from_meshes(
        traj.name,
        object_mesh(traj.mesh_path),
        part_mesh_in_base(traj),
        spec["type"],
        spec["axis"],
        spec["anchor"],
        tuple(spec["range"]),
        (traj.mass, spec["part_mass"]),
        **objects_cfg,
    )


def part_poses(traj) -> tuple[np.ndarray, np.ndarray]:
    """World poses ``(pos (T, 3), rot (T, 3, 3))`` of an articulated trajectory's part frame (see the module
    docstring) at each frame's base pose and joint value."""
    import torch

    from maniptrans.geometry import quat_to_matrix, rotvec_to_quat

    spec = parse_joint(traj.joint, f"object '{traj.name}'")
    base_pos = traj.pos.double().numpy()
    base_rot = quat_to_matrix(traj.quat.double()).numpy()
    q = traj.articulation.double().numpy() if traj.articulation is not None else np.zeros(len(base_pos))
    axis, anchor = np.asarray(spec["axis"], dtype=np.float64), np.asarray(spec["anchor"], dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    pos = base_pos + np.einsum("tij,j->ti", base_rot, anchor)
    if spec["type"] == "hinge":
        hinge = quat_to_matrix(rotvec_to_quat(torch.as_tensor(q[:, None] * axis))).numpy()  # (T, 3, 3)
        rot = np.einsum("tij,tjk->tik", base_rot, hinge)
    else:
        pos = pos + np.einsum("tij,tj->ti", base_rot, q[:, None] * axis)
        rot = base_rot
    return pos, rot
