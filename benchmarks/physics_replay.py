"""Record every physics call an env's CPU backend makes, then replay them on a fresh ``mujoco.batch.Batch``.

The replay is the raw-physics floor of exactly that workload: the same start states, the same controls before every
step, the same resets to the same states, the same per-simulation gravity, object friction and applied wrenches as
the env set them, the same ``step`` stage and thread count. It must end in the env's final state bit for bit, or
:func:`replay_seconds` raises: then the comparison would be invalid. Used by ``env_throughput.py`` and
``train_throughput.py``.
"""

from __future__ import annotations

import time

import mujoco
import mujoco.batch
import numpy as np

STAGE = mujoco.mjtStage


class _TimedBatch:
    """A ``mujoco.batch.Batch`` whose ``step``, ``reset`` and ``forward`` add their wall time to ``recorder``."""

    TIMED = ("step", "reset", "forward")

    def __init__(self, batch, recorder):
        self._batch, self._recorder = batch, recorder

    def __getattr__(self, name):
        attr = getattr(self._batch, name)
        if name not in self.TIMED:
            return attr

        def timed(*args, **kwargs):
            t = time.perf_counter()
            try:
                return attr(*args, **kwargs)
            finally:
                self._recorder.physics_s += time.perf_counter() - t

        return timed


class PhysicsRecorder:
    """While entered, log the backend's ``step``, ``reset``, ``set_gravity``, ``set_geom_friction`` and
    ``set_body_wrench`` calls (with copies of the controls per step and of the new states per reset), and time
    the physics inside them.

    Attributes:
        start: ``(qpos, qvel, ctrl, gravity, friction, xfrc_applied)`` on entering.
        log: the calls, in order.
        steps: env-batch control steps recorded (each one ``nsub`` physics steps of every simulation).
        physics_s: seconds spent inside the batch's ``step``, ``reset`` and ``forward`` while recording: the
            physics of the run itself, measured in the same run as the env (a replay on a fresh batch comes
            later, when a VM whose speed drifts may run faster or slower).
    """

    def __init__(self, backend):
        self.backend, self.log, self.steps, self.start, self.physics_s = backend, [], 0, None, 0.0

    def __enter__(self) -> PhysicsRecorder:
        b = self.backend
        calls = ("step", "reset", "set_gravity", "set_geom_friction", "set_body_wrench")
        self._orig = {k: getattr(b, k) for k in calls if hasattr(b, k)}  # a backend may lack the wrench
        batch = b.batch
        self.start = (
            *(getattr(b, k).numpy().copy() for k in ("qpos", "qvel", "ctrl")),
            batch.expand("opt.gravity").copy(),
            batch.expand("geom_friction").copy(),
            batch.bind("xfrc_applied").copy(),
        )
        orig = self._orig

        def step(nsub):
            self.log.append(("step", b.ctrl.numpy().copy(), nsub))
            self.steps += 1
            return orig["step"](nsub)

        def reset(ids, qpos, qvel):
            orig["reset"](ids, qpos, qvel)
            idx = ids.numpy().copy()
            self.log.append(("reset", idx, b.qpos.numpy()[idx].copy(), b.qvel.numpy()[idx].copy()))

        def set_gravity(gravity):
            orig["set_gravity"](gravity)
            self.log.append(("gravity", gravity.numpy().copy()))

        def set_geom_friction(geoms, friction):
            orig["set_geom_friction"](geoms, friction)
            self.log.append(("friction", geoms.numpy().copy(), friction.numpy().copy()))

        def set_body_wrench(bodies, wrench):
            orig["set_body_wrench"](bodies, wrench)
            self.log.append(("wrench", batch.bind("xfrc_applied").copy()))

        for k, fn in zip(calls, (step, reset, set_gravity, set_geom_friction, set_body_wrench), strict=True):
            if k in self._orig:
                setattr(b, k, fn)
        b.batch = _TimedBatch(batch, self)
        return self

    def __exit__(self, *exc) -> None:
        for k, fn in self._orig.items():
            setattr(self.backend, k, fn)
        self.backend.batch = self.backend.batch._batch


