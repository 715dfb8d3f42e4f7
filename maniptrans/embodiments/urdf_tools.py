"""URDF utilities: parse kinematics, fit primitive collision shapes, write and mirror URDFs.

These tools turn a vendor URDF (with visual meshes) into the project's own fast model: the same link and
joint names, origins, axes and limits, with one capsule or box per link fitted to the link's geometry, and
masses/inertias computed from those primitives. They also mirror a hand (right -> left) as a true reflection.

URDF has no capsule element; MuJoCo's URDF parser accepts ``<capsule radius length>`` and we use it. For
parsing with yourdfpy, capsules are read as cylinders of the same size (only the kinematics matter there).
"""

from __future__ import annotations

import io
import re
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
import yourdfpy
from scipy.spatial.transform import Rotation

from maniptrans.atomic import temp_path

#: Reflection across the plane whose normal is the given axis.
MIRROR_AXES = {"x": 0, "y": 1, "z": 2}


def load_urdf(path: str | Path, load_meshes: bool = False) -> yourdfpy.URDF:
    """Parse a URDF with yourdfpy, accepting MuJoCo's ``<capsule>`` extension.

    Args:
        path: URDF file.
        load_meshes: Whether to load visual/collision meshes (slow; only needed for fitting shapes).

    Returns:
        The parsed URDF (capsules appear as cylinders of equal radius and length).

    """
    path = Path(path)
    text = path.read_text()
    text = re.sub(r"<capsule\b", "<cylinder", text)
    return yourdfpy.URDF.load(
        io.BytesIO(text.encode()),
        filename_handler=lambda fname: _resolve_mesh(path.parent, fname),
        load_meshes=load_meshes,
        build_scene_graph=load_meshes,
        load_collision_meshes=False,
    )


def _resolve_mesh(base: Path, fname: str) -> str:
    fname = fname.replace("package://", "")
    candidates = [base / fname, base / Path(fname).name, base / "meshes" / Path(fname).name]
    candidates += list(base.glob(f"**/{Path(fname).name}"))
    for c in candidates:
        if c.exists():
            return str(c)
    return str(base / fname)


def origin_matrix(xyz, rpy) -> np.ndarray:
    """Homogeneous transform ``(4, 4)`` from a URDF origin (xyz in m, rpy in rad, fixed-axis XYZ)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    return T


def matrix_to_origin(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`origin_matrix`: ``(xyz, rpy)``."""
    with warnings.catch_warnings():  # at gimbal lock scipy still returns a valid (non-unique) rpy
        warnings.simplefilter("ignore", UserWarning)
        rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return T[:3, 3].copy(), rpy


@dataclass
class Primitive:
    """A collision primitive in a link frame.

    Attributes:
        kind: ``"capsule"``, ``"box"`` or ``"sphere"``.
        size: capsule ``(radius, length)`` (length of the cylinder part, along local z), box full sizes
            ``(x, y, z)``, sphere ``(radius,)``; metres.
        pose: ``(4, 4)`` transform from the primitive frame to the link frame.

    """

    kind: str
    size: tuple[float, ...]
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))

    def volume(self) -> float:
        """Volume in m^3."""
        if self.kind == "capsule":
            r, h = self.size
            return np.pi * r**2 * h + 4.0 / 3.0 * np.pi * r**3
        if self.kind == "box":
            return float(np.prod(self.size))
        return 4.0 / 3.0 * np.pi * self.size[0] ** 3

    def inertia(self, mass: float) -> np.ndarray:
        """Diagonal inertia ``(3,)`` in kg m^2 about the primitive centre, in the primitive frame."""
        if self.kind == "box":
            x, y, z = self.size
            return mass / 12.0 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])
        if self.kind == "sphere":
            return np.full(3, 0.4 * mass * self.size[0] ** 2)
        r, h = self.size
        v_cyl, v_hemi = np.pi * r * r * h, 2.0 / 3.0 * np.pi * r**3
        m_cyl = mass * v_cyl / (v_cyl + 2 * v_hemi)
        m_hemi = (mass - m_cyl) / 2.0
        izz = m_cyl * r * r / 2.0 + 2 * m_hemi * 2.0 / 5.0 * r * r
        ixx = m_cyl * (h * h / 12.0 + r * r / 4.0) + 2 * m_hemi * (2.0 / 5.0 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0)
        return np.array([ixx, ixx, izz])


