"""The TorchRL tracking environment for both ManipTrans stages (``batch_size=(num_envs,)``).

One class serves the imitator and the residual stage: the :class:`~maniptrans.envs.tasks.Task` decides which
observation, reward and termination terms run. Actions per hand (REFERENCE.md section 3): 6 wrist values
(force xyz, torque xyz, world frame) then one per joint, each in [-1, 1] (wrist up to ``sim.wrist_ctrl_limit``
so that imitator + residual may sum); joint targets ``lo + (a + 1)/2 (hi - lo)`` and the wrist commands pass
through a moving average (alpha 0.4). Bimanual actions are ``[right wrist, right joints, left wrist, left
joints]``. A diverging simulation is terminated, counted in ``("info", "diverged")`` and reset next time.

Steps and resets run under ``torch.inference_mode``: their few hundred small tensor ops skip autograd's
bookkeeping (6-7% of the env's time beside the physics, at 128 single-hand and 256 bimanual envs). What they
return are inference tensors: read them, stack or copy them (TorchRL's collectors and ``rollout`` do) as any
tensor; modify one in place only inside ``torch.inference_mode()``, or clone it first.
"""

from __future__ import annotations

import dataclasses
import math

import torch
from omegaconf import OmegaConf
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from maniptrans.config import KEYPOINT_NAMES, ObjectsConfig, SimConfig
from maniptrans.data.articulated import articulated_object_of, whole_mesh
from maniptrans.data.objects import BPSEncoder, RigidObject, asset_settings, object_mesh
from maniptrans.data.schema import Sequence
from maniptrans.embodiments import Embodiment
from maniptrans.envs.config import EnvConfig
from maniptrans.envs.curriculum import GRAVITY, OBJECT_FRICTION, Curriculum
from maniptrans.envs.object_assist import OBJECT_ASSIST
from maniptrans.envs.observations import ObsContext
from maniptrans.envs.reference import HandInit, ReferenceBank
from maniptrans.envs.reset_cache import ResetOutputs, RowCache
from maniptrans.envs.rewards import RewardContext
from maniptrans.envs.start_frames import StartFrames
from maniptrans.envs.state import CONSTANT_FIELDS, TERM_DTYPE, SimState, StateReader
from maniptrans.envs.step_terms import STATE_FIELDS, StepTerms, observation_groups, tracking_errors
from maniptrans.envs.tasks import Task, build_task, resolve_task_node, with_articulation_terms
from maniptrans.geometry import quat_apply, quat_conj, quat_mul, rotvec_to_quat
from maniptrans.sim import backend_class
from maniptrans.sim.scene import build_scene

#: the info a partial reset returns; the rest of its outputs are zero in the reset rows (see ``_output``)
RESET_INFO_KEYS = ("frame", "sequence", "joint_error", "tip_error", "object_pos_error", "object_rot_error")
#: the most float64 values of the table of noiseless start states (qpos and qvel of every reference frame: 128 MB)
START_TABLE_MAX = 2**24
#: the ``info`` entries of the tracking errors' columns (see :func:`~maniptrans.envs.step_terms.tracking_errors`)
ERROR_KEYS = ("joint_error", "tip_error", "object_pos_error", "object_rot_error", "articulation_error")
#: the most values each of the per-frame reset caches holds (float32: 32 MB); with more frames they stay off
RESET_CACHE_MAX = 2**23
#: the state fields a reset cache holds (the constant ones come from the env's state)
RESET_CACHED_FIELDS = tuple(k for k in STATE_FIELDS if k not in CONSTANT_FIELDS)
GROUP_ORDER = ("thumb_tip", "index_tip", "middle_tip", "ring_tip", "pinky_tip", "level_1", "level_2")


def _merged_rows(
    root: TensorDictBase,
    rows: TensorDictBase | None,
    ids: torch.Tensor,
    split: dict[str, tuple[torch.Tensor, tuple[torch.Tensor, ...]]] | None = None,
) -> TensorDict:
    """A copy of ``root`` ``(N,)`` with rows ``ids`` replaced: by the entries of ``rows`` ``(K,)`` where it has them,
    else by zeros. Built leaf by leaf without validation (``TensorDict._new_unsafe``, as TorchRL builds its own): the
    shapes are the env's own; 0.4 ms against 0.6 ms through ``TensorDict.apply`` for the 41 entries of the bimanual
    residual task.

    Args:
        root: the entries to copy.
        rows: the replacement rows (None: zeros).
        ids: ``(K,)`` the rows to replace.
        split: ``{key: (whole (N, C), its C column views)}``: an entry of ``root`` whose leaves are exactly those
            views (the step's reward terms) and that gets zeros is merged with one op on ``whole``.
    """
    out = {}
    for key, value in root.items():
        fresh = None if rows is None else rows.get(key, None)
        if isinstance(value, TensorDictBase):
            whole, columns = (split or {}).get(key, (None, ()))
            if fresh is None and whole is not None and _leaves_are(value, columns):
                zeroed = whole.index_fill(0, ids, 0).split(1, -1)
                out[key] = TensorDict._new_unsafe(
                    dict(zip(value.keys(), zeroed, strict=True)), batch_size=root.batch_size
                )
            else:
                out[key] = _merged_rows(value, fresh, ids)
        elif fresh is None:
            out[key] = value.index_fill(0, ids, 0)
        else:
            out[key] = value.index_copy(0, ids, fresh.to(value.dtype))
    return TensorDict._new_unsafe(out, batch_size=root.batch_size, device=root.device)


