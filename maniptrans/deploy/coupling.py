"""The real hand's drives: which simulated joints each actuator moves, and its command units.

A simulated hand has ``n`` independent joints; the real one may drive fewer (the Inspire RH56: 6 actuators for
12 joints) and couple the rest by fixed ratios (URDF ``<mimic>``). A :class:`Coupling` is that linear map,
``q = C u + o`` with ``u`` the ``A`` actuator angles, read from the embodiment YAML's ``actuation`` and from the
URDF's ``<mimic>`` tags (the YAML wins). A hand that declares neither drives every joint itself: ``C`` is the
identity and nothing changes.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import torch

from maniptrans.embodiments import Hand
from maniptrans.embodiments.embodiment import EmbodimentError


@dataclass(frozen=True)
class Coupling:
    """``q (n,) = matrix (n, A) @ u (A,) + offset (n,)`` for one hand side.

    Attributes:
        joint_names: the ``n`` simulated joints (prefixed), in the embodiment's order.
        actuator_names: the ``A`` drives, in the vendor's command order.
        driver_joints: ``(A,)`` index into ``joint_names`` of the joint each drive moves directly.
        matrix: ``(n, A)``.
        offset: ``(n,)`` rad.
        limits: ``(A, 2)`` the drives' angle limits (rad): their joints' limits, narrowed so that every coupled
            joint stays within its own.
        command_range: ``(A, 2)`` the vendor command at the lower and upper angle limit, or None (radians).
        command_unit: what the commands are (``rad`` without ``command_range``).
    """

    joint_names: list[str]
    actuator_names: list[str]
    driver_joints: np.ndarray
    matrix: np.ndarray
    offset: np.ndarray
    limits: np.ndarray
    command_range: np.ndarray | None
    command_unit: str

    @property
    def is_identity(self) -> bool:
        """Whether every joint is its own drive (nothing coupled, nothing reordered)."""
        n, a = self.matrix.shape
        return n == a and np.array_equal(self.matrix, np.eye(n)) and not self.offset.any()

    def joints(self, u: torch.Tensor) -> torch.Tensor:
        """Joint angles ``(..., n)`` of drive angles ``u (..., A)``."""
        C = torch.as_tensor(self.matrix, dtype=u.dtype, device=u.device)
        return u @ C.T + torch.as_tensor(self.offset, dtype=u.dtype, device=u.device)

    def project(self, q: torch.Tensor) -> torch.Tensor:
        """Least-squares drive angles ``(..., A)`` of joint angles ``q (..., n)``, clamped to the limits."""
        C = torch.as_tensor(self.matrix, dtype=q.dtype, device=q.device)
        u = (q - torch.as_tensor(self.offset, dtype=q.dtype, device=q.device)) @ torch.linalg.pinv(C).T
        lim = torch.as_tensor(self.limits, dtype=q.dtype, device=q.device)
        return torch.maximum(torch.minimum(u, lim[:, 1]), lim[:, 0])

    def commands(self, u: np.ndarray) -> np.ndarray:
        """Vendor commands ``(..., A)`` of drive angles ``u (..., A)`` (rad when the hand has no command range)."""
        if self.command_range is None:
            return np.asarray(u, dtype=np.float64)
        lo, hi = self.limits[:, 0], self.limits[:, 1]
        s = (np.asarray(u) - lo) / np.where(hi > lo, hi - lo, 1.0)
        return self.command_range[:, 0] + s * (self.command_range[:, 1] - self.command_range[:, 0])


def urdf_mimics(path) -> dict[str, tuple[str, float, float]]:
    """``{joint: (driver joint, multiplier, offset)}`` of a URDF's ``<mimic>`` tags (names as written there)."""
    out = {}
    for joint in ET.parse(path).getroot().iter("joint"):
        mimic = joint.find("mimic")
        if mimic is not None:
            out[joint.get("name")] = (
                mimic.get("joint"),
                float(mimic.get("multiplier", 1.0)),
                float(mimic.get("offset", 0.0)),
            )
    return out


@functools.lru_cache(maxsize=16)
def coupling(hand: Hand) -> Coupling:
    """The :class:`Coupling` of one hand side (see the module docstring).

    Raises:
        EmbodimentError: an actuator or mimic entry names a joint the embodiment does not declare, a mimic
            driver is not an actuator's joint, or an actuator has a command range that is not two numbers (the
            message names the YAML and the key).
    """
    cfg = hand.cfg.get("actuation", None) or {}
    where = f"{hand.yaml_file or '<embodiment config>'}: key 'actuation'"
    names = hand.joint_names
    index = {n: i for i, n in enumerate(names)}
    limits = hand.joint_limits.double().numpy()

    def joint(local: str, key: str) -> int:
        full = hand.prefix + local
        if full not in index:
            raise EmbodimentError(f"{where}.{key}: joint {local!r} is not one of the embodiment's joints {names}")
        return index[full]

    mimics: dict[int, tuple[int, float, float]] = {}
    for j, (driver, mult, off) in urdf_mimics(hand.urdf_path).items():
        if j in index and driver in index:
            mimics[index[j]] = (index[driver], mult, off)
    for local, m in (cfg.get("mimic", None) or {}).items():
        mimics[joint(local, f"mimic.{local}")] = (
            joint(m["joint"], f"mimic.{local}.joint"),
            float(m.get("multiplier", 1.0)),
            float(m.get("offset", 0.0)),
        )
    actuators = list(cfg.get("actuators", None) or [])
    if actuators:
        drivers = [joint(a["joint"], f"actuators[{k}].joint") for k, a in enumerate(actuators)]
        act_names = [str(a["name"]) for a in actuators]
        ranges = [list(a.get("command", None) or []) for a in actuators]
    else:  # every uncoupled joint drives itself, in the embodiment's order
        drivers = [i for i in range(len(names)) if i not in mimics]
        act_names = [names[i] for i in drivers]
        ranges = [[] for _ in drivers]
    column = {d: k for k, d in enumerate(drivers)}
    C = np.zeros((len(names), len(drivers)))
    offset = np.zeros(len(names))
    for d, k in column.items():
        C[d, k] = 1.0
    for j, (d, mult, off) in mimics.items():
        if d not in column:
            raise EmbodimentError(f"{where}.mimic: {names[j]} follows {names[d]}, which is not an actuator's joint")
        C[j], offset[j] = 0.0, off
        C[j, column[d]] = mult
    uncovered = [names[i] for i in range(len(names)) if not C[i].any() and i not in mimics]
    if uncovered:
        raise EmbodimentError(f"{where}.actuators: joints {uncovered} are neither driven nor coupled (add a mimic)")
    drive_limits = limits[drivers].copy()
    for j, (d, mult, off) in mimics.items():  # the drive's range that keeps the coupled joint within its own
        if mult != 0.0:
            a, b = sorted(((limits[j, 0] - off) / mult, (limits[j, 1] - off) / mult))
            k = column[d]
            drive_limits[k] = [max(drive_limits[k, 0], a), min(drive_limits[k, 1], b)]
    if any(len(r) not in (0, 2) for r in ranges) or (any(ranges) and not all(ranges)):
        raise EmbodimentError(f"{where}.actuators: 'command' must be [value at lower, value at upper] for every one")
    command_range = np.array(ranges, dtype=np.float64) if all(ranges) and ranges else None
    unit = str(cfg.get("command_unit", "rad")) if command_range is not None else "rad"
    return Coupling(names, act_names, np.array(drivers), C, offset, drive_limits, command_range, unit)
