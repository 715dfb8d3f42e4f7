"""Object assets: primitive and file meshes, convex decomposition (CoACD, cached), mass from density."""

from __future__ import annotations

import hashlib
import logging
import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

log = logging.getLogger(__name__)

DENSITY = 200.0  # kg/m^3 (REFERENCE.md section 3)
MAX_MASS = 0.5  # kg


def cache_dir() -> Path:
    """Where derived assets are cached (``$MANIPTRANS_CACHE`` or ``~/.cache/maniptrans``)."""
    return Path(os.environ.get("MANIPTRANS_CACHE", Path.home() / ".cache" / "maniptrans"))


def make_mesh(kind: str, size) -> trimesh.Trimesh:
    """A primitive mesh centred at the origin.

    Args:
        kind: ``box`` (size = full extents xyz), ``cylinder`` (radius, height along z) or ``sphere`` (radius).
        size: dimensions in metres.

    """
    size = [float(s) for s in size]
    if kind == "box":
        return trimesh.creation.box(extents=size[:3])
    if kind == "cylinder":
        return trimesh.creation.cylinder(radius=size[0], height=size[1], sections=32)
    if kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=3, radius=size[0])
    raise ValueError(f"unknown primitive {kind!r}; expected box, cylinder or sphere")


PRIMITIVE_PREFIX = "primitive:"


def primitive_uri(kind: str, size) -> str:
    """A mesh reference for a primitive, e.g. ``primitive:box:0.06,0.06,0.1`` (see :func:`object_mesh`)."""
    return f"{PRIMITIVE_PREFIX}{kind}:" + ",".join(f"{float(s):.6g}" for s in size)


def object_mesh(mesh_path: str | Path) -> trimesh.Trimesh:
    """The mesh an :class:`~maniptrans.data.schema.ObjectTrajectory` refers to: a file, or a primitive URI.

    Raises:
        ValueError: a malformed primitive URI or a file that is not a mesh (the message names it).
    """
    ref = str(mesh_path)
    if ref.startswith(PRIMITIVE_PREFIX):
        try:
            kind, sizes = ref[len(PRIMITIVE_PREFIX) :].split(":")
            return make_mesh(kind, [float(v) for v in sizes.split(",")])
        except ValueError as e:
            raise ValueError(
                f"bad primitive mesh reference {ref!r}: {e}; expected e.g. 'primitive:box:0.06,0.06,0.1'"
            ) from None
    return load_mesh(ref)


def load_mesh(path: str | Path) -> trimesh.Trimesh:
    """Load a triangle mesh file (any format trimesh reads).

    Raises:
        ValueError: the file holds no triangles; the message names the file.

    """
    path = Path(path)
    try:
        mesh = trimesh.load(path, force="mesh")
    except Exception as e:
        raise ValueError(f"{path}: cannot be read as a mesh: {e}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"{path}: is not a triangle mesh (no faces)")
    return mesh


def convex_parts(mesh: trimesh.Trimesh, max_hulls: int = 32, threshold: float = 0.07) -> list[trimesh.Trimesh]:
    """Convex decomposition for collision: the mesh itself when convex, else CoACD (cached by mesh hash).

    A CoACD failure falls back to the single convex hull, with a warning.

    Args:
        mesh: the object mesh (object frame, metres).
        max_hulls: CoACD ``max_convex_hull``.
        threshold: CoACD concavity threshold.

    Returns:
        Convex meshes in the object frame.

    """
    if mesh.is_convex:
        return [mesh]
    key = hashlib.sha1(mesh.vertices.tobytes() + mesh.faces.tobytes() + f"{max_hulls}-{threshold}".encode()).hexdigest()
    cached = cache_dir() / "coacd" / f"{key}.npz"
    if cached.exists():
        data = np.load(cached)
        return [trimesh.Trimesh(data[f"v{i}"], data[f"f{i}"]) for i in range(int(data["n"]))]
    try:
        import coacd

        parts = coacd.run_coacd(coacd.Mesh(mesh.vertices, mesh.faces), threshold=threshold, max_convex_hull=max_hulls)
        hulls = [trimesh.Trimesh(v, f) for v, f in parts]
    except Exception as e:  # CoACD can fail on degenerate input
        warnings.warn(f"CoACD failed ({e}); using the single convex hull", stacklevel=2)
        hulls = [mesh.convex_hull]
    cached.parent.mkdir(parents=True, exist_ok=True)
    tmp = cached.with_suffix(".tmp.npz")
    np.savez(
        tmp,
        n=len(hulls),
        **{f"v{i}": h.vertices for i, h in enumerate(hulls)},
        **{f"f{i}": h.faces for i, h in enumerate(hulls)},
    )
    tmp.replace(cached)
    return hulls


@dataclass
class RigidObject:
    """A rigid object ready for the scene.

    Attributes:
        name: unique name in the scene.
        mesh: the visual/reference mesh (object frame, m).
        hulls: convex collision parts (object frame, m).
        mass: kg.

    """

    name: str
    mesh: trimesh.Trimesh
    hulls: list[trimesh.Trimesh]
    mass: float

    @classmethod
    def from_mesh(
        cls,
        name: str,
        mesh: trimesh.Trimesh,
        mass: float | None = None,
        max_hulls: int = 32,
        threshold: float = 0.07,
    ) -> RigidObject:
        """Decompose ``mesh`` and give it ``mass`` (default: density 200 kg/m^3, at most 0.5 kg)."""
        if mass is None:
            volume = abs(mesh.volume) if mesh.is_volume else abs(mesh.convex_hull.volume)
            mass = min(DENSITY * volume, MAX_MASS)
        return cls(name, mesh, convex_parts(mesh, max_hulls, threshold), float(mass))