def fit_primitive(
    points: np.ndarray, elongation: float = 1.6, roundness: float = 1.4, radius_quantile: float = 0.9
) -> Primitive:
    """Fit a capsule (elongated, round clouds) or an oriented box (flat/compact clouds) to a point cloud.

    Args:
        points: ``(N, 3)`` surface points in the link frame, metres.
        elongation: ratio of the largest to the second principal extent above which a capsule is used.
        roundness: largest ratio of the two cross-section extents for which a capsule is used.
        radius_quantile: quantile of the radial distances from the capsule axis used as its radius
            (below 1 so that thin flanges do not inflate the whole link).

    Returns:
        The fitted primitive.

    """
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    axes = vt.T
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    local = (points - centre) @ axes
    lo, hi = local.min(axis=0), local.max(axis=0)
    extent = hi - lo
    mid = (lo + hi) / 2.0
    if extent[0] > elongation * extent[1] and extent[1] < roundness * extent[2]:
        # capsule along the first principal axis; MuJoCo capsules run along local z
        radial = np.linalg.norm(local[:, 1:] - mid[1:], axis=1)
        radius = float(max(np.quantile(radial, radius_quantile), 1e-3))
        length = float(max(extent[0] - 2 * radius, 1e-4))
        rot = np.stack([axes[:, 1], axes[:, 2], axes[:, 0]], axis=1)
        pose = np.eye(4)
        pose[:3, :3] = rot
        pose[:3, 3] = centre + axes @ mid
        return Primitive("capsule", (radius, length), pose)
    # minimum-volume oriented box of the convex hull
    to_box, box_extent = trimesh.bounds.oriented_bounds(points)
    return Primitive("box", tuple(float(max(e, 2e-3)) for e in box_extent), np.linalg.inv(to_box))


def link_points(urdf: yourdfpy.URDF, link_name: str, n: int = 3000, seed: int = 0) -> np.ndarray | None:
    """Sample surface points ``(N, 3)`` of a link's geometry, link frame (meshes first, then primitives)."""
    link = urdf.link_map[link_name]
    # meshes describe the link; primitive visuals are often markers (e.g. axis indicators)
    mesh_visuals = [g for g in link.visuals if g.geometry.mesh is not None]
    mesh_collisions = [g for g in link.collisions if g.geometry.mesh is not None]
    geoms = mesh_visuals or mesh_collisions or link.collisions or link.visuals
    rng = np.random.default_rng(seed)
    clouds = []
    for g in geoms:
        mesh = _geometry_mesh(urdf, g)
        if mesh is None or len(mesh.faces) == 0:
            continue
        T = np.eye(4) if g.origin is None else g.origin
        pts, _ = trimesh.sample.sample_surface(mesh, n, seed=int(rng.integers(1 << 31)))
        clouds.append(trimesh.transform_points(np.concatenate([pts, mesh.vertices]), T))
    return np.concatenate(clouds) if clouds else None


def _geometry_mesh(urdf: yourdfpy.URDF, g) -> trimesh.Trimesh | None:
    geo = g.geometry
    if geo.mesh is not None:
        fname = urdf._filename_handler(geo.mesh.filename)
        mesh = trimesh.load(fname, force="mesh")
        if geo.mesh.scale is not None:
            mesh.apply_scale(geo.mesh.scale)
        return mesh
    if geo.box is not None:
        return trimesh.creation.box(extents=geo.box.size)
    if geo.cylinder is not None:
        return trimesh.creation.cylinder(radius=geo.cylinder.radius, height=geo.cylinder.length)
    if geo.sphere is not None:
        return trimesh.creation.icosphere(radius=geo.sphere.radius)
    return None


@dataclass
class LinkModel:
    """A link of the project's URDF: primitives and inertial properties."""

    name: str
    primitives: list[Primitive] = field(default_factory=list)
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


@dataclass
class JointModel:
    """A joint of the project's URDF (same fields as URDF)."""

    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 10.0
    velocity: float = 10.0


@dataclass
class RobotModel:
    """A kinematic tree with primitive geometry, written to URDF by :func:`write_urdf`."""

    name: str
    links: list[LinkModel]
    joints: list[JointModel]