def _leaves_are(td: TensorDictBase, leaves: tuple[torch.Tensor, ...]) -> bool:
    """Whether the leaves of ``td`` are the tensors ``leaves`` themselves, in order (no nesting)."""
    return len(td.keys()) == len(leaves) and all(a is b for a, b in zip(td.values(), leaves, strict=True))


class TrackingEnv(EnvBase):
    """Track reference hand (and object) trajectories with a robot hand in MuJoCo.

    Args:
        embodiment: the hand plugin.
        sequences: preprocessed sequences (60 fps); each env samples one per episode. They must all have the
            ``sides`` hands and the same objects.
        cfg: environment settings (task, num_envs, curriculum, rewards, terminations).
        sim: physics settings.
        sides: hands to simulate (default: the first sequence's).
        inits: per sequence ``{side: HandInit}`` from retargeting (default: wrist alignment + default pose).
        objects_cfg: object asset settings (convex decomposition, BPS); defaults when None.
        backend_cls: the simulation backend class (default: the one ``sim.backend`` names).
    """

    def __init__(
        self,
        embodiment: Embodiment,
        sequences: list[Sequence],
        cfg: EnvConfig,
        sim: SimConfig,
        sides: list[str] | None = None,
        inits: list[dict[str, HandInit]] | None = None,
        objects_cfg=None,
        backend_cls=None,
    ):
        # plain dataclasses: attribute access in the step loop stays cheap (no DictConfig lookups)
        cfg = OmegaConf.to_object(cfg) if OmegaConf.is_config(cfg) else cfg
        sim = OmegaConf.to_object(sim) if OmegaConf.is_config(sim) else sim
        first = sequences[0]
        articulated = [n for n in first.object_names if first.objects[n].articulated]
        task_node = cfg.task
        if articulated and resolve_task_node(task_node).get("needs_objects"):  # the part's terms join the object's
            task_node = with_articulation_terms(task_node)
            cfg = dataclasses.replace(cfg, task=task_node)
        self.task: Task = build_task(task_node)
        self.cfg, self.sim_cfg = cfg, sim
        objects_cfg = objects_cfg or ObjectsConfig()
        sides = list(sides or sequences[0].sides)
        if self.task.needs_objects and not sequences[0].object_names:
            raise ValueError(f"task '{self.task.name}' needs sequences with objects; '{sequences[0].name}' has none")
        super().__init__(device="cpu", batch_size=torch.Size([cfg.num_envs]))
        self.embodiment, self.sides = embodiment, sides
        hands = {s: embodiment.hand(s) for s in sides}
        self.sequences = list(sequences)
        self.bank = ReferenceBank(sequences, sides, hands, inits, lookahead=cfg.lookahead_frames)
        self.retargeted = inits is not None
        # the scene: objects from the first sequence (all sequences share them)
        names = first.object_names if self.task.needs_objects else []
        asset = asset_settings(objects_cfg)
        objs = [
            articulated_object_of(first.objects[n], **asset)
            if first.objects[n].articulated
            else RigidObject.from_mesh(n, object_mesh(first.objects[n].mesh_path), first.objects[n].mass, **asset)
            for n in names
        ]
        poses = [(first.objects[n].pos[0].tolist(), first.objects[n].quat[0].tolist()) for n in names]
        self.scene = build_scene(embodiment, tuple(sides), objs, sim, poses)
        cls = backend_cls or backend_class(sim.backend)
        kwargs = {"nthread": sim.threads} if sim.backend == "cpu" and backend_cls is None else {}
        self.backend = cls(self.scene.model, cfg.num_envs, **kwargs)
        self.reader = StateReader(self.scene, sides, sim)
        self.num_objects = len(objs)
        self.num_articulated = self.reader.num_articulated
        self._setup_constants(hands, objs, objects_cfg)
        self._setup_buffers()
        self.step_terms = StepTerms(
            self.task,
            self.bank.unpack,
            self.reward_ctx,
            self.group_threshold,
            self.obs_ctx,
            bool(self.num_objects),
            compile=cfg.compile,
            has_articulation=bool(self.num_articulated),
        )
        self.curriculum = Curriculum(self.task.curriculum, cfg.training, cfg.curriculum_pace)
        #: whether the virtual object controller may act (training, with objects); it stops once its scale is 0
        self._assisting = bool(cfg.training and self.task.object_assist is not None and self.num_objects)
        self._make_specs()

    # ------------------------------------------------------------------ set-up
    def _setup_constants(self, hands, objs, objects_cfg) -> None:
        H = len(self.sides)
        hand = hands[self.sides[0]]
        self.n_joints = hand.num_joints
        self.limits = torch.stack([hands[s].joint_limits for s in self.sides]).double()  # (H, n, 2)
        self._joint_mid = self.limits.mean(-1)  # (H, n)
        self._joint_half_range = (self.limits[..., 1] - self.limits[..., 0]) / 2
        groups = self.embodiment.cfg.reward_groups
        kp_of_point = hand.keypoint_points[0]
        names = [g for g in GROUP_ORDER if g in groups] + [g for g in groups if g not in GROUP_ORDER]
        mask = torch.stack(
            [
                torch.tensor([KEYPOINT_NAMES[k] in groups[g].keypoints for k in kp_of_point.tolist()], dtype=TERM_DTYPE)
                for g in names
            ]
        )
        has = mask.sum(-1) > 0
        weight = torch.tensor([groups[g].weight for g in names], dtype=TERM_DTYPE) * has
        decay = torch.tensor([groups[g].decay for g in names], dtype=TERM_DTYPE)
        self.reward_ctx = RewardContext(mask, weight, decay, names)
        self.group_threshold = torch.tensor([groups[g].threshold for g in names], dtype=TERM_DTYPE)
        bps = None
        if objs:
            enc = BPSEncoder(objects_cfg.bps_points, objects_cfg.bps_radius, objects_cfg.surface_samples)
            bps = torch.stack([enc.encode(whole_mesh(o)) for o in objs]).to(TERM_DTYPE)
        self.obs_ctx = ObsContext(
            bps=bps,
            gravity=torch.full((self.cfg.num_envs,), 9.81, dtype=TERM_DTYPE),
            joint_limits=self.limits.to(TERM_DTYPE),
        )
        self.alpha = self.cfg.action_alpha
        self.action_dim = H * (6 + self.n_joints)
        self.dt = self.sim_cfg.timestep * self.sim_cfg.substeps
        # object geoms whose friction the curriculum scales
        m = self.scene.model
        bodies = [b for o in self.scene.objects.values() for b in (o.body, o.part_body) if b is not None]
        self.object_geoms = torch.tensor([g for g in range(m.ngeom) if m.geom_bodyid[g] in bodies], dtype=torch.long)
        self.object_friction = (
            torch.as_tensor(m.geom_friction[self.object_geoms.numpy(), 0]) if len(self.object_geoms) else torch.zeros(0)
        )
        # (K,) each object's mean principal moment of inertia (kg m^2), for the object assist's torque
        self.object_inertia = torch.as_tensor(m.body_inertia[self.reader.obj_body.numpy()].mean(-1), dtype=TERM_DTYPE)
        # targets of the robot root from the human wrist, per sequence and frame
        # the wrist targets: the retargeted robot root when initial states come from retargeting (consistent with
        # the finger targets it was fitted to), else the human wrist through the embodiment's alignment
        if self.retargeted:
            self.bank.set_root_targets(self.bank.init_root_pos, self.bank.init_root_quat)
        else:
            self.bank.set_root_targets(*self._root_targets(hands))

    def _root_targets(self, hands):
        pos, quat = [], []
        for h, side in enumerate(self.sides):
            wp, wq = self.bank.wrist_pos[:, :, h], self.bank.wrist_quat[:, :, h]
            S, T = wp.shape[:2]
            p, q = hands[side].root_pose_from_wrist(wp.reshape(-1, 3), wq.reshape(-1, 4))
            pos.append(p.reshape(S, T, 3))
            quat.append(q.reshape(S, T, 4))
        return torch.stack(pos, 2).double(), torch.stack(quat, 2).double()

    def _setup_buffers(self) -> None:
        N, H = self.cfg.num_envs, len(self.sides)
        self.seq = torch.zeros(N, dtype=torch.long)
        self.t = torch.zeros(N, dtype=torch.long)
        self.steps = torch.zeros(N, dtype=torch.long)
        self.joint_target = torch.zeros(N, H, self.n_joints, dtype=torch.float64)
        self.wrist_cmd = torch.zeros(N, H, 6, dtype=torch.float64)
        self.prev_points: torch.Tensor | None = None
        self.no_contact = torch.zeros(N, H, 6, dtype=torch.long)  # 5 contact bodies, then the hand
        self.needs_reset = torch.ones(N, dtype=torch.bool)
        self._applied_scales: tuple[float, float] | None = None  # (gravity, object friction) the backend holds
        self.diverged_total = 0
        self.generator = torch.Generator().manual_seed(self.cfg.seed)
        self.state: SimState | None = None
        # (N,) outputs into which a partial reset writes the rows of its envs: TorchRL takes only those rows
        self._reset_buffer: TensorDict | None = None
        self._next_cache: torch.Tensor | None = None  # (N, D) packed reference at each env's next frame
        #: (qpos, qvel, joint targets) of every reference frame without noise, made at the first reset needing it
        self._start_table: tuple[torch.Tensor, ...] | None = None
        self._next_key = torch.zeros(N, dtype=torch.long)  # its (sequence, frame), as seq * stride + frame
        self._key_stride = int(self.bank.length.max()) + 2
        m = self.scene.model
        #: whether a reset puts an env into a state fixed by its start frame (no noise, the table of them fits)
        self._fixed_starts = not (self.cfg.training and self.task.init_noise) and (
            len(self.bank.table()) * (m.nq + m.nv) <= START_TABLE_MAX
        )
        #: per reference-table row: the state read after a reset there, and that reset's outputs (observation
        #: groups, tracking errors; kept per unit gravity, as gravity moves with the curriculum)
        self._reset_states = RowCache(len(self.bank.table()), RESET_CACHE_MAX)
        self._reset_outputs = ResetOutputs(len(self.bank.table()), RESET_CACHE_MAX)
        #: the reward terms ``(N, T)`` of the last step and the column views its output holds
        self._emitted_terms: tuple[torch.Tensor | None, tuple[torch.Tensor, ...]] = (None, ())
        self.starts = StartFrames(
            self.bank.length,
            self.cfg.start_fraction,
            self.cfg.start_frontier if self.cfg.training else None,
            self.cfg.start_window,
        )

    def _make_specs(self) -> None:
        N = self.cfg.num_envs
        ids = torch.arange(N)
        self._reset_envs(ids)
        obs = self._observations()
        lim = self.sim_cfg.wrist_ctrl_limit
        per_hand = torch.cat([torch.full((6,), lim), torch.ones(self.n_joints)])
        high = per_hand.repeat(len(self.sides))
        self.action_spec = Bounded(
            low=-high.expand(N, -1), high=high.expand(N, -1), shape=(N, self.action_dim), dtype=torch.float32
        )
        obs_specs = {k: Unbounded(shape=(N, v.shape[-1]), dtype=torch.float32) for k, v in obs.items()}
        term_names = self.reward_term_names
        self.observation_spec = Composite(
            observation=Composite(obs_specs, shape=(N,)),
            reward_terms=Composite({k: Unbounded(shape=(N, 1), dtype=torch.float32) for k in term_names}, shape=(N,)),
            info=Composite(
                reached_end=Categorical(2, shape=(N, 1), dtype=torch.bool),
                diverged=Categorical(2, shape=(N, 1), dtype=torch.bool),
                frame=Unbounded(shape=(N, 1), dtype=torch.int64),
                episode_steps=Unbounded(shape=(N, 1), dtype=torch.int64),
                joint_error=Unbounded(shape=(N, 1), dtype=torch.float32),
                tip_error=Unbounded(shape=(N, 1), dtype=torch.float32),
                object_pos_error=Unbounded(shape=(N, 1), dtype=torch.float32),
                object_rot_error=Unbounded(shape=(N, 1), dtype=torch.float32),
                **(
                    {"articulation_error": Unbounded(shape=(N, 1), dtype=torch.float32)} if self.num_articulated else {}
                ),
                sequence=Unbounded(shape=(N, 1), dtype=torch.int64),
                **{f"fail_{k}": Categorical(2, shape=(N, 1), dtype=torch.bool) for k in self.task.terminations},
                shape=(N,),
            ),
            shape=(N,),
        )
        self.reward_spec = Unbounded(shape=(N, 1), dtype=torch.float32)
        self.done_spec = Composite(
            done=Categorical(2, shape=(N, 1), dtype=torch.bool),
            terminated=Categorical(2, shape=(N, 1), dtype=torch.bool),
            truncated=Categorical(2, shape=(N, 1), dtype=torch.bool),
            shape=(N,),
        )

    # ------------------------------------------------------------------ reference
    def reference(self, t: torch.Tensor, seq: torch.Tensor | None = None, extra=()) -> dict[str, torch.Tensor]:
        """Reference values (``TERM_DTYPE``) at frames ``t`` ``(N,)`` of sequences ``seq`` (default: each env's); see
        :meth:`ReferenceBank.frame`."""
        return self.bank.frame(self.seq if seq is None else seq, t, extra)

    def next_reference_rows(self, ids: torch.Tensor | None = None) -> torch.Tensor:
        """Packed reference rows ``(N, D)`` at each env's next frame (what its observation shows), of every env or of
        envs ``ids``."""
        if ids is None:
            return self.bank.lookup(self.seq, self.t + 1)
        return self.bank.lookup(self.seq[ids], self.t[ids] + 1)

    def reference_rows(self) -> torch.Tensor:
        """Packed reference rows ``(N, D)`` at each env's frame ``t`` (what a step's rewards compare against): the
        rows the last observation kept (:meth:`_keep_next_rows`) when they are still each env's, else a lookup."""
        if self._next_cache is not None and torch.equal(self._next_key, self.seq * self._key_stride + self.t):
            return self._next_cache
        return self.bank.lookup(self.seq, self.t)

    def _keep_next_rows(self, rows: torch.Tensor, ids: torch.Tensor | None = None) -> None:
        """Keep the next-frame rows just observed (of every env, or of envs ``ids``): after the step they are the
        reward frame's, which :meth:`reference_rows` then reads without a second lookup."""
        if ids is None:
            self._next_cache = rows
            self._next_key = self.seq * self._key_stride + self.t + 1
        else:
            self._next_cache[ids] = rows
            self._next_key[ids] = self.seq[ids] * self._key_stride + self.t[ids] + 1

    # ------------------------------------------------------------------ reset
    def _reset_envs(self, ids: torch.Tensor) -> SimState | None:
        """Reference state initialisation of envs ``ids``: a random sequence and start frame (training).

        Without noise the envs start in the state their frame always gives: it comes from a table of start states
        (qpos, qvel, joint targets), and after a frame's first use the state read after the reset comes from
        :attr:`_reset_states` (:mod:`~maniptrans.envs.reset_cache`) instead of a gather from the backend.

        Returns:
            The state of the reset envs (rows ``ids``), or None when there are none.
        """
        if len(ids) == 0:
            return None
        g, K = self.generator, len(ids)
        if self.cfg.training:
            self.seq[ids] = torch.randint(self.bank.num_sequences, (K,), generator=g)
            self.t[ids] = self.starts.sample(self.seq[ids], g)
        else:
            self.seq[ids] = ids % self.bank.num_sequences
            self.t[ids] = 0
        self.steps[ids] = 0
        rows = self.bank.row_ids(self.seq[ids], self.t[ids])  # the reference frames the episodes start at
        table = self.bank.table()
        partial = self.state is not None and K < self.cfg.num_envs
        cached = None
        if self._fixed_starts:  # the same states every time: looked up in a table of them (4 ops instead of 20)
            if self._start_table is None:
                self._start_table = self._start_states(self.bank.unpack(table), noise=False)
            qpos, qvel, q = (x.index_select(0, rows) for x in self._start_table)
            cached = self._reset_states.get(rows) if partial else None
        else:
            noise = self.cfg.training and self.task.init_noise
            qpos, qvel, q = self._start_states(self.bank.unpack(table.index_select(0, rows)), noise)
        self.joint_target[ids] = q
        self.wrist_cmd[ids] = 0.0
        self.no_contact[ids] = 0
        self.backend.reset(ids, qpos, qvel)
        self._write_ctrl(ids)
        self.needs_reset[ids] = False
        if cached is not None:
            constants = {k: getattr(self.state, k) for k in CONSTANT_FIELDS}
            new = SimState(**dict(zip(RESET_CACHED_FIELDS, cached, strict=True)), **constants)
        else:  # read the reset envs only; their body-point velocities start at the reference ones
            new = self.reader.read(self.backend, None, ids)
            new.points_vel = self.bank.unpack(table.index_select(0, rows))["points_vel"].clone()
            if self._fixed_starts and partial:
                self._reset_states.put(rows, tuple(getattr(new, k) for k in RESET_CACHED_FIELDS))
        if not partial:
            self.state = new if K == self.cfg.num_envs else self.reader.read(self.backend, None)
            self.prev_points = self.state.points.clone()
        else:
            self.state.set_rows(ids, new)
            self.prev_points[ids] = new.points
        return new

    def _start_states(self, start: dict[str, torch.Tensor], noise: bool) -> tuple[torch.Tensor, ...]:
        """Reference state initialisation's simulator states for the reference frames ``start`` (``K`` rows).

        Args:
            start: unpacked reference rows (:meth:`ReferenceBank.unpack`) of the frames the episodes start at.
            noise: add the imitator's wrist and joint noise (``env.init_noise_*``; from :attr:`generator`).

        Returns:
            ``qpos`` ``(K, nq)`` and ``qvel`` ``(K, nv)`` (float64) and the joint targets ``q`` ``(K, H, n)`` (the
            retargeted joints, within their limits).
        """
        g, K = self.generator, len(start["q"])
        m = self.scene.model
        qpos = torch.as_tensor(m.qpos0).expand(K, -1).clone()
        qvel = torch.zeros(K, m.nv, dtype=torch.float64)
        root_pos, root_quat = start["init_root_pos"].double(), start["init_root_quat"].double()
        q = start["q"].double()
        if noise:
            root_pos = root_pos + self.cfg.init_noise_pos * torch.randn(
                root_pos.shape, generator=g, dtype=root_pos.dtype
            )
            axis = torch.randn(root_quat.shape[:-1] + (3,), generator=g, dtype=root_quat.dtype)
            rv = (
                torch.nn.functional.normalize(axis, dim=-1)
                * math.radians(self.cfg.init_noise_rot_deg)
                * torch.rand(root_quat.shape[:-1] + (1,), generator=g, dtype=root_quat.dtype)
            )
            root_quat = quat_mul(rotvec_to_quat(rv), root_quat)
            q = q + self.cfg.init_noise_joint * torch.randn(q.shape, generator=g, dtype=q.dtype)
        q = torch.maximum(torch.minimum(q, self.limits[..., 1]), self.limits[..., 0])
        r = self.reader
        qpos[:, r.qpos_root] = torch.cat([root_pos, root_quat], -1)
        qpos[:, r.qpos_joints] = q
        lin, ang = start["wrist_lin_vel"].double(), start["wrist_ang_vel"].double()
        qvel[:, r.dof_root] = torch.cat([lin, quat_apply(quat_conj(root_quat), ang)], -1)
        if self.num_objects:
            opos, oquat = start["obj_pos"].double(), start["obj_quat"].double()
            qpos[:, r.obj_qpos] = torch.cat([opos, oquat], -1)
            olin, oang = start["obj_lin_vel"].double(), start["obj_ang_vel"].double()
            qvel[:, r.obj_dof] = torch.cat([olin, quat_apply(quat_conj(oquat), oang)], -1)
        if self.num_articulated:
            qpos[:, r.art_qpos] = start["art_q"].double()
            qvel[:, r.art_dof] = start["art_dq"].double()
        return qpos, qvel, q

    def _write_ctrl(self, ids: torch.Tensor | None = None) -> None:
        r, ctrl = self.reader, self.backend.ctrl
        if ids is None:
            N = self.cfg.num_envs
            ctrl.index_copy_(1, r.joint_act_cols, self.joint_target.view(N, -1).to(ctrl))
            ctrl.index_copy_(1, r.wrist_act_cols, self.wrist_cmd.view(N, -1).to(ctrl))
        else:
            K = len(ids)
            ctrl[ids[:, None], r.joint_act_cols] = self.joint_target[ids].view(K, -1).to(ctrl)
            ctrl[ids[:, None], r.wrist_act_cols] = self.wrist_cmd[ids].view(K, -1).to(ctrl)

    @torch.inference_mode()
    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict["_reset"].reshape(-1)
        else:
            mask = torch.ones(self.cfg.num_envs, dtype=torch.bool)
        ids = (mask | self.needs_reset).nonzero().flatten()
        new = self._reset_envs(ids)
        if self._reset_buffer is None or len(ids) == self.cfg.num_envs:
            out = self._reset_output(self._observations())
            keys = RESET_INFO_KEYS + ("articulation_error",) * bool(self.num_articulated)
            self._reset_buffer = out.select("observation", *[("info", k) for k in keys]).clone()
        else:
            # TorchRL's EnvBase.reset keeps the other envs' values from its input (or zeros without them), so only
            # the reset rows are written, into a buffer of ours; its other rows are stale
            if len(ids):
                self._reset_buffer[ids] = self._reset_rows(ids, new)
            out = self._reset_buffer
        false = torch.zeros(self.cfg.num_envs, 1, dtype=torch.bool)
        out.update({"done": false, "terminated": false.clone(), "truncated": false.clone()})
        return out

    @torch.inference_mode()
    def maybe_reset(self, tensordict: TensorDictBase) -> TensorDictBase:
        """Reset the envs that are done, after a step (TorchRL's collectors call it from ``step_and_maybe_reset``).

        The same result as :meth:`EnvBase.maybe_reset`: in the rows of the envs reset, the entries a partial reset
        gives (observations and :data:`RESET_INFO_KEYS`), zeros in the others (done flags, reward terms, the
        action), the other rows untouched. EnvBase computes it with a masked merge of every entry through
        ``_reset_proc_data`` (1.5 ms of 5 ms per step of the main job's 128 envs); this writes only the reset rows,
        into copies of the entries (the input's tensors are shared with the step's ``next``, which the collector
        keeps).

        Args:
            tensordict: ``(num_envs,)`` the root of the next step (:func:`~torchrl.envs.utils.step_mdp` of a step).

        Returns:
            A new root: copies of ``tensordict``'s entries with the reset rows written.
        """
        done = tensordict.get("done", None)
        if done is None or tensordict.batch_size != self.batch_size:
            return super().maybe_reset(tensordict)
        ids = (done.reshape(-1) | self.needs_reset).nonzero().flatten()
        if len(ids) == 0:
            return tensordict
        new = self._reset_envs(ids)
        # new tensors, the input untouched
        return _merged_rows(tensordict, self._reset_rows(ids, new), ids, {"reward_terms": self._emitted_terms})

    # ------------------------------------------------------------------ step
    def _apply_action(self, action: torch.Tensor) -> None:
        N, H, n = self.cfg.num_envs, len(self.sides), self.n_joints
        a = action.double().reshape(N, H, 6 + n)
        lim = self.sim_cfg.wrist_ctrl_limit
        wrist, joints = a[..., :6].clamp(-lim, lim), a[..., 6:].clamp(-1.0, 1.0)
        lo, hi = self.limits[..., 0], self.limits[..., 1]
        target = torch.addcmul(self._joint_mid, joints, self._joint_half_range)  # lo + (a + 1) / 2 (hi - lo)
        self.joint_target = torch.lerp(self.joint_target, target, self.alpha).clamp_(lo, hi)  # moving average
        self.wrist_cmd = torch.lerp(self.wrist_cmd, wrist, self.alpha)
        self._write_ctrl()

    def _apply_curriculum(self) -> None:
        """Gravity and object friction of the residual curriculum, updated in steps of 1/64 of their range
        (the backends write them into per-simulation model fields)."""
        c = self.curriculum
        if not c.ramps_physics:
            return
        scales = (round(c.value(GRAVITY) * 64) / 64, round(c.value(OBJECT_FRICTION) * 64) / 64)
        if scales == self._applied_scales:
            return
        before, self._applied_scales = self._applied_scales, scales
        gravity, friction = scales
        g = torch.tensor([0.0, 0.0, -9.81 * gravity], dtype=torch.float64).expand(self.cfg.num_envs, 3)
        self.backend.set_gravity(g)
        self.obs_ctx.gravity = torch.full((self.cfg.num_envs,), 9.81 * gravity, dtype=TERM_DTYPE)
        if before is None or before[0] != gravity:
            self._reset_outputs.gravity_changed()
        if len(self.object_geoms):
            f = (self.object_friction * friction).expand(self.cfg.num_envs, -1)
            self.backend.set_geom_friction(self.object_geoms, f)

    def _apply_object_assist(self) -> None:
        """The virtual object controller's wrench towards each env's next reference frame, times its curriculum
        scale (training only; once the scale reaches 0 the wrench is cleared and never computed again)."""
        if not self._assisting:
            return
        scale = self.curriculum.value(OBJECT_ASSIST)
        bodies = self.reader.obj_body
        if scale <= 0.0:
            self.backend.set_body_wrench(bodies, torch.zeros(self.cfg.num_envs, len(bodies), 6))
            self._assisting = False
            return
        ahead = self.seq * self._key_stride + self.t + 1
        valid = self._next_cache is not None and torch.equal(self._next_key, ahead)
        rows = self._next_cache if valid else self.next_reference_rows()
        wrench = self.task.object_assist(self.state, self.bank.unpack(rows), self.object_inertia, self.obs_ctx.gravity)
        self.backend.set_body_wrench(bodies, scale * wrench)

    @torch.inference_mode()
    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        self._apply_curriculum()
        self._apply_action(tensordict["action"])
        self._apply_object_assist()
        diverged = self.backend.step(self.sim_cfg.substeps)
        self.t += 1
        self.steps += 1
        self.curriculum.advance()
        s = self.reader.read(self.backend, self.prev_points)
        self.prev_points = s.points.clone()
        self.state = s
        rows = self.reference_rows()  # before the next rows replace the kept ones
        next_rows = self.next_reference_rows()
        self._keep_next_rows(next_rows)
        terms, failures, groups, self.no_contact, errors = self.step_terms(
            s, rows, next_rows, self.no_contact, self.obs_ctx.gravity, self.curriculum.scale
        )
        check_after = self.cfg.check_after if self.cfg.check_after is not None else self.task.check_after
        terminated = (failures.any(-1) & (self.steps >= check_after)) | diverged
        last = self.bank.length[self.seq] - 1
        truncated = (self.t >= last) & ~terminated
        # reached the end of its reference without failing, having been checked: an episode that starts within
        # check_after frames of the end never faced a termination and does not count (it is not Table 1's success,
        # which applies the paper's error thresholds to a whole rollout: maniptrans.eval.metrics)
        tracked = self.steps >= check_after
        reached_end = (truncated | (self.t >= last - self.cfg.success_margin)) & ~terminated & tracked
        if bool(diverged.any()):  # the state of a diverged env is garbage until its reset: keep it out of the batch
            self.diverged_total += int(diverged.sum())
            terms = torch.where(diverged[:, None], torch.zeros_like(terms), terms)
            groups = [torch.where(diverged[:, None], torch.zeros_like(g), g) for g in groups]
        reward = terms.sum(-1)
        done = terminated | truncated
        self.needs_reset |= done
        obs = dict(zip(self.task.observations, groups, strict=True))
        fails = {k: failures[:, i] for i, k in enumerate(self.task.terminations)}
        out = self._step_output(obs, terms, reached_end, diverged, fails, errors)
        out.update(
            {
                "reward": reward.float()[:, None],
                "done": done[:, None],
                "terminated": terminated[:, None],
                "truncated": truncated[:, None],
            }
        )
        return out

    @property
    def reward_term_names(self) -> list[str]:
        """Names of the reward terms, in the order of the columns of the step's terms."""
        return self.task.reward_names(self.reward_ctx.group_names)

    def _observations(self) -> dict[str, torch.Tensor]:
        """Observation groups of every env (a reset of some envs: :meth:`_reset_rows`)."""
        next_rows = self.next_reference_rows()
        self._keep_next_rows(next_rows)
        ref = self.bank.unpack(next_rows)
        return dict(
            zip(self.task.observations, observation_groups(self.task, self.state, ref, self.obs_ctx), strict=True)
        )

    def _reset_rows(self, ids: torch.Tensor, state: SimState) -> TensorDict:
        """The outputs of envs ``ids`` just reset (state ``state``, ``K`` rows): their observations and the entries
        of :data:`RESET_INFO_KEYS`, from one call of the step terms' reset function (compiled with ``env.compile``),
        or, for start frames used before, from :attr:`_reset_outputs`."""
        next_rows = self.next_reference_rows(ids)
        self._keep_next_rows(next_rows, ids)
        rows = self.bank.row_ids(self.seq[ids], self.t[ids])  # their start frames in the reference table
        gravity = self.obs_ctx.gravity[ids]
        cached = self._reset_outputs.get(rows, gravity) if self._fixed_starts else None
        if cached is None:
            ref_rows = self.bank.table().index_select(0, rows)

            def compute(g: torch.Tensor):
                return self.step_terms.reset_terms(state, ref_rows, next_rows, g)

            groups, errors = (
                self._reset_outputs.fill(rows, gravity, compute) if self._fixed_starts else compute(gravity)
            )
        else:
            groups, errors = cached
        obs = dict(zip(self.task.observations, groups, strict=True))
        return self._reset_output(obs, ids, state, errors)

    def _info(
        self,
        rows,
        state: SimState,
        errors: torch.Tensor | None = None,
        reached_end: torch.Tensor | None = None,
        diverged: torch.Tensor | None = None,
        fails: dict[str, torch.Tensor] | None = None,
    ) -> dict[str, torch.Tensor]:
        """The ``info`` entries ``(K, 1)`` of env rows ``rows`` (a slice or ids) in ``state``; flags and failures
        not given are False, tracking errors not given are computed at the current frame."""
        t, seq = self.t[rows], self.seq[rows]
        zeros = torch.zeros(len(t), 1, dtype=torch.bool)
        if errors is None:  # tracking errors (m, rad) at the current frame
            errors = tracking_errors(state, self.reference(t, seq), bool(self.num_objects), bool(self.num_articulated))
        # a copy: the env's counters change in place; split: one op for the (K, 1) columns
        counters = torch.stack([t, self.steps[rows], seq], -1).split(1, -1)
        info = {
            "reached_end": zeros if reached_end is None else reached_end[:, None],
            "diverged": zeros if diverged is None else diverged[:, None],
            **dict(zip(("frame", "episode_steps", "sequence"), counters, strict=True)),
            **dict(zip(ERROR_KEYS, errors.split(1, -1), strict=False)),  # the fifth with articulated objects
        }
        for k in self.task.terminations:
            info[f"fail_{k}"] = zeros if fails is None else fails[k][:, None]
        return info

    def _step_output(self, obs, terms, reached_end, diverged, fails, errors) -> TensorDict:
        """Every env's non-MDP outputs after a step: observations, reward terms ``(N, T)`` and info."""
        N = self.cfg.num_envs
        info = self._info(slice(None), self.state, errors, reached_end, diverged, fails)
        terms = terms.float()
        self._emitted_terms = (terms, terms.split(1, -1))  # maybe_reset merges them in one op while they are there
        columns = dict(zip(self.reward_term_names, self._emitted_terms[1], strict=True))
        return TensorDict(
            {
                "observation": TensorDict(obs, batch_size=[N]),
                "reward_terms": TensorDict(columns, batch_size=[N]),
                "info": TensorDict(info, batch_size=[N]),
            },
            batch_size=[N],
        )

    def _reset_output(
        self, obs, ids: torch.Tensor | None = None, state: SimState | None = None, errors: torch.Tensor | None = None
    ) -> TensorDict:
        """The outputs right after a reset: of every env (reward terms and flags zero), or of the reset envs ``ids``
        only (in ``state``) with just the entries that are not zero then (:data:`RESET_INFO_KEYS`): TorchRL's reset
        fills the missing keys with zeros in the reset rows, and a partial reset is cheaper by as many entries. The
        tracking errors ``(K, 4)`` are computed at the current frame unless given as ``errors``."""
        if ids is None:
            N = self.cfg.num_envs
            info = self._info(slice(None), self.state)
            zeros = torch.zeros(N, 1)
            return TensorDict(
                {
                    "observation": TensorDict(obs, batch_size=[N]),
                    "reward_terms": TensorDict({k: zeros.clone() for k in self.reward_term_names}, batch_size=[N]),
                    "info": TensorDict(info, batch_size=[N]),
                },
                batch_size=[N],
            )
        N = len(ids)
        info = self._info(ids, state if state is not None else self.state.rows(ids), errors)
        info = {k: info[k] for k in RESET_INFO_KEYS + ("articulation_error",) * bool(self.num_articulated)}
        return TensorDict(
            {"observation": TensorDict(obs, batch_size=[N]), "info": TensorDict(info, batch_size=[N])}, batch_size=[N]
        )

    def _set_seed(self, seed: int | None) -> None:
        self.generator.manual_seed(int(seed) if seed is not None else 0)
