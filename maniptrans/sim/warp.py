"""GPU backend on MuJoCo-Warp (``mujoco_warp``): ``num_envs`` worlds in one batched ``Data``, read by torch zero-copy.

All state and derived fields are ``(num_envs, ...)`` torch views (``wp.to_torch``) of the Warp arrays, on the Warp
device (``cuda:N``, or ``cpu`` for Warp's CPU device, slow but fine for tests). Warp computes in float32, so every
tensor is ``torch.float32`` (the CPU backend's are float64): cast on the caller's side where precision matters.

The step semantics are those of :class:`~maniptrans.sim.cpu.CPUBackend` (a persistent ``mujoco.batch.Batch`` stepped
with ``stage=mjSTAGE_VEL``): a call runs ``nsub`` full ``mj_step`` from the current state and model (so writes to
``qpos``/``qvel``, gravity or friction between calls take effect at once), then ``mj_step1`` at the new state, so that
positions, velocities, contacts and position/velocity sensors describe the new state, while acceleration-stage
quantities (``actuator_force``, contact-force sensors) come from the last substep's pre-integration state, as with
``mj_step``. ``reuse_stages=True`` skips the position/velocity pass that begins each call (it continues from the
previous call's ``mj_step1``): the same results when only ``ctrl`` is written between calls, one collision pass less
per call.

Per-world model fields: ``opt.gravity`` and ``geom_friction`` are allocated with a leading ``num_envs`` dimension
once, at construction (MuJoCo-Warp indexes batched model fields by ``worldid % shape[0]``), so that
:meth:`WarpBackend.set_gravity` and :meth:`WarpBackend.set_geom_friction` write into them in place and a captured
CUDA graph stays valid.

Differences from the CPU backend (expected, not bugs): float32 arithmetic; MuJoCo-Warp's own collision pipeline
(NxN broadphase, its convex narrowphase) and solver (tolerance raised to at least 1e-6); no automatic reset of a
world whose state became bad (the CPU engine resets it and its time drops): such a world keeps its NaN/huge state and
is reported by :meth:`~maniptrans.sim.backend.SimBackend._diverged` through the non-finite/huge-velocity tests.
Contacts and constraint rows beyond ``nconmax``/``njmax`` are dropped (see :attr:`WarpBackend.overflow`).
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Iterator

import mujoco
import mujoco_warp as mjw
import numpy as np
import torch
import warp as wp

from maniptrans.sim.backend import TIME_ORIGIN, SimBackend, ViewedState

#: overflow kinds that mean lost contacts or constraints (solver iteration limits are not counted)
_LOST = int(
    mjw.OverflowType.NEFC
    | mjw.OverflowType.NJMAX_NNZ
    | mjw.OverflowType.BROADPHASE
    | mjw.OverflowType.NARROWPHASE
    | mjw.OverflowType.CCD
)


@wp.kernel
def _gather_cols(src: wp.array2d(dtype=wp.float32), cols: wp.array(dtype=wp.int32), dst: wp.array2d(dtype=wp.float32)):
    world, k = wp.tid()
    dst[world, k] = src[world, cols[k]]


@wp.kernel
def _scatter_cols(src: wp.array2d(dtype=wp.float32), cols: wp.array(dtype=wp.int32), dst: wp.array2d(dtype=wp.float32)):
    world, k = wp.tid()
    dst[world, cols[k]] = src[world, k]


@wp.kernel
def _zero_cols(cols: wp.array(dtype=wp.int32), dst: wp.array2d(dtype=wp.float32)):
    world, k = wp.tid()
    dst[world, cols[k]] = 0.0


def default_contact_sizes(model: mujoco.MjModel, nconmax: int | None = None) -> tuple[int, int]:
    """Per-world contact and constraint-row capacities for a hand-object scene.

    Args:
        model: the compiled scene.
        nconmax: contacts per world (default 64: two hands on one or two objects and the table).

    Returns:
        ``(nconmax, njmax)``: ``njmax`` holds ``nconmax`` contacts of the scene's largest ``condim`` (``2 (condim -
        1)`` rows each with a pyramidal cone, ``condim`` with an elliptic one) plus every joint limit and equality.
    """
    nconmax = 64 if nconmax is None else nconmax
    condim = int(model.geom_condim.max()) if model.ngeom else 3
    rows = 2 * (condim - 1) if model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL else condim
    rows = max(rows, 1)
    njmax = (
        nconmax * rows + int(model.jnt_limited.sum()) + 6 * model.neq + int(model.dof_frictionloss.astype(bool).sum())
    )
    return nconmax, njmax


class WarpBackend(ViewedState, SimBackend):
    """``num_envs`` simulations of one model on MuJoCo-Warp.

    Tensors are float32 (Warp's precision) live views on :attr:`device`; ``qpos``, ``qvel`` and ``ctrl`` are
    writable. On a CUDA device, ``step(nsub)`` is captured in a CUDA graph per ``nsub`` (from its second call on: the
    first call runs eagerly so that every kernel is compiled outside the capture), and Warp's stream is ordered after
    torch's current stream before every launch (and torch's after Warp's once it returns).

    Args:
        model: the compiled scene (MuJoCo features MuJoCo-Warp lacks raise ``NotImplementedError``).
        num_envs: number of worlds.
        device: a Warp device name (``"cuda"``, ``"cuda:1"``, ``"cpu"``); None: ``"cuda"`` if available else ``"cpu"``.
        nconmax: contacts per world (the pool of ``nconmax * num_envs`` contacts is shared, so a world may exceed it
            while the total fits); None: :func:`default_contact_sizes`.
        njmax: constraint rows per world (strict: rows beyond it are dropped); None: :func:`default_contact_sizes`.
        cuda_graph: capture steps in CUDA graphs on a CUDA device.
        reuse_stages: begin each step from the previous call's position/velocity stages instead of recomputing
            them (faster; valid only while ``qpos``/``qvel`` change only through :meth:`reset` or are followed by
            :meth:`forward`; :meth:`set_gravity` and :meth:`set_geom_friction` refresh the stages themselves).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        num_envs: int,
        device: str | None = None,
        nconmax: int | None = None,
        njmax: int | None = None,
        cuda_graph: bool = True,
        reuse_stages: bool = False,
    ):
        super().__init__(model, num_envs)
        wp.init()
        if device is None:
            device = "cuda" if wp.is_cuda_available() else "cpu"
        self.wp_device = wp.get_device(device)
        self.device = torch.device(wp.device_to_torch(self.wp_device))
        self._cuda = self.wp_device.is_cuda
        default_ncon, default_nj = default_contact_sizes(model, nconmax)
        self.nconmax = default_ncon
        self.njmax = default_nj if njmax is None else njmax
        with wp.ScopedDevice(self.wp_device):
            self.m = mjw.put_model(model, batch_sizes={"geom_friction": num_envs})
            # per-world gravity: MuJoCo-Warp reads opt.gravity[worldid % len]; allocate all worlds once
            self.m.opt.gravity = wp.array(
                np.tile(np.asarray(model.opt.gravity, dtype=np.float32), (num_envs, 1)), dtype=wp.vec3
            )
            self.m.opt.gravity._is_batched = True
            # report lost contacts/constraints, not solver iteration limits (which C MuJoCo doesn't report either)
            self.m.opt.warn_overflow = _LOST
            if self._cuda:
                self.m.opt.graph_conditional = bool(wp.is_conditional_graph_supported())
            self.d = mjw.make_data(model, nworld=num_envs, nconmax=self.nconmax, njmax=self.njmax)
            acc = [
                np.arange(model.sensor_adr[i], model.sensor_adr[i] + model.sensor_dim[i])
                for i in range(model.nsensor)
                if model.sensor_needstage[i] == mujoco.mjtStage.mjSTAGE_ACC
            ]
            acc_cols = np.concatenate(acc).astype(np.int32) if acc else np.zeros(0, np.int32)
            self._acc_cols = wp.array(acc_cols, dtype=wp.int32)
            self._acc_buf = wp.zeros((num_envs, len(acc_cols)), dtype=wp.float32)
            self._reset_mask = wp.zeros(num_envs, dtype=wp.bool)
        self._stream = wp.get_stream(self.wp_device) if self._cuda else None
        self._torch_streams: dict[int, wp.Stream] = {}  # torch's CUDA streams, as Warp streams
        self.reuse_stages = reuse_stages
        self._use_graph = bool(cuda_graph and self._cuda)
        self._graphs: dict[tuple[int, bool], object] = {}
        self._eager_done: set[tuple[int, bool]] = set()
        d = self.d
        self._views = {
            "qpos": wp.to_torch(d.qpos),
            "qvel": wp.to_torch(d.qvel),
            "ctrl": wp.to_torch(d.ctrl),
            "xpos": wp.to_torch(d.xpos),
            "xquat": wp.to_torch(d.xquat),
            "xipos": wp.to_torch(d.xipos),
            "site_xpos": wp.to_torch(d.site_xpos),
            "cvel": wp.to_torch(d.cvel),
            "actuator_force": wp.to_torch(d.actuator_force),
            "sensordata": wp.to_torch(d.sensordata),
            "time": wp.to_torch(d.time),
            "overflow": wp.to_torch(d.overflow),
            "xfrc_applied": wp.to_torch(d.xfrc_applied),  # (N, nbody, 6)
        }
        self._gravity = wp.to_torch(self.m.opt.gravity)  # (N, 3)
        self._friction = wp.to_torch(self.m.geom_friction)  # (N, ngeom, 3)
        self._mask = wp.to_torch(self._reset_mask)  # (N,) bool
        with self._on_warp():
            mjw.forward(self.m, self.d)  # every stage, as the CPU backend's initial mj_forward

    @property
    def overflow(self) -> torch.Tensor:
        """``(N,)`` int32 ``mjw.OverflowType`` bits per world since its last reset (nonzero: contacts or rows lost)."""
        return self._views["overflow"]

    @property
    def gravity(self) -> torch.Tensor:
        """``(N, 3)`` per-world gravity (m/s^2), a live view of ``opt.gravity``."""
        return self._gravity

    @property
    def geom_friction(self) -> torch.Tensor:
        """``(N, ngeom, 3)`` per-world geom friction (slide, spin, roll), a live view."""
        return self._friction

    # ------------------------------------------------------------------ launch helpers
    @contextlib.contextmanager
    def _on_warp(self) -> Iterator[None]:
        """Run Warp work on the backend's device, ordered after torch's pending work and before torch's next."""
        if not self._cuda:
            with wp.ScopedDevice(self.wp_device):
                yield
            return
        current = torch.cuda.current_stream(self.device)
        torch_stream = self._torch_streams.get(current.cuda_stream)
        if torch_stream is None:
            torch_stream = self._torch_streams[current.cuda_stream] = wp.stream_from_torch(current)
        self._stream.wait_stream(torch_stream)
        with wp.ScopedDevice(self.wp_device), wp.ScopedStream(self._stream, sync_enter=False):
            yield
        torch_stream.wait_stream(self._stream)

    def _acc_launch(self, kernel, *args) -> None:
        n = self._acc_cols.shape[0]
        if n:
            wp.launch(kernel, dim=(self.num_envs, n), inputs=list(args))

    def _stage_vel(self) -> None:
        """``mj_step1``: position and velocity stages at the current state; acceleration-stage sensors kept."""
        d = self.d
        self._acc_launch(_gather_cols, d.sensordata, self._acc_cols, self._acc_buf)
        mjw.step1(self.m, d)  # zeroes all of sensordata, then computes the position/velocity sensors
        self._acc_launch(_scatter_cols, self._acc_buf, self._acc_cols, d.sensordata)

    def _substeps(self, nsub: int) -> None:
        m, d = self.m, self.d
        if self.reuse_stages:
            self._acc_launch(_zero_cols, self._acc_cols, d.sensordata)  # acceleration sensors are recomputed
            for i in range(nsub):
                if i:
                    mjw.step1(m, d)  # position/velocity stages (sensordata zeroed)
                mjw.step2(m, d)  # actuation, acceleration, constraints, acc sensors, integration
        else:
            for _ in range(nsub):
                mjw.step(m, d)  # mj_step: every stage from the current state, then integration
        self._stage_vel()

    # ------------------------------------------------------------------ commands
    def step(self, nsub: int = 1) -> torch.Tensor:
        """See :meth:`SimBackend.step`.

        Returns:
            ``(N,)`` bool: worlds that diverged (non-finite or huge state) during the call.
        """
        before = self.time.clone()
        key = (nsub, self.reuse_stages)
        with self._on_warp():
            graph = self._graphs.get(key) if self._use_graph else None
            if graph is not None:
                wp.capture_launch(graph)
            elif self._use_graph and key in self._eager_done:
                try:
                    with wp.ScopedCapture(device=self.wp_device, stream=self._stream) as capture:
                        self._substeps(nsub)
                except Exception as e:  # capture unsupported (driver, kernel): stay eager
                    warnings.warn(f"CUDA graph capture failed ({e}); stepping eagerly", stacklevel=2)
                    self._use_graph = False
                    self._substeps(nsub)
                else:
                    self._graphs[key] = capture.graph
                    wp.capture_launch(capture.graph)  # a capture records the work without running it
            else:
                self._substeps(nsub)
                self._eager_done.add(key)
        return self._diverged(before, nsub)

    def reset(self, ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """See :meth:`SimBackend.reset`.

        The reset worlds get MuJoCo-Warp's defaults (controls, applied forces, warm start, sensors zero), then
        ``qpos``, ``qvel`` and ``TIME_ORIGIN``; the position/velocity stages are then recomputed for every world (a
        no-op for the others, whose acceleration-stage sensors are kept).
        """
        ids = torch.as_tensor(ids, device=self.device, dtype=torch.long)
        if ids.numel() == 0:
            return
        self._mask.zero_()
        self._mask[ids] = True
        with self._on_warp():
            mjw.reset_data(self.m, self.d, reset=self._reset_mask)
        self.qpos[ids] = qpos.to(self.qpos)
        self.qvel[ids] = qvel.to(self.qvel)
        self.time[ids] = TIME_ORIGIN
        self.actuator_force[ids] = 0.0  # MuJoCo's reset clears it
        with self._on_warp():
            self._stage_vel()

    def forward(self) -> None:
        """See :meth:`SimBackend.forward` (position and velocity stages, like the CPU backend's)."""
        with self._on_warp():
            self._stage_vel()

    def set_gravity(self, gravity: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_gravity`: ``(N, 3)`` (m/s^2), written in place into the per-world array.

        It acts from the next step on (also on gravity compensation, which MuJoCo scales by the world's gravity).
        """
        self._gravity[:] = gravity.to(self._gravity)
        if self.reuse_stages:
            self.forward()  # the bias forces of the velocity stage hold gravity

    def set_body_wrench(self, body_ids: torch.Tensor, wrench: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_body_wrench`: written in place into ``xfrc_applied`` (a reset zeroes the reset
        worlds' rows)."""
        ids = torch.as_tensor(body_ids, device=self.device, dtype=torch.long)
        self._views["xfrc_applied"][:, ids] = wrench.to(self._views["xfrc_applied"])

    def set_geom_friction(self, geom_ids: torch.Tensor, friction: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_geom_friction`: friction ``(N, G)`` of geoms ``(G,)``; acts from the next step."""
        ids = torch.as_tensor(geom_ids, device=self.device, dtype=torch.long)
        self._friction[:, ids, 0] = friction.to(self._friction)
        if self.reuse_stages:
            self.forward()  # contacts copy their friction at collision time
