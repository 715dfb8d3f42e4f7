"""Object assets: primitive and file meshes, convex decomposition (CoACD, cached), mass from density."""

from __future__ import annotations

import hashlib
import logging
import os
import warnings
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import trimesh

from maniptrans.atomic import temp_path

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
    if not ref.strip() or ref == ".":
        raise ValueError("an object has an empty mesh path; expected a mesh file or e.g. 'primitive:box:0.06,0.06,0.1'")
    if ref.startswith(PRIMITIVE_PREFIX):
        try:
            kind, sizes = ref[len(PRIMITIVE_PREFIX) :].split(":")
            return make_mesh(kind, [float(v) for v in sizes.split(",")])
        except ValueError as e:
            raise ValueError(
                f"bad primitive mesh reference {ref!r}: {e}; expected e.g. 'primitive:box:0.06,0.06,0.1'"
            ) from None
    return load_mesh(ref)


def load_mesh(path: str | Path, repair: bool = True) -> trimesh.Trimesh:
    """Load a triangle mesh file (any format trimesh reads), repaired by :func:`repair_mesh` unless ``repair`` is off.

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
    return repair_mesh(mesh, str(path)) if repair else mesh


def convex_parts(
    mesh: trimesh.Trimesh, max_hulls: int = 32, threshold: float = 0.07, max_hull_vertices: int = 64
) -> list[trimesh.Trimesh]:
    """Convex decomposition for collision: the mesh itself when convex, else CoACD (cached by mesh hash).

    A CoACD failure falls back to the single convex hull, with a warning.

    Args:
        mesh: the object mesh (object frame, metres).
        max_hulls: CoACD ``max_convex_hull``.
        threshold: CoACD concavity threshold.
        max_hull_vertices: cap on each hull's vertices (fast collision; MuJoCo ``maxhullvert`` caps again).

    Returns:
        Convex meshes in the object frame.

    """
    if mesh.is_convex:
        return [mesh]
    key = hashlib.sha1(mesh.vertices.tobytes() + mesh.faces.tobytes() + f"{max_hulls}-{threshold}".encode()).hexdigest()
    cached = cache_dir() / "coacd" / f"{key}.npz"
    if cached.exists():
        try:
            with np.load(cached) as data:
                return [trimesh.Trimesh(data[f"v{i}"], data[f"f{i}"]) for i in range(int(data["n"]))]
        except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as e:
            msg = f"{cached}: damaged convex-decomposition cache entry ({type(e).__name__}); recomputing"
            warnings.warn(msg, stacklevel=2)
    try:
        import coacd

        coacd.set_log_level("error")  # it logs ~20 info lines per mesh otherwise

        parts = coacd.run_coacd(
            coacd.Mesh(mesh.vertices, mesh.faces),
            threshold=threshold,
            max_convex_hull=max_hulls,
            decimate=True,  # caps each hull at max_ch_vertex vertices
            max_ch_vertex=max_hull_vertices,
            seed=0,
        )
        hulls = [trimesh.Trimesh(v, f) for v, f in parts]
    except Exception as e:  # CoACD can fail on degenerate input
        warnings.warn(f"CoACD failed ({e}); using the single convex hull", stacklevel=2)
        hulls = [mesh.convex_hull]
    cached.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(cached, keep_suffix=True)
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
        max_hull_vertices: int = 64,
        density: float = DENSITY,
        max_mass: float = MAX_MASS,
    ) -> RigidObject:
        """Decompose ``mesh`` and give it ``mass`` (default: ``density`` kg/m^3, at most ``max_mass`` kg)."""
        if mass is None or not np.isfinite(mass):
            volume = abs(mesh.volume) if mesh.is_volume else abs(mesh.convex_hull.volume)
            mass = min(density * volume, max_mass)
        return cls(name, mesh, convex_parts(mesh, max_hulls, threshold, max_hull_vertices), float(mass))


def asset_settings(objects_cfg) -> dict:
    """The decomposition and mass settings of an ``ObjectsConfig`` (a node or the dataclass) as the keyword
    arguments of :meth:`RigidObject.from_mesh` (and of the articulated builders, which pass them on)."""
    keys = ("max_hulls", "threshold", "max_hull_vertices", "density", "max_mass")
    return {k: getattr(objects_cfg, k) for k in keys}


def repair_mesh(mesh: trimesh.Trimesh, source: str = "mesh") -> trimesh.Trimesh:
    """Clean a mesh and make it watertight where possible.

    Merges vertices, drops degenerate and duplicate faces, fixes winding and normals, fills holes; warns when
    it stays open (its convex hull is then used for volume and inside tests).
    """
    mesh = mesh.copy()
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    trimesh.repair.fix_winding(mesh)
    trimesh.repair.fix_inversion(mesh)
    if not mesh.is_watertight:
        trimesh.repair.fill_holes(mesh)
    if not mesh.is_watertight:
        warnings.warn(
            f"{source}: not watertight after repair; volume and inside tests use its convex hull", stacklevel=2
        )
    return mesh


def surface_samples(mesh: trimesh.Trimesh, n: int = 1000, seed: int = 0) -> np.ndarray:
    """``(n, 3)`` points spread evenly over the surface (deterministic for a seed)."""
    quiet = logging.getLogger("trimesh")
    level = quiet.level
    quiet.setLevel(logging.ERROR)  # "only got 626/1000 samples": expected, topped up below
    try:
        pts, _ = trimesh.sample.sample_surface_even(mesh, n, seed=seed)
    finally:
        quiet.setLevel(level)
    if len(pts) < n:  # even sampling may return fewer points; top up uniformly
        extra, _ = trimesh.sample.sample_surface(mesh, n - len(pts), seed=seed + 1)
        pts = np.concatenate([pts, extra])
    return np.asarray(pts[:n])


def signed_distance(mesh: trimesh.Trimesh, points: np.ndarray) -> np.ndarray:
    """Signed distances ``(N,)`` (m) from ``points`` ``(N, 3)`` (mesh frame) to the surface; positive outside."""
    body = mesh if mesh.is_watertight else mesh.convex_hull
    return -trimesh.proximity.signed_distance(body, np.asarray(points, dtype=np.float64))


class BPSEncoder:
    """Basis point set of an object (REFERENCE.md section 4).

    ``n_points`` basis points are drawn once, uniformly in a ball of ``radius`` around the object origin; an
    object is encoded by the distance from each basis point to the nearest of ``n_surface`` surface samples,
    in the object frame.

    Args:
        n_points: basis points (128).
        radius: ball radius (m, 0.2).
        n_surface: surface samples per object (~1000).
        seed: the basis is a fixed function of the seed.
    """

    def __init__(self, n_points: int = 128, radius: float = 0.2, n_surface: int = 1000, seed: int = 0):
        g = torch.Generator().manual_seed(seed)
        direction = torch.nn.functional.normalize(torch.randn(n_points, 3, generator=g), dim=-1)
        r = radius * torch.rand(n_points, 1, generator=g) ** (1.0 / 3.0)
        self.basis = direction * r  # (n_points, 3)
        self.n_surface = n_surface

    def encode_points(self, surface: torch.Tensor) -> torch.Tensor:
        """``(B, n_points)`` nearest distances from the basis to surface points ``(B, N, 3)`` (object frame)."""
        return torch.cdist(self.basis.to(surface)[None].expand(surface.shape[0], -1, -1), surface).amin(-1)

    def encode(self, mesh: trimesh.Trimesh) -> torch.Tensor:
        """``(n_points,)`` BPS code of a mesh (m)."""
        pts = torch.as_tensor(surface_samples(mesh, self.n_surface), dtype=torch.float32)
        return self.encode_points(pts[None])[0]
