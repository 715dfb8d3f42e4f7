"""Batched forward kinematics in torch of a URDF kinematic tree (revolute, prismatic and fixed joints)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import yourdfpy

from maniptrans.geometry import axis_angle_matrix, quat_to_matrix


@dataclass(frozen=True)
class _Joint:
    parent: int  # link index
    child: int  # link index
    origin: torch.Tensor  # (4, 4)
    axis: torch.Tensor  # (3,)
    kind: str  # revolute | prismatic | fixed
    q_index: int  # column in the joint vector, -1 for fixed


class KinematicTree:
    """Forward kinematics of a URDF, batched over configurations.

    Args:
        urdf: parsed URDF (see :func:`maniptrans.embodiments.urdf_tools.load_urdf`).
        joint_names: movable joints in the order of the joint vector ``q``; every movable joint of the URDF
            must be listed (a joint fixed in simulation should be declared fixed in the URDF).
        dtype: float dtype of the constant transforms.

    Raises:
        KeyError: a listed joint is not in the URDF, or a movable URDF joint is not listed.

    """

    def __init__(self, urdf: yourdfpy.URDF, joint_names: list[str], dtype: torch.dtype = torch.float32):
        robot = urdf.robot
        self.link_names = [lk.name for lk in robot.links]
        self.link_index = {n: i for i, n in enumerate(self.link_names)}
        self.joint_names = list(joint_names)
        q_index = {n: i for i, n in enumerate(joint_names)}
        by_name = {j.name: j for j in robot.joints}
        missing = [n for n in joint_names if n not in by_name]
        if missing:
            raise KeyError(f"joints not in the URDF: {missing}")
        children = {j.child for j in robot.joints}
        roots = [n for n in self.link_names if n not in children]
        if len(roots) != 1:
            raise ValueError(f"the URDF must have exactly one root link, found {roots}")
        self.root_link = roots[0]
        self._joints: list[_Joint] = []
        frontier = [self.root_link]
        while frontier:
            parent = frontier.pop(0)
            for j in robot.joints:
                if j.parent != parent:
                    continue
                kind = {"continuous": "revolute"}.get(j.type, j.type)
                if kind not in ("revolute", "prismatic", "fixed"):
                    raise ValueError(f"joint {j.name!r}: unsupported type {j.type!r}")
                if kind != "fixed" and j.name not in q_index:
                    raise KeyError(f"movable joint {j.name!r} of the URDF is not in the joint list")
                origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
                axis = np.asarray(j.axis if j.axis is not None else [1.0, 0.0, 0.0], dtype=float)
                self._joints.append(
                    _Joint(
                        self.link_index[j.parent],
                        self.link_index[j.child],
                        torch.as_tensor(origin, dtype=dtype),
                        torch.as_tensor(axis / np.linalg.norm(axis), dtype=dtype),
                        kind,
                        q_index.get(j.name, -1) if kind != "fixed" else -1,
                    )
                )
                frontier.append(j.child)
        self.dtype = dtype

    def link_transforms(
        self, q: torch.Tensor, root_pos: torch.Tensor | None = None, root_quat: torch.Tensor | None = None
    ) -> torch.Tensor:
        """World transforms of every link.

        Args:
            q: ``(B, n_joints)`` joint positions (rad or m).
            root_pos: ``(B, 3)`` root link position in the world (m); zero when None.
            root_quat: ``(B, 4)`` root link orientation (wxyz); identity when None.

        Returns:
            ``(B, n_links, 4, 4)`` homogeneous transforms, in the order of ``link_names``.

        """
        B = q.shape[0]
        dt, dev = q.dtype, q.device
        root = torch.eye(4, dtype=dt, device=dev).expand(B, 4, 4).clone()
        if root_quat is not None:
            root[:, :3, :3] = quat_to_matrix(root_quat.to(dt))
        if root_pos is not None:
            root[:, :3, 3] = root_pos.to(dt)
        T: list[torch.Tensor | None] = [None] * len(self.link_names)
        T[self.link_index[self.root_link]] = root
        for j in self._joints:
            local = j.origin.to(dtype=dt, device=dev).expand(B, 4, 4)
            if j.kind != "fixed":
                motion = torch.eye(4, dtype=dt, device=dev).expand(B, 4, 4).clone()
                axis = j.axis.to(dtype=dt, device=dev)
                if j.kind == "revolute":
                    motion[:, :3, :3] = axis_angle_matrix(axis, q[:, j.q_index])
                else:
                    motion[:, :3, 3] = axis * q[:, j.q_index, None]
                local = local @ motion
            T[j.child] = T[j.parent] @ local
        return torch.stack(T, dim=1)

    def points(
        self,
        q: torch.Tensor,
        links: torch.Tensor,
        offsets: torch.Tensor,
        root_pos: torch.Tensor | None = None,
        root_quat: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """World positions of points fixed to links.

        Args:
            q: ``(B, n_joints)`` joint positions.
            links: ``(P,)`` link indices (into ``link_names``).
            offsets: ``(P, 3)`` offsets in each link's frame (m).
            root_pos: ``(B, 3)`` root position (m) or None.
            root_quat: ``(B, 4)`` root orientation (wxyz) or None.

        Returns:
            ``(B, P, 3)`` positions in metres.

        """
        T = self.link_transforms(q, root_pos, root_quat)[:, links]
        off = offsets.to(q.dtype).to(q.device)
        return (T[..., :3, :3] @ off[None, :, :, None]).squeeze(-1) + T[..., :3, 3]
