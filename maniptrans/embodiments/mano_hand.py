"""Build an articulated MANO hand (22 DoF, capsule bones) from a MANO joint skeleton.

The hand lives in the MANO canonical frame (right hand: fingers along -x, palm facing -y), rooted at the
wrist joint, so the human-wrist-to-robot-root alignment is the identity. Joints (REFERENCE.md section 2):

- index/middle/ring/pinky: ``<f>_1y`` (abduction, about the palm normal), ``<f>_1z``, ``<f>_2``, ``<f>_3``
  (flexion about z); limits 1y in +-0.1745, 1z in [0, 1.571], 2 in [0, 1.745], 3 in [0, 1.396] rad;
- thumb: ``thumb_1x``, ``thumb_1y``, ``thumb_1z`` (CMC), ``thumb_2y``, ``thumb_2z`` (MCP), ``thumb_3`` (IP,
  about the axis perpendicular to the distal bone and the palm normal).

Link names follow the 21-keypoint names (``index_proximal``, ..., ``thumb_tip``) with light helper links
(``<f>_proximal_y``, ``thumb_proximal_x``, ...) between the axes of multi-DoF joints. Any skeleton in the MANO
joint order (16 joints + 5 tips) works, so per-subject shapes can be built the same way.
"""

from __future__ import annotations

import numpy as np

from maniptrans.embodiments.urdf_tools import (
    JointModel,
    LinkModel,
    Primitive,
    RobotModel,
    fit_primitive,
    inertial_from_primitives,
)

#: MANO joint order indices per finger (proximal, intermediate, distal) and tip order index.
FINGERS = {
    "index": ((1, 2, 3), 1),
    "middle": ((4, 5, 6), 2),
    "ring": ((10, 11, 12), 3),
    "pinky": ((7, 8, 9), 4),
    "thumb": ((13, 14, 15), 0),
}
FINGER_LIMITS = {"1y": (-0.1745, 0.1745), "1z": (0.0, 1.571), "2": (0.0, 1.745), "3": (0.0, 1.396)}
THUMB_LIMITS = {
    "1x": (-0.6, 0.6),
    "1y": (-0.6, 0.6),
    "1z": (-0.6, 0.9),
    "2y": (-0.5, 0.5),
    "2z": (-0.4, 1.0),
    "3": (0.0, 1.396),
}
BONE_RADIUS = {"thumb": (0.0105, 0.0095, 0.0085), "other": (0.0090, 0.0080, 0.0072)}
HELPER_MASS = 1e-4  # kg, for the links between the axes of a multi-DoF joint
DENSITY = 1000.0  # kg/m^3, soft tissue


def _translation(v) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = v
    return T


def _capsule_between(a: np.ndarray, b: np.ndarray, radius: float) -> Primitive:
    """Capsule whose segment runs from ``a`` to ``b`` (link frame, metres)."""
    d = b - a
    length = float(np.linalg.norm(d))
    z = d / length
    x = np.cross(z, [0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.cross(z, [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    pose[:3, 3] = (a + b) / 2.0
    return Primitive("capsule", (radius, max(length - radius, 1e-3)), pose)


def _helper(name: str) -> LinkModel:
    link = LinkModel(name, [Primitive("sphere", (0.002,))])
    inertial_from_primitives(link, HELPER_MASS, DENSITY)
    link.primitives = []
    return link


def build_mano_model(joints16, tips5, name: str = "mano_hand") -> RobotModel:
    """Articulated MANO right hand from a skeleton in the MANO canonical frame.

    Args:
        joints16: ``(16, 3)`` MANO joints (MANO order: wrist, index1-3, middle1-3, pinky1-3, ring1-3,
            thumb1-3), metres, canonical frame (right hand: fingers along -x, palm normal -y).
        tips5: ``(5, 3)`` fingertips (thumb, index, middle, ring, pinky), same frame.
        name: robot name.

    Returns:
        The 22-DoF model rooted at link ``wrist`` (origin at joint 0); mirror it for the left hand.

    """
    J = np.asarray(joints16, dtype=float)
    tips = np.asarray(tips5, dtype=float)
    wrist = J[0]
    palm_normal = np.array([0.0, -1.0, 0.0])
    links: list[LinkModel] = []
    joints: list[JointModel] = []

    palm_pts = J[[0, 1, 4, 7, 10]] - wrist
    offsets = np.array([[dx, dy, dz] for dx in (-0.01, 0.01) for dy in (-0.011, 0.011) for dz in (-0.01, 0.01)])
    palm = LinkModel("wrist", [fit_primitive((palm_pts[:, None, :] + offsets[None]).reshape(-1, 3))])
    inertial_from_primitives(palm, None, DENSITY)
    links.append(palm)

    for finger, ((p, i, d), t) in FINGERS.items():
        pts = [J[p], J[i], J[d], tips[t]]
        radii = BONE_RADIUS["thumb" if finger == "thumb" else "other"]
        if finger == "thumb":
            axes_1 = [
                ("1x", np.array([1.0, 0, 0])),
                ("1y", np.array([0, 1.0, 0])),
                ("1z", np.array([0, 0, 1.0])),
            ]
            axes_2 = [("2y", np.array([0, 1.0, 0])), ("2z", np.array([0, 0, 1.0]))]
            distal_dir = tips[t] - J[d]
            ip_axis = np.cross(distal_dir, palm_normal)
            axes_3 = [("3", ip_axis / np.linalg.norm(ip_axis))]
            limits = THUMB_LIMITS
        else:
            axes_1 = [("1y", np.array([0, 1.0, 0])), ("1z", np.array([0, 0, 1.0]))]
            axes_2 = [("2", np.array([0, 0, 1.0]))]
            axes_3 = [("3", np.array([0, 0, 1.0]))]
            limits = FINGER_LIMITS
        parent, parent_pos = "wrist", wrist
        for level, (level_name, axes) in enumerate(
            zip(("proximal", "intermediate", "distal"), (axes_1, axes_2, axes_3), strict=True)
        ):
            link_name = f"{finger}_{level_name}"
            for k, (jname, axis) in enumerate(axes):
                last = k == len(axes) - 1
                child = link_name if last else f"{link_name}_{jname[-1]}"
                origin = _translation(pts[level] - parent_pos) if k == 0 else np.eye(4)
                lo, hi = limits[jname]
                joints.append(
                    JointModel(
                        f"{finger}_{jname}",
                        "revolute",
                        parent,
                        child,
                        origin,
                        axis,
                        lo,
                        hi,
                        effort=5.0,
                        velocity=10.0,
                    )
                )
                if last:
                    link = LinkModel(child, [_capsule_between(np.zeros(3), pts[level + 1] - pts[level], radii[level])])
                    inertial_from_primitives(link, None, DENSITY)
                    links.append(link)
                else:
                    links.append(_helper(child))
                parent = child
            parent_pos = pts[level]
        links.append(LinkModel(f"{finger}_tip"))
        joints.append(
            JointModel(
                f"{finger}_tip_joint",
                "fixed",
                f"{finger}_distal",
                f"{finger}_tip",
                _translation(tips[t] - J[d]),
            )
        )
    return RobotModel(name, links, joints)
