"""Fit the real hand's drive angles to a simulated rollout's fingertips (the paper's procedure for hardware).

For every frame, the ``A`` drive angles ``u_t`` of a :class:`~maniptrans.deploy.coupling.Coupling` are chosen so
that the coupled hand (``q = C u + o``) puts its fingertips where the simulated hand's fingertips are, in the hand's
root frame:

    min_u  mean_t sum_f |tip_f(C u_t + o) - tip_f(q_t)|^2 + w * mean_t |u_t - u_(t-1)|^2,   lower <= u <= upper

solved for all frames at once (Adam, projected onto the limits after every step) from the least-squares
projection of the simulated joints. An uncoupled hand (the identity coupling) keeps its joints exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from maniptrans.deploy.coupling import Coupling
from maniptrans.embodiments import Hand


@dataclass
class HandFit:
    """The fitted drive trajectory of one hand.

    Attributes:
        actuator_names: the ``A`` drives.
        angles: ``(T, A)`` drive angles (rad), within the drives' limits.
        commands: ``(T, A)`` the same in the vendor's command units (rad for hands without them).
        joints: ``(T, n)`` the coupled hand's joint angles (rad).
        tip_error: ``(T, 5)`` fingertip distance (m) between the coupled hand and the simulated one.
    """

    actuator_names: list[str]
    angles: np.ndarray
    commands: np.ndarray
    joints: np.ndarray
    tip_error: np.ndarray


def fit_hand(
    hand: Hand,
    cpl: Coupling,
    q: np.ndarray,
    smoothness: float = 0.1,
    iterations: int = 300,
    lr: float = 0.01,
    init: np.ndarray | None = None,
) -> HandFit:
    """Fit the drive angles of ``hand`` to the simulated joint trajectory ``q``.

    Args:
        hand: the simulated hand (its fingertip kinematics).
        cpl: the real hand's coupling.
        q: ``(T, n)`` simulated joint angles (rad).
        smoothness: weight ``w`` of the squared frame-to-frame drive change (rad^2) against the mean squared
            fingertip error (cm^2).
        iterations: optimiser steps.
        lr: Adam step size (rad).
        init: ``(T, A)`` starting drive angles (default: the least-squares projection of ``q``).

    Returns:
        The :class:`HandFit`.
    """
    q_sim = torch.as_tensor(np.asarray(q), dtype=torch.float64)
    target = hand.fingertips(q_sim.float()).double()
    u = cpl.project(q_sim) if init is None else torch.as_tensor(np.asarray(init), dtype=torch.float64)
    if not cpl.is_identity or init is not None:
        lim = torch.as_tensor(cpl.limits, dtype=torch.float64)
        u = u.clone().requires_grad_(True)
        opt = torch.optim.Adam([u], lr=lr)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, iterations, eta_min=lr * 0.02)
        for _ in range(iterations):
            opt.zero_grad()
            tips = hand.fingertips(cpl.joints(u).float()).double()
            loss = (((tips - target) * 100.0) ** 2).sum(-1).mean()
            if smoothness > 0 and len(u) > 1:
                loss = loss + smoothness * ((u[1:] - u[:-1]) ** 2).sum(-1).mean()
            loss.backward()
            opt.step()
            sched.step()
            with torch.no_grad():
                u.copy_(torch.maximum(torch.minimum(u, lim[:, 1]), lim[:, 0]))
        u = u.detach()
    joints = cpl.joints(u)
    err = (hand.fingertips(joints.float()).double() - target).norm(dim=-1)
    angles = u.numpy()
    return HandFit(list(cpl.actuator_names), angles, cpl.commands(angles), joints.numpy(), err.numpy())
