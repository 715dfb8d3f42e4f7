"""The batched simulation backend interface, implemented on the CPU (``cpu.py``) and the GPU (``warp.py``).

A backend runs ``num_envs`` copies of one compiled scene. State and sensor reads are torch tensors of shape
``(num_envs, ...)`` on the backend's device; where the backend allows it they are live views of the
simulator's memory (no copies). A simulation that diverges (NaN/inf state, a huge velocity, or MuJoCo resetting it
after a bad state) is reported by :meth:`SimBackend.step` so that the environment resets and counts it.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import mujoco
import torch

#: |qvel| above this (m/s or rad/s) counts as divergence
MAX_QVEL = 1e4
#: MuJoCo's warnings that mean the state or the command went bad (it then zeroes the control or resets the data)
BAD_STATE_WARNINGS = tuple(
    int(getattr(mujoco.mjtWarning, f"mjWARN_{k}")) for k in ("BADQPOS", "BADQVEL", "BADQACC", "BADCTRL")
)
#: simulation time given at a reset (s): MuJoCo's own reset after a bad state sets time to 0, which is then seen
TIME_ORIGIN = 1.0


class ViewedState:
    """The state reads of a backend that binds the simulator's arrays once, as ``self._views`` (name -> a live
    ``(N, ...)`` tensor): the CPU backend's ``mujoco.batch`` arrays, the GPU backend's float32 Warp arrays."""

    qpos = property(lambda self: self._views["qpos"])
    qvel = property(lambda self: self._views["qvel"])
    ctrl = property(lambda self: self._views["ctrl"])
    xpos = property(lambda self: self._views["xpos"])
    xquat = property(lambda self: self._views["xquat"])
    xipos = property(lambda self: self._views["xipos"])
    site_xpos = property(lambda self: self._views["site_xpos"])
    cvel = property(lambda self: self._views["cvel"])
    actuator_force = property(lambda self: self._views["actuator_force"])
    sensordata = property(lambda self: self._views["sensordata"])
    time = property(lambda self: self._views["time"])
    xfrc_applied = property(lambda self: self._views["xfrc_applied"])


class SimBackend(ABC):
    """``num_envs`` simulations of one MuJoCo model.

    Args:
        model: the compiled scene.
        num_envs: number of parallel simulations.
    """

    def __init__(self, model: mujoco.MjModel, num_envs: int):
        self.model = model
        self.num_envs = num_envs

    device: torch.device

    # ------------------------------------------------------------------ state (num_envs, ...)
    @property
    @abstractmethod
    def qpos(self) -> torch.Tensor:
        """``(N, nq)`` generalized positions (writable)."""

    @property
    @abstractmethod
    def qvel(self) -> torch.Tensor:
        """``(N, nv)`` generalized velocities (writable)."""

    @property
    @abstractmethod
    def ctrl(self) -> torch.Tensor:
        """``(N, nu)`` controls (writable)."""

    @property
    @abstractmethod
    def xpos(self) -> torch.Tensor:
        """``(N, nbody, 3)`` body positions (m), as of the last step or forward."""

    @property
    @abstractmethod
    def xquat(self) -> torch.Tensor:
        """``(N, nbody, 4)`` body orientations (wxyz)."""

    @property
    @abstractmethod
    def xipos(self) -> torch.Tensor:
        """``(N, nbody, 3)`` body centres of mass (m)."""

    @property
    @abstractmethod
    def site_xpos(self) -> torch.Tensor:
        """``(N, nsite, 3)`` site positions (m), as of the last step or forward."""

    @property
    @abstractmethod
    def cvel(self) -> torch.Tensor:
        """``(N, nbody, 6)`` body velocities ``[angular (rad/s), linear (m/s)]`` in world orientation (the linear
        part at the subtree centre of mass; the angular part is the body's world angular velocity)."""

    @property
    @abstractmethod
    def actuator_force(self) -> torch.Tensor:
        """``(N, nu)`` actuator forces (N or N m)."""

    @property
    @abstractmethod
    def sensordata(self) -> torch.Tensor:
        """``(N, nsensordata)`` sensor readings."""

    @property
    @abstractmethod
    def time(self) -> torch.Tensor:
        """``(N,)`` simulation time (s)."""

    # ------------------------------------------------------------------ commands
    @abstractmethod
    def step(self, nsub: int = 1) -> torch.Tensor:
        """Advance every simulation ``nsub`` physics steps with the current ``ctrl``.

        Returns:
            ``(N,)`` bool: simulations that diverged during the call (their state is unusable until reset).
        """

    @abstractmethod
    def reset(self, ids: torch.Tensor, qpos: torch.Tensor, qvel: torch.Tensor) -> None:
        """Set simulations ``ids`` ``(K,)`` to ``qpos`` ``(K, nq)``, ``qvel`` ``(K, nv)`` at ``TIME_ORIGIN``.

        Derived quantities (positions, sensors) are recomputed.
        """

    @abstractmethod
    def forward(self) -> None:
        """Recompute derived quantities (positions, sensors) of every simulation from its state."""

    # ------------------------------------------------------------------ per-env model fields
    @abstractmethod
    def set_gravity(self, gravity: torch.Tensor) -> None:
        """Per-simulation gravity ``(N, 3)`` (m/s^2)."""

    @abstractmethod
    def set_geom_friction(self, geom_ids: torch.Tensor, friction: torch.Tensor) -> None:
        """Per-simulation sliding friction ``(N, G)`` of geoms ``geom_ids`` ``(G,)``."""

    @abstractmethod
    def set_body_wrench(self, body_ids: torch.Tensor, wrench: torch.Tensor) -> None:
        """Apply ``wrench`` ``(N, B, 6)`` (force in N, then torque in N m; world frame, at each centre of mass) to
        bodies ``body_ids`` ``(B,)`` from the next step on, until set again or the simulation is reset."""

    # ------------------------------------------------------------------ helpers shared by backends
    def _diverged(self, time_before: torch.Tensor, nsub: int) -> torch.Tensor:
        """Divergence test after a step.

        Non-finite or huge state, or MuJoCo having reset the simulation (its time fell instead of advancing).
        """
        finite = self.qpos.abs().amax(-1) < math.inf  # False for NaN or inf
        calm = self.qvel.abs().amax(-1) <= MAX_QVEL  # False for NaN, inf or huge
        dt = self.model.opt.timestep
        was_reset = self.time < time_before + (nsub - 0.5) * dt  # MuJoCo reset it mid-call (bad state)
        return ~(finite & calm) | was_reset