def inertial_from_primitives(link: LinkModel, mass: float | None, density: float) -> None:
    """Fill ``link.mass``, ``link.com`` and ``link.inertia`` from its primitives (uniform density).

    Args:
        link: link to update in place.
        mass: total mass in kg; ``None`` uses ``density`` times the primitives' volume.
        density: kg/m^3, used for the split between primitives (and the total when ``mass`` is None).

    """
    vols = np.array([p.volume() for p in link.primitives])
    total = float(mass) if mass is not None else float(vols.sum() * density)
    masses = total * vols / vols.sum()
    com = sum(m * p.pose[:3, 3] for m, p in zip(masses, link.primitives, strict=True)) / total
    inertia = np.zeros((3, 3))
    for m, p in zip(masses, link.primitives, strict=True):
        R = p.pose[:3, :3]
        d = p.pose[:3, 3] - com
        inertia += R @ np.diag(p.inertia(m)) @ R.T + m * (d @ d * np.eye(3) - np.outer(d, d))
    link.mass, link.com, link.inertia = total, com, inertia


def primitive_model_from_urdf(
    src: str | Path,
    name: str | None = None,
    density: float = 1000.0,
    keep_vendor_mass: bool = True,
    drop_links: tuple[str, ...] = (),
) -> RobotModel:
    """Build the project's primitive model of a vendor URDF: same kinematics, fitted capsules/boxes.

    Args:
        src: vendor URDF with meshes.
        name: robot name for the output (default: the vendor's).
        density: kg/m^3 for links whose vendor mass is missing or zero.
        keep_vendor_mass: use the vendor's link masses (inertia is recomputed from our primitives).
        drop_links: links whose geometry is ignored (e.g. virtual frames).

    Returns:
        The model; write it with :func:`write_urdf`.

    """
    urdf = load_urdf(src, load_meshes=True)
    links = []
    for lk in urdf.robot.links:
        model = LinkModel(lk.name)
        # links without collision geometry (e.g. fingertip frames with marker visuals) stay geometry-free
        pts = None if lk.name in drop_links or not lk.collisions else link_points(urdf, lk.name)
        if pts is not None:
            model.primitives.append(fit_primitive(pts))
            vendor_mass = lk.inertial.mass if (lk.inertial is not None and keep_vendor_mass) else None
            inertial_from_primitives(model, vendor_mass if vendor_mass and vendor_mass > 1e-6 else None, density)
        links.append(model)
    joints = []
    for j in urdf.robot.joints:
        lim = j.limit
        joints.append(
            JointModel(
                name=j.name,
                kind=j.type,
                parent=j.parent,
                child=j.child,
                origin=np.eye(4) if j.origin is None else np.array(j.origin, dtype=float),
                axis=np.array(j.axis if j.axis is not None else [1.0, 0.0, 0.0], dtype=float),
                lower=float(lim.lower) if lim is not None and lim.lower is not None else 0.0,
                upper=float(lim.upper) if lim is not None and lim.upper is not None else 0.0,
                effort=float(lim.effort) if lim is not None and lim.effort else 10.0,
                velocity=float(lim.velocity) if lim is not None and lim.velocity else 10.0,
            )
        )
    return RobotModel(name or urdf.robot.name, links, joints)


def mirror_model(model: RobotModel, axis: str = "y", rename: dict[str, str] | None = None) -> RobotModel:
    """Reflect a robot across the plane through the root origin normal to ``axis``.

    A reflection ``M`` maps each frame rotation ``R`` to ``M R M`` (a proper rotation), positions ``p`` to
    ``M p`` and a revolute axis ``a`` to ``-M a`` (an axis is a pseudo-vector), so the same joint angle gives
    the mirrored pose and joint limits stay as they are.

    Args:
        model: the model to mirror (not modified).
        axis: normal of the mirror plane, in the root frame.
        rename: optional substring replacements applied to link and joint names (e.g. ``{"R_": "L_"}``).

    Returns:
        The mirrored model.

    """
    M = np.eye(4)
    M[MIRROR_AXES[axis], MIRROR_AXES[axis]] = -1.0
    m3 = M[:3, :3]

    def nm(s: str) -> str:
        for a, b in (rename or {}).items():
            s = s.replace(a, b)
        return s

    links = []
    for lk in model.links:
        # symmetric shapes: the reflected pose M P M is a proper rigid transform of the same shape
        prims = [Primitive(p.kind, p.size, M @ p.pose @ M) for p in lk.primitives]
        links.append(LinkModel(nm(lk.name), prims, lk.mass, m3 @ lk.com, m3 @ lk.inertia @ m3))
    joints = []
    for j in model.joints:
        axis_vec = -(m3 @ j.axis) if j.kind in ("revolute", "continuous") else m3 @ j.axis
        joints.append(
            JointModel(
                nm(j.name),
                j.kind,
                nm(j.parent),
                nm(j.child),
                M @ j.origin @ M,
                axis_vec,
                j.lower,
                j.upper,
                j.effort,
                j.velocity,
            )
        )
    return RobotModel(nm(model.name), links, joints)


