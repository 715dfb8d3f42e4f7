"""MuJoCo's own warnings go to the run's log, not to stderr and an ever-growing ``MUJOCO_LOG.TXT``."""

from __future__ import annotations

import logging

import mujoco

log = logging.getLogger("maniptrans.mujoco")
#: messages logged in full before only every ``EVERY``-th is (a bad input can warn in every env)
FIRST = 20
EVERY = 1000


class _WarningSink:
    def __init__(self) -> None:
        self.count = 0

    def __call__(self, message: str) -> None:
        self.count += 1
        if self.count <= FIRST or self.count % EVERY == 0:
            log.warning("MuJoCo warning #%d: %s", self.count, message.strip())


def route_mujoco_warnings() -> _WarningSink:
    """Send MuJoCo's warnings (bad qpos/qvel/qacc/ctrl, full contact buffers, ...) to the ``maniptrans.mujoco``
    logger, which Hydra writes to the run's log file; MuJoCo then writes no ``MUJOCO_LOG.TXT``. Idempotent.

    Returns:
        The installed handler; its ``count`` is the number of warnings so far.
    """
    current = mujoco.get_mju_user_warning()
    if isinstance(current, _WarningSink):
        return current
    sink = _WarningSink()
    mujoco.set_mju_user_warning(sink)
    return sink