class Replayer:
    """A fresh persistent ``mujoco.batch.Batch`` that replays a recorder's calls piece by piece, while they are being
    recorded: run a block of the env, then :meth:`catch_up`, and the env and its replay see the same minute of a VM
    whose speed drifts (up to a third between minutes on a shared 2-vCPU VM).

    Args:
        model: the env's scene.
        recorder: an entered :class:`PhysicsRecorder` (its start states set up the replay's batch).
        threads: the batch's worker threads (the env's).

    Attributes:
        seconds: the physics time of everything replayed so far.
    """

    def __init__(self, model: mujoco.MjModel, recorder: PhysicsRecorder, threads: int):
        qpos0, qvel0, ctrl0, gravity0, friction0, xfrc0 = recorder.start
        self.recorder, self.done, self.seconds = recorder, 0, 0.0
        self.batch = batch = mujoco.batch.Batch(model, len(qpos0), nthread=threads, persistent=True)
        self.qpos, self.qvel, self.ctrl, self.xfrc = (batch.bind(k) for k in ("qpos", "qvel", "ctrl", "xfrc_applied"))
        self.gravity, self.friction = batch.expand("opt.gravity"), batch.expand("geom_friction")
        self.gravity[:], self.friction[:], self.xfrc[:] = gravity0, friction0, xfrc0
        self.qpos[:], self.qvel[:], self.ctrl[:] = qpos0, qvel0, ctrl0
        batch.forward()

    def catch_up(self) -> float:
        """Replay the calls recorded since the last call; their seconds."""
        log = self.recorder.log
        entries, self.done = log[self.done :], len(log)
        batch, qpos, qvel, ctrl = self.batch, self.qpos, self.qvel, self.ctrl
        t = time.perf_counter()
        for entry in entries:
            kind = entry[0]
            if kind == "step":
                ctrl[:] = entry[1]
                batch.step(nstep=entry[2], stage=STAGE.mjSTAGE_VEL)
            elif kind == "reset":
                _, idx, q, v = entry
                batch.reset(idx, stage=STAGE.mjSTAGE_NONE)
                qpos[idx], qvel[idx] = q, v
                batch.forward(idx, stage=STAGE.mjSTAGE_VEL)
            elif kind == "gravity":
                self.gravity[:] = entry[1]
            elif kind == "friction":
                self.friction[:, entry[1], 0] = entry[2]
            else:
                self.xfrc[:] = entry[1]
        seconds = time.perf_counter() - t
        self.seconds += seconds
        return seconds

    def check(self, final_qpos: np.ndarray) -> None:
        """Raises:
        RuntimeError: the replay so far did not end in ``final_qpos`` (the env's state) bit for bit."""
        if not np.array_equal(self.qpos, final_qpos):
            raise RuntimeError("the replay did not reproduce the env's trajectory: the comparison is invalid")


def replay_seconds(model: mujoco.MjModel, recorder: PhysicsRecorder, threads: int, final_qpos: np.ndarray) -> float:
    """Seconds of raw physics for the recorded calls on a fresh persistent batch of ``threads`` threads, replayed
    after the run in one go.

    Raises:
        RuntimeError: the replay did not end in ``final_qpos`` (the env's state) bit for bit.
    """
    replayer = Replayer(model, recorder, threads)
    seconds = replayer.catch_up()
    replayer.check(final_qpos)
    return seconds


def fixed_ctrl_seconds(model: mujoco.MjModel, recorder: PhysicsRecorder, threads: int, frames: int, nsub: int):
    """Seconds for ``frames`` steps of the same batch from the recorded start states with constant controls and no
    resets (the cheaper motion of hands that neither move their fingers nor restart)."""
    batch = Replayer(model, recorder, threads).batch  # set up at the recorded start, nothing replayed
    t = time.perf_counter()
    for _ in range(frames):
        batch.step(nstep=nsub, stage=STAGE.mjSTAGE_VEL)
    return time.perf_counter() - t