def _fmt(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.atleast_1d(v))


def write_urdf(model: RobotModel, path: str | Path, header: str = "", fusestatic: bool = False) -> None:
    """Write a :class:`RobotModel` as URDF (atomic: temporary file, then rename).

    Args:
        model: the robot.
        path: output file.
        header: a comment placed at the top (provenance).
        fusestatic: MuJoCo compiler flag written into the ``<mujoco>`` extension; False keeps fixed
            frames such as fingertip links as bodies.

    """
    robot = ET.Element("robot", name=model.name)
    mj = ET.SubElement(robot, "mujoco")
    ET.SubElement(mj, "compiler", fusestatic=str(fusestatic).lower(), discardvisual="true")
    for lk in model.links:
        el = ET.SubElement(robot, "link", name=lk.name)
        if lk.mass > 0:
            ine = ET.SubElement(el, "inertial")
            ET.SubElement(ine, "origin", xyz=_fmt(lk.com), rpy="0 0 0")
            ET.SubElement(ine, "mass", value=f"{lk.mass:.9g}")
            I = lk.inertia
            ET.SubElement(
                ine,
                "inertia",
                ixx=f"{I[0, 0]:.9g}",
                ixy=f"{I[0, 1]:.9g}",
                ixz=f"{I[0, 2]:.9g}",
                iyy=f"{I[1, 1]:.9g}",
                iyz=f"{I[1, 2]:.9g}",
                izz=f"{I[2, 2]:.9g}",
            )
        for p in lk.primitives:
            xyz, rpy = matrix_to_origin(p.pose)
            for tag in ("visual", "collision"):
                g = ET.SubElement(el, tag)
                ET.SubElement(g, "origin", xyz=_fmt(xyz), rpy=_fmt(rpy))
                geo = ET.SubElement(g, "geometry")
                if p.kind == "capsule":
                    ET.SubElement(geo, "capsule", radius=f"{p.size[0]:.6g}", length=f"{p.size[1]:.6g}")
                elif p.kind == "box":
                    ET.SubElement(geo, "box", size=_fmt(p.size))
                else:
                    ET.SubElement(geo, "sphere", radius=f"{p.size[0]:.6g}")
    for j in model.joints:
        el = ET.SubElement(robot, "joint", name=j.name, type=j.kind)
        ET.SubElement(el, "parent", link=j.parent)
        ET.SubElement(el, "child", link=j.child)
        xyz, rpy = matrix_to_origin(j.origin)
        ET.SubElement(
            el,
            "origin",
            xyz=_fmt(np.where(np.abs(xyz) < 1e-12, 0.0, xyz)),
            rpy=_fmt(np.where(np.abs(rpy) < 1e-12, 0.0, rpy)),
        )
        if j.kind != "fixed":
            ET.SubElement(el, "axis", xyz=_fmt(j.axis))
            ET.SubElement(
                el,
                "limit",
                lower=f"{j.lower:.9g}",
                upper=f"{j.upper:.9g}",
                effort=f"{j.effort:.6g}",
                velocity=f"{j.velocity:.6g}",
            )
    ET.indent(robot)
    text = ET.tostring(robot, encoding="unicode")
    if header:
        text = f"<!-- {header} -->\n" + text
    path = Path(path)
    tmp = temp_path(path)
    tmp.write_text('<?xml version="1.0"?>\n' + text + "\n")
    tmp.replace(path)


def _mirror_origin(el: ET.Element, M: np.ndarray) -> None:
    xyz = [float(v) for v in el.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in el.get("rpy", "0 0 0").split()]
    xyz2, rpy2 = matrix_to_origin(M @ origin_matrix(xyz, rpy) @ M)
    el.set("xyz", _fmt(xyz2))
    el.set("rpy", _fmt(rpy2))


