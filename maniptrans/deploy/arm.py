"""Robot arms for deployment: a YAML per arm (``conf/arm/<name>.yaml``) with its DH table and limits, built into
MuJoCo with ``MjSpec`` (capsule links for collision checks, a ``flange`` frame the hand mounts on).

An arm YAML lists per joint ``a``, ``d``, ``alpha`` (m, rad; ``convention: modified`` for Craig's DH as Franka
documents it, ``standard`` for UR's), the position limits (rad) and the velocity limit (rad/s), then the
``flange`` transform after the last joint, a capsule radius, a total mass and a ``home`` posture. A new arm is a
new YAML. The MuJoCo Menagerie models (``pip install mujoco-menagerie``) have the same kinematics with meshes;
they download from GitHub on first use, so the project builds its own from the published tables.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from omegaconf import MISSING, OmegaConf

from maniptrans.config import conf_dir


@dataclass
class ArmLink:
    """One joint row of a DH table (see the module docstring)."""

    joint: str = MISSING
    a: float = 0.0
    d: float = 0.0
    alpha: float = 0.0
    lower: float = MISSING
    upper: float = MISSING
    velocity: float = MISSING


@dataclass
class FlangeConfig:
    """The flange after the last joint, in the same DH convention."""

    a: float = 0.0
    d: float = 0.0
    alpha: float = 0.0


@dataclass
class ArmConfig:
    """An arm (``conf/arm/<name>.yaml``)."""

    name: str = MISSING
    description: str = ""
    convention: str = "modified"
    links: list[ArmLink] = MISSING
    flange: FlangeConfig = field(default_factory=FlangeConfig)
    link_radius: float = 0.05
    mass: float = 15.0
    home: list[float] = MISSING


class ArmError(ValueError):
    """An arm YAML that cannot be used (the message names the file and the key)."""


def arm_file(name: str, extra_dirs: tuple[str | Path, ...] = ()) -> Path:
    """``conf/arm/<name>.yaml`` in the project's or a user's config folders."""
    dirs = [Path(d) for d in extra_dirs] + [conf_dir()]
    for d in dirs:
        if (d / "arm" / f"{name}.yaml").is_file():
            return d / "arm" / f"{name}.yaml"
    known = sorted({p.stem for d in dirs for p in (d / "arm").glob("*.yaml")})
    raise ArmError(f"no arm '{name}' in {[str(d / 'arm') for d in dirs]} (known: {known})")


def load_arm(name_or_path: str | Path, extra_dirs: tuple[str | Path, ...] = ()) -> ArmConfig:
    """Load and check an arm YAML by name or path."""
    path = Path(name_or_path)
    if not path.suffix:
        path = arm_file(str(name_or_path), extra_dirs)
    try:
        cfg = OmegaConf.merge(OmegaConf.structured(ArmConfig), OmegaConf.load(path))
    except Exception as e:  # OmegaConf names the key
        raise ArmError(f"{path}: {e}") from None
    if cfg.convention not in ("modified", "standard"):
        raise ArmError(f"{path}: key 'convention': expected 'modified' or 'standard', got {cfg.convention!r}")
    if len(cfg.home) != len(cfg.links):
        raise ArmError(f"{path}: key 'home': {len(cfg.home)} values for {len(cfg.links)} joints")
    for k, (link, q) in enumerate(zip(cfg.links, cfg.home, strict=True)):
        if not link.lower <= q <= link.upper:
            raise ArmError(f"{path}: key 'home[{k}]': {q} outside [{link.lower}, {link.upper}] of {link.joint}")
    return OmegaConf.to_object(cfg)


def _rot_x(alpha: float) -> list[float]:
    return [math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0]


def _offset(a: float, d: float, alpha: float, convention: str) -> tuple[np.ndarray, list[float]]:
    """Child frame position and quaternion in its parent for one DH row (modified: before the joint)."""
    if convention == "modified":  # RotX(alpha) TransX(a), then the joint about z, then TransZ(d)
        return np.array([a, -math.sin(alpha) * d, math.cos(alpha) * d]), _rot_x(alpha)
    return np.array([a, 0.0, d]), _rot_x(alpha)  # after the joint: TransZ(d) TransX(a) RotX(alpha)


def add_arm(
    spec: mujoco.MjSpec, arm: ArmConfig, prefix: str, base_pos, base_quat, collide: bool = True
) -> mujoco.MjsBody:
    """Add ``arm`` to ``spec`` under ``prefix`` with its base at ``base_pos`` / ``base_quat`` (wxyz).

    Bodies are ``<prefix>link0`` (the base) to ``<prefix>link<n>`` and ``<prefix>flange``; joints keep the
    YAML's names after the prefix; every capsule is a geom named ``<prefix>link<i>_geom`` (contype 0 unless
    ``collide``). The arm is gravity-compensated, as its controller would be.

    Returns:
        The flange body (mount the hand under it).
    """
    base = spec.worldbody.add_body(name=f"{prefix}link0", pos=list(base_pos), quat=list(base_quat))
    base.gravcomp = 1.0
    n = len(arm.links)
    rows = [_offset(lk.a, lk.d, lk.alpha, arm.convention) for lk in arm.links]
    flange_row = _offset(arm.flange.a, arm.flange.d, arm.flange.alpha, arm.convention)
    if arm.convention == "modified":  # link i sits at row i in link i-1; the flange at its row in link n
        placements, tail = rows, [flange_row]
    else:  # standard: link 1 at the base, link i+1 at row i; the flange at row n then its own row
        placements, tail = [(np.zeros(3), [1.0, 0.0, 0.0, 0.0]), *rows[:-1]], [rows[-1], flange_row]
    chain = [*placements, *tail]
    mass = arm.mass / len(chain)
    parent = base
    for i, (pos, quat) in enumerate(chain):
        _add_link_geom(parent, f"{prefix}link{i}_geom", pos, arm.link_radius, mass, collide)
        name = f"{prefix}link{i + 1}" if i < n else (f"{prefix}flange" if i == len(chain) - 1 else f"{prefix}end")
        body = parent.add_body(name=name, pos=pos.tolist(), quat=quat)
        body.gravcomp = 1.0
        if i < n:
            lk = arm.links[i]
            unit = 180.0 / math.pi if spec.compiler.degree else 1.0  # MjSpec's default angle unit is degrees
            body.add_joint(
                name=f"{prefix}{lk.joint}",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=[0, 0, 1],
                range=[lk.lower * unit, lk.upper * unit],
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                armature=0.1,
            )
        parent = body
    return parent


def _add_link_geom(body: mujoco.MjsBody, name: str, to: np.ndarray, radius: float, mass: float, collide: bool):
    """A capsule from the body origin to ``to`` (a sphere when they coincide) of ``mass`` kg."""
    bits = {"contype": 0, "conaffinity": 0} if not collide else {}
    if np.linalg.norm(to) < 1e-6:
        body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0], mass=mass, **bits)
    else:
        body.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[0.0, 0.0, 0.0, *to.tolist()],
            size=[radius, 0, 0],
            mass=mass,
            rgba=[0.8, 0.8, 0.82, 1.0],
            **bits,
        )


def arm_joint_names(arm: ArmConfig, prefix: str) -> list[str]:
    """The arm's joint names in the scene, in the YAML's order."""
    return [f"{prefix}{lk.joint}" for lk in arm.links]


def arm_limits(arm: ArmConfig) -> tuple[np.ndarray, np.ndarray]:
    """``(position limits (n, 2) rad, velocity limits (n,) rad/s)``."""
    return (
        np.array([[lk.lower, lk.upper] for lk in arm.links], dtype=np.float64),
        np.array([lk.velocity for lk in arm.links], dtype=np.float64),
    )
