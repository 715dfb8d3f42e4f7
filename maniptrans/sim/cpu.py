"""CPU backend on ``mujoco.batch.Batch``: the process's cores, state shared with torch through live ``bind()``
arrays."""

from __future__ import annotations

import warnings

import mujoco
import mujoco.batch
import numpy as np
import torch

from maniptrans.config import available_cores
from maniptrans.sim.backend import BAD_STATE_WARNINGS, TIME_ORIGIN, SimBackend, ViewedState


class CPUBackend(ViewedState, SimBackend):
    """``num_envs`` simulations on a thread pool (``nthread=0``: the cores this process may use).

    State fields (qpos, qvel, ctrl) are zero-copy torch views of the batch's rows; derived fields (xpos, xquat,
    sensordata, time) are views of the arrays the batch refreshes after every call.

    Args:
        model: the compiled scene.
        num_envs: number of simulations.
        nthread: worker threads (0: :func:`maniptrans.config.available_cores`, the cores this process may use).
    """

    FIELDS = (
        "qpos",
        "qvel",
        "ctrl",
        "xpos",
        "xquat",
        "xipos",
        "site_xpos",
        "cvel",
        "actuator_force",
        "sensordata",
        "time",
        "xfrc_applied",
    )

    def __init__(self, model: mujoco.MjModel, num_envs: int, nthread: int = 0):
        super().__init__(model, num_envs)
        self.device = torch.device("cpu")
        nthread = nthread or available_cores()
        self.batch = mujoco.batch.Batch(model, num_envs, nthread=nthread, persistent=True)
        self._views = {name: self._bind(name) for name in self.FIELDS}
        self._gravity = None
        self._friction = None
        self.batch.forward()
        #: ``(N,)`` each simulation's bad-state warnings after the last call that could change them
        self._warnings_seen = self._bad_state_warnings()

    def _bind(self, name: str) -> torch.Tensor:
        # derived fields come back read-only (refreshed in place after every call): torch views of them are live
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # torch warns about non-writable arrays
            return torch.from_numpy(self.batch.bind(name))

    def step(self, nsub: int = 1) -> torch.Tensor:
        """See :meth:`SimBackend.step`; errors MuJoCo raises for some simulations, and its bad qpos/qvel/qacc/ctrl
        warnings (after which it zeroes the control or resets the data and carries on), mark them diverged."""
        before = self.time.clone()
        failed = torch.zeros(self.num_envs, dtype=torch.bool)
        try:
            self.batch.step(nstep=nsub, stage=mujoco.mjtStage.mjSTAGE_VEL)
        except mujoco.batch.SimulationError as e:
            failed[torch.as_tensor(np.asarray(e.ids), dtype=torch.long)] = True
        counts = self._bad_state_warnings()
        warned, self._warnings_seen = counts > self._warnings_seen, counts
        return failed | warned | self._diverged(before, nsub)

    def _bad_state_warnings(self) -> torch.Tensor:
        """``(N,)`` how many bad-state warnings MuJoCo has counted in each simulation (reset with it)."""
        return torch.from_numpy(np.asarray(self.batch.warning)[:, list(BAD_STATE_WARNINGS), 1].sum(-1).astype(np.int64))

    def reset(self, ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """See :meth:`SimBackend.reset`."""
        idx = ids.cpu().numpy()
        if len(idx) == 0:
            return
        self.batch.reset(idx, stage=mujoco.mjtStage.mjSTAGE_NONE)
        self._warnings_seen[ids] = 0  # the reset cleared them
        self.qpos[ids] = qpos.to(self.qpos)
        self.qvel[ids] = qvel.to(self.qvel)
        self.time[ids] = TIME_ORIGIN
        self.batch.forward(idx, stage=mujoco.mjtStage.mjSTAGE_VEL)

    def forward(self) -> None:
        """See :meth:`SimBackend.forward`."""
        self.batch.forward(stage=mujoco.mjtStage.mjSTAGE_VEL)

    def set_gravity(self, gravity: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_gravity`: written into the per-simulation option, acting from the next step
        (gravity enters no derived model constant, so no ``set_const``: it cost as much as a physics step)."""
        if self._gravity is None:
            self._gravity = self.batch.expand("opt.gravity")
        self._gravity[:] = gravity.cpu().numpy()

    def set_geom_friction(self, geom_ids: torch.Tensor, friction: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_geom_friction`."""
        if self._friction is None:
            self._friction = self.batch.expand("geom_friction")
        self._friction[:, geom_ids.cpu().numpy(), 0] = friction.cpu().numpy()

    def set_body_wrench(self, body_ids: torch.Tensor, wrench: torch.Tensor) -> None:
        """See :meth:`SimBackend.set_body_wrench`: written into each simulation's ``xfrc_applied``."""
        self._views["xfrc_applied"][:, body_ids] = wrench.to(self._views["xfrc_applied"])