def mirror_urdf_file(src: str | Path, dst: str | Path, axis: str = "y", rename: dict[str, str] | None = None) -> Path:
    """Write the mirror image of a URDF: reflected across the plane through its root normal to ``axis``.

    Unlike :func:`mirror_model` this works on the file itself, so nothing is refitted or dropped: every origin
    (joints, inertials, visuals, collisions) becomes ``M T M``, joint axes ``-M a`` (pseudo-vectors, so equal
    angles give mirrored poses and the limits stay), inertia tensors ``M I M``; primitive shapes (box, cylinder,
    sphere, capsule) are symmetric and stay; mesh files are reflected into new files (faces reversed so normals
    point out) next to ``dst``. Masses, limits, dynamics and names are kept, except for ``rename``'s substring
    replacements (applied to the robot, link and joint names) and a robot name with ``right`` in it, which
    becomes ``left``.

    Args:
        src: the URDF to mirror (meshes resolved relative to it).
        dst: where to write the mirrored URDF.
        axis: normal of the mirror plane in the root link's frame: the hand's lateral (thumb-to-pinky) axis
            for a left hand from a right one.
        rename: substring replacements for names, e.g. ``{"R_": "L_"}``.

    Returns:
        ``dst``.
    """
    if axis not in MIRROR_AXES:
        raise ValueError(f"mirror axis must be x, y or z, got {axis!r}")
    src, dst = Path(src), Path(dst)
    M = np.eye(4)
    M[MIRROR_AXES[axis], MIRROR_AXES[axis]] = -1.0
    tree = ET.parse(src)
    robot = tree.getroot()

    def nm(s: str) -> str:
        for a, b in (rename or {}).items():
            s = s.replace(a, b)
        return s

    name = nm(robot.get("name", "robot"))
    robot.set("name", name.replace("right", "left").replace("Right", "Left") if "ight" in name else name + "_left")
    dst.parent.mkdir(parents=True, exist_ok=True)
    for link in robot.iter("link"):
        link.set("name", nm(link.get("name")))
        for part in (*link.findall("inertial"), *link.findall("visual"), *link.findall("collision")):
            origin = part.find("origin")
            if origin is not None:
                _mirror_origin(origin, M)
        inertia = link.find("inertial/inertia")
        if inertia is not None:
            g = {k: float(inertia.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            I = np.array(
                [[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]], [g["ixz"], g["iyz"], g["izz"]]]
            )
            I = M[:3, :3] @ I @ M[:3, :3]
            for k, (i, j) in {
                "ixx": (0, 0),
                "ixy": (0, 1),
                "ixz": (0, 2),
                "iyy": (1, 1),
                "iyz": (1, 2),
                "izz": (2, 2),
            }.items():
                inertia.set(k, _fmt([I[i, j]]))
        for mesh in link.iter("mesh"):
            path = Path(_resolve_mesh(src.parent, mesh.get("filename")))
            out = (
                dst.parent / f"{path.stem}_mirrored_{axis}{path.suffix if path.suffix in ('.obj', '.stl') else '.obj'}"
            )
            m = trimesh.load(path, force="mesh", process=False)
            m.vertices = np.asarray(m.vertices) @ M[:3, :3]
            m.faces = np.asarray(m.faces)[:, ::-1]
            tmp = temp_path(out, keep_suffix=True)
            m.export(tmp)
            tmp.replace(out)
            mesh.set("filename", out.name)
    for joint in robot.iter("joint"):
        joint.set("name", nm(joint.get("name")))
        for tag in ("parent", "child"):
            el = joint.find(tag)
            if el is not None:
                el.set("link", nm(el.get("link")))
        origin = joint.find("origin")
        if origin is not None:
            _mirror_origin(origin, M)
        ax = joint.find("axis")
        if ax is not None:
            a = np.array([float(v) for v in ax.get("xyz", "1 0 0").split()])
            ax.set("xyz", _fmt(-M[:3, :3] @ a))
        mimic = joint.find("mimic")
        if mimic is not None:
            mimic.set("joint", nm(mimic.get("joint")))
    tmp = temp_path(dst)
    tree.write(tmp, xml_declaration=True, encoding="unicode")
    tmp.replace(dst)
    return dst
