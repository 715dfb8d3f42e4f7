"""The simulated state the observation, reward and termination terms read, gathered once per control step."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import torch

from maniptrans.config import SimConfig
from maniptrans.sim.backend import SimBackend
from maniptrans.sim.scene import Scene

#: dtype of the state, references and terms: the tensors are small, their ops memory- and dispatch-bound, so
#: float32 halves their traffic (MuJoCo's float64 state is converted in the gather; the GPU backend is float32)
TERM_DTYPE = torch.float32
#: state fields that are per scene, not per env
CONSTANT_FIELDS = ("obj_mass", "art_hinge")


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
    hand_contacts: torch.Tensor | None = None  # (N, H) contact points between each whole hand and the objects
    art_q: torch.Tensor | None = None  # (N, A) joint value of each articulated object's part (rad or m)
    art_dq: torch.Tensor | None = None  # (N, A) its velocity
    art_hinge: torch.Tensor | None = None  # (A,) bool: a hinge (rad), else a slide (m)
    #: values derived from this state that several terms share (see :mod:`maniptrans.envs.errors`)
    derived: dict = field(default_factory=dict, repr=False, compare=False)

    def rows(self, ids: torch.Tensor) -> SimState:
        """The state of environments ``ids`` only."""
        return SimState(
            **{
                f.name: (v if v is None or f.name in CONSTANT_FIELDS else v[ids])
                for f in dataclasses.fields(self)
                if f.name != "derived"
                for v in [getattr(self, f.name)]
            }
        )

    def set_rows(self, ids: torch.Tensor, other: SimState) -> None:
        """Write ``other`` (the state of environments ``ids``) into this state in place."""
        for f in dataclasses.fields(self):
            mine = getattr(self, f.name)
            if mine is not None and f.name not in (*CONSTANT_FIELDS, "derived"):
                mine[ids] = getattr(other, f.name)
        self.derived.clear()


class StateReader:
    """Column indices into a scene's arrays, and :meth:`read` to gather a :class:`SimState` from a backend.

    Every backend array is read with one ``index_select`` over precomputed columns (hands stacked in ``sides``
    order), and the pieces of the state are views of those gathers: the step's state costs a dozen small ops.
    Body points come from MuJoCo's own kinematics (the scene's point sites), angular velocities from ``cvel``.

    Args:
        scene: the compiled scene.
        sides: hands in the order they are stacked.
        sim: physics settings (wrist gears).
    """

    def __init__(self, scene: Scene, sides: list[str], sim: SimConfig):
        m = scene.model
        self.sides = sides
        hands = [scene.hands[s] for s in sides]
        objs = list(scene.objects.values())
        K = len(objs)
        self.n_joints = len(hands[0].qpos_joints)
        self.num_points = len(hands[0].point_sites)

        def cols(parts) -> torch.Tensor:
            flat = [np.asarray(p, dtype=np.int64).ravel() for p in parts]
            return torch.from_numpy(np.concatenate(flat) if flat else np.zeros(0, np.int64))

        def arange(sl: slice, n: int | None = None) -> np.ndarray:
            return np.arange(sl.start, sl.start + (n or sl.stop - sl.start))

        # qpos: [root pose (H, 7) | joints (H, n) | object pose (K, 7)]; qvel: [root linear (H, 3) | joints | obj]
        self.qpos_cols = cols([arange(h.qpos_root) for h in hands] + [h.qpos_joints for h in hands])
        self.qpos_cols = torch.cat([self.qpos_cols, cols([arange(o.qpos) for o in objs])])
        self.qvel_cols = cols([arange(h.dof_root, 3) for h in hands] + [h.dof_joints for h in hands])
        self.qvel_cols = torch.cat([self.qvel_cols, cols([arange(o.dof, 3) for o in objs])])
        self.site_cols = cols([np.concatenate([h.point_sites, h.tip_sites]) for h in hands])  # (H (P + 5),)
        self.ang_bodies = cols([[h.root_body for h in hands], [o.body for o in objs]])  # (H + K,) cvel rows
        self.joint_act = torch.tensor(np.stack([h.joint_actuators for h in hands]))  # (H, n)
        self.wrist_act = torch.tensor(np.stack([h.wrist_actuators for h in hands]))  # (H, 6)
        self.joint_act_cols, self.wrist_act_cols = self.joint_act.flatten(), self.wrist_act.flatten()
        self.qpos_root = torch.tensor(np.stack([arange(h.qpos_root) for h in hands]))  # (H, 7)
        self.dof_root = torch.tensor(np.stack([arange(h.dof_root) for h in hands]))  # (H, 6)
        self.qpos_joints = torch.tensor(np.stack([h.qpos_joints for h in hands]))  # (H, n)
        self.contact_sensors = torch.tensor(np.stack([h.contact_sensors for h in hands]))  # (H, 5, K)
        self.contact_cols = (self.contact_sensors[..., None] + torch.arange(1, 4)).flatten()  # (H 5 K 3,) forces
        self.hand_found_cols = torch.tensor(np.stack([h.hand_contact_sensors for h in hands])).flatten()  # (H K,)
        gear = torch.as_tensor(m.actuator_gear)[self.wrist_act]  # (H, 6, 6): each motor's wrench direction
        self.force_gear = gear[:, :3, :3].diagonal(dim1=-2, dim2=-1).to(TERM_DTYPE)  # (H, 3) N per unit command
        self.torque_gear = gear[:, 3:, 3:6].diagonal(dim1=-2, dim2=-1).to(TERM_DTYPE)  # (H, 3) N m per unit cmd
        self.obj_qpos = torch.tensor([list(range(o.qpos.start, o.qpos.stop)) for o in objs]).reshape(K, 7)
        self.obj_dof = torch.tensor([list(range(o.dof.start, o.dof.stop)) for o in objs]).reshape(K, 6)
        self.obj_body = torch.tensor([o.body for o in objs], dtype=torch.long)
        self.obj_mass = torch.tensor([float(m.body_subtreemass[o.body]) for o in objs], dtype=TERM_DTYPE)
        self.dt_control = sim.timestep * sim.substeps
        # articulated objects' joints, after everything else in the qpos/qvel gathers (rigid scenes: none)
        arts = [o for o in objs if o.articulated]
        self.num_articulated = len(arts)
        self.art_qpos = torch.tensor([o.joint_qpos for o in arts], dtype=torch.long)  # (A,)
        self.art_dof = torch.tensor([o.joint_dof for o in arts], dtype=torch.long)
        self.art_hinge = torch.tensor([o.obj.joint == "hinge" for o in arts], dtype=torch.bool)
        self.qpos_cols = torch.cat([self.qpos_cols, self.art_qpos])
        self.qvel_cols = torch.cat([self.qvel_cols, self.art_dof])

    def read(self, b: SimBackend, prev_points: torch.Tensor | None, ids: torch.Tensor | None = None) -> SimState:
        """Gather the state after a step (or a reset) from backend ``b``.

        Args:
            b: the backend.
            prev_points: ``(N, H, P, 3)`` body points one control step earlier (rows ``ids`` when given), for their
                velocities; None gives zero velocities.
            ids: read only these simulations (``(K,)``); all when None.
        """

        def gather(x: torch.Tensor, cols: torch.Tensor) -> torch.Tensor:
            x = x if ids is None else x.index_select(0, ids)
            return x.index_select(1, cols).to(TERM_DTYPE)

        H, n, P, K = len(self.sides), self.n_joints, self.num_points, len(self.obj_body)
        qpos, qvel = gather(b.qpos, self.qpos_cols), gather(b.qvel, self.qvel_cols)
        N = qpos.shape[0]
        root_q = qpos[:, : 7 * H].view(N, H, 7)
        sites = gather(b.site_xpos, self.site_cols).view(N, H, P + 5, 3)
        points, tips = sites[:, :, :P], sites[:, :, P:]
        ang = gather(b.cvel, self.ang_bodies)[..., :3]  # (N, H + K, 3) world angular velocities
        wrist_cmd = gather(b.ctrl, self.wrist_act_cols).view(N, H, 6)
        if K:
            contact = gather(b.sensordata, self.contact_cols).view(N, H, 5, K, 3).sum(-2)  # summed over objects
        else:
            contact = qpos.new_zeros(N, H, 5, 3)
        state = SimState(
            root_pos=root_q[..., :3],
            root_quat=root_q[..., 3:],
            root_lin_vel=qvel[:, : 3 * H].view(N, H, 3),
            root_ang_vel=ang[:, :H],
            q=qpos[:, 7 * H : (7 + n) * H].view(N, H, n),
            dq=qvel[:, 3 * H : (3 + n) * H].view(N, H, n),
            points=points,
            points_vel=torch.zeros_like(points) if prev_points is None else (points - prev_points) / self.dt_control,
            tips=tips,
            joint_torque=gather(b.actuator_force, self.joint_act_cols).view(N, H, n),
            wrist_force=wrist_cmd[..., :3] * self.force_gear,
            wrist_torque=wrist_cmd[..., 3:] * self.torque_gear,
            contact_force=contact,
        )
        A = self.num_articulated
        if K:
            obj_q = qpos[:, (7 + n) * H : (7 + n) * H + 7 * K].view(N, K, 7)
            state.obj_pos, state.obj_quat = obj_q[..., :3], obj_q[..., 3:]
            state.obj_lin_vel = qvel[:, (3 + n) * H : (3 + n) * H + 3 * K].view(N, K, 3)
            state.obj_ang_vel = ang[:, H:]
            state.obj_com = gather(b.xipos, self.obj_body)
            state.obj_mass = self.obj_mass
            state.hand_contacts = gather(b.sensordata, self.hand_found_cols).view(N, H, K).sum(-1)
        if A:
            state.art_q, state.art_dq = qpos[:, -A:], qvel[:, -A:]
            state.art_hinge = self.art_hinge
        return state
