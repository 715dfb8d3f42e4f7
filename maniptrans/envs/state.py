"""The simulated state the observation, reward and termination terms read, gathered once per control step."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import torch

from maniptrans.config import SimConfig
from maniptrans.geometry import quat_apply
from maniptrans.sim.backend import SimBackend
from maniptrans.sim.scene import Scene


@dataclass
class SimState:
    """Everything the task terms need, as ``(N, H, ...)`` (hands) and ``(N, K, ...)`` (objects) tensors.

    Hands are stacked in the order of the environment's sides; velocities are world-frame.
    """

    root_pos: torch.Tensor  # (N, H, 3)
    root_quat: torch.Tensor  # (N, H, 4)
    root_lin_vel: torch.Tensor  # (N, H, 3)
    root_ang_vel: torch.Tensor  # (N, H, 3)
    q: torch.Tensor  # (N, H, n)
    dq: torch.Tensor  # (N, H, n)
    points: torch.Tensor  # (N, H, P, 3) keypoint-map body points
    points_vel: torch.Tensor  # (N, H, P, 3) finite differences over the control step
    tips: torch.Tensor  # (N, H, 5, 3) fingertip points
    joint_torque: torch.Tensor  # (N, H, n) actuator torques (N m)
    wrist_force: torch.Tensor  # (N, H, 3) applied wrist force (N, world)
    wrist_torque: torch.Tensor  # (N, H, 3) applied wrist torque (N m, world)
    contact_force: torch.Tensor  # (N, H, 5, 3) net contact force on each contact body from the objects
    obj_pos: torch.Tensor | None = None  # (N, K, 3)
    obj_quat: torch.Tensor | None = None  # (N, K, 4)
    obj_lin_vel: torch.Tensor | None = None  # (N, K, 3)
    obj_ang_vel: torch.Tensor | None = None  # (N, K, 3)
    obj_com: torch.Tensor | None = None  # (N, K, 3) centre of mass (world)
    obj_mass: torch.Tensor | None = None  # (K,)

    def rows(self, ids: torch.Tensor) -> SimState:
        """The state of environments ``ids`` only."""
        return SimState(
            **{
                f.name: (v if v is None or f.name == "obj_mass" else v[ids])
                for f in dataclasses.fields(self)
                for v in [getattr(self, f.name)]
            }
        )

    def set_rows(self, ids: torch.Tensor, other: SimState) -> None:
        """Write ``other`` (the state of environments ``ids``) into this state in place."""
        for f in dataclasses.fields(self):
            mine = getattr(self, f.name)
            if mine is not None and f.name != "obj_mass":
                mine[ids] = getattr(other, f.name)


class StateReader:
    """Index arrays into a scene's model, and :meth:`read` to gather a :class:`SimState` from a backend.

    Args:
        scene: the compiled scene.
        sides: hands in the order they are stacked.
        sim: physics settings (wrist gears).
    """

    def __init__(self, scene: Scene, sides: list[str], sim: SimConfig):
        m = scene.model
        self.sides = sides
        hands = [scene.hands[s] for s in sides]
        self.qpos_root = torch.tensor([list(range(h.qpos_root.start, h.qpos_root.stop)) for h in hands])  # (H, 7)
        self.dof_root = torch.tensor([list(range(h.dof_root.start, h.dof_root.stop)) for h in hands])  # (H, 6)
        self.qpos_joints = torch.tensor(np.stack([h.qpos_joints for h in hands]))  # (H, n)
        self.dof_joints = torch.tensor(np.stack([h.dof_joints for h in hands]))
        self.joint_act = torch.tensor(np.stack([h.joint_actuators for h in hands]))
        self.wrist_act = torch.tensor(np.stack([h.wrist_actuators for h in hands]))  # (H, 6)
        self.root_body = torch.tensor([h.root_body for h in hands])

        def body_ids(h, links):
            return [m.body(f"{h.prefix}{h.hand.tree.link_names[i]}").id for i in links]

        self.point_body = torch.tensor([body_ids(h, h.hand.keypoint_points[1]) for h in hands])  # (H, P)
        self.point_offset = torch.stack([h.hand.keypoint_points[2] for h in hands]).double()  # (H, P, 3)
        self.tip_body = torch.tensor([body_ids(h, h.hand.fingertip_points[0]) for h in hands])  # (H, 5)
        self.tip_offset = torch.stack([h.hand.fingertip_points[1] for h in hands]).double()
        self.contact_sensors = torch.tensor(np.stack([h.contact_sensors for h in hands]))  # (H, 5, K)
        gear = torch.as_tensor(m.actuator_gear)[self.wrist_act]  # (H, 6, 6): each motor's wrench direction
        self.force_gear = gear[:, :3, :3].diagonal(dim1=-2, dim2=-1).double()  # (H, 3) N per unit command
        self.torque_gear = gear[:, 3:, 3:6].diagonal(dim1=-2, dim2=-1).double()  # (H, 3) N m per unit command
        objs = list(scene.objects.values())
        self.obj_qpos = torch.tensor([list(range(o.qpos.start, o.qpos.stop)) for o in objs]).reshape(len(objs), 7)
        self.obj_dof = torch.tensor([list(range(o.dof.start, o.dof.stop)) for o in objs]).reshape(len(objs), 6)
        self.obj_body = torch.tensor([o.body for o in objs], dtype=torch.long)
        self.obj_mass = torch.tensor([float(m.body_subtreemass[o.body]) for o in objs])
        self.dt_control = sim.timestep * sim.substeps

    def points_at(
        self, b: SimBackend, bodies: torch.Tensor, offsets: torch.Tensor, ids: torch.Tensor | None = None
    ) -> torch.Tensor:
        """World positions ``(N, H, P, 3)`` of points fixed to ``bodies`` ``(H, P)`` with ``offsets`` (rows
        ``ids`` only when given)."""
        xpos, xquat = (b.xpos, b.xquat) if ids is None else (b.xpos[ids], b.xquat[ids])
        pos, quat = xpos[:, bodies].double(), xquat[:, bodies].double()
        return pos + quat_apply(quat, offsets.to(pos).expand_as(pos))

    def read(self, b: SimBackend, prev_points: torch.Tensor | None, ids: torch.Tensor | None = None) -> SimState:
        """Gather the state after a step (or a reset) from backend ``b``.

        Args:
            b: the backend.
            prev_points: ``(N, H, P, 3)`` body points one control step earlier (rows ``ids`` when given), for their
                velocities; None gives zero velocities.
            ids: read only these simulations (``(K,)``); all when None.
        """

        def rows(x: torch.Tensor) -> torch.Tensor:
            return (x if ids is None else x[ids]).double()  # float32 on the GPU backend

        qpos, qvel, ctrl = rows(b.qpos), rows(b.qvel), rows(b.ctrl)
        root_q = qpos[:, self.qpos_root]
        root_v = qvel[:, self.dof_root]
        quat = root_q[..., 3:]
        points = self.points_at(b, self.point_body, self.point_offset, ids)
        pv = torch.zeros_like(points) if prev_points is None else (points - prev_points) / self.dt_control
        wrist_cmd = ctrl[:, self.wrist_act]
        sd = rows(b.sensordata)
        if self.contact_sensors.shape[-1]:
            adr = self.contact_sensors[..., None] + torch.arange(1, 4)  # (H, 5, K, 3)
            contact = sd[:, adr].sum(-2)  # sum over objects -> (N, H, 5, 3)
        else:
            contact = torch.zeros(qpos.shape[0], len(self.sides), 5, 3, dtype=qpos.dtype)
        state = SimState(
            root_pos=root_q[..., :3],
            root_quat=quat,
            root_lin_vel=root_v[..., :3],
            root_ang_vel=quat_apply(quat, root_v[..., 3:]),  # free-joint angular velocity is body-local
            q=qpos[:, self.qpos_joints],
            dq=qvel[:, self.dof_joints],
            points=points,
            points_vel=pv,
            tips=self.points_at(b, self.tip_body, self.tip_offset, ids),
            joint_torque=rows(b.actuator_force)[:, self.joint_act],
            wrist_force=wrist_cmd[..., :3] * self.force_gear,
            wrist_torque=wrist_cmd[..., 3:] * self.torque_gear,
            contact_force=contact,
        )
        if len(self.obj_body):
            oq, ov = qpos[:, self.obj_qpos], qvel[:, self.obj_dof]
            state.obj_pos, state.obj_quat = oq[..., :3], oq[..., 3:]
            state.obj_lin_vel = ov[..., :3]
            state.obj_ang_vel = quat_apply(oq[..., 3:], ov[..., 3:])
            state.obj_com = rows(b.xipos)[:, self.obj_body]
            state.obj_mass = self.obj_mass
        return state
