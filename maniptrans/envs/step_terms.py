"""A step's terms as one pure tensor function: rewards, terminations, observations and tracking errors.

The environment calls it once per step on the whole batch. It is a few hundred small tensor ops; with
``env.compile`` it goes through ``torch.compile`` (fixed shapes), which fuses them into a few kernels: about 3x
faster on the CPU; on the GPU it should also save hundreds of kernel launches (unmeasured). The first call
compiles (~20 s; later runs load Inductor's cache); where compiling fails (no C++ compiler) it warns once and runs
eagerly.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
from collections.abc import Callable

import torch

from maniptrans.envs.errors import (
    articulation_errors,
    contact_magnitudes,
    object_angles,
    object_distances,
    point_distances,
    tip_distances,
)
from maniptrans.envs.observations import ObsContext
from maniptrans.envs.rewards import RewardContext
from maniptrans.envs.state import CONSTANT_FIELDS, TERM_DTYPE, SimState
from maniptrans.envs.tasks import Task
from maniptrans.envs.terminations import TerminationContext

log = logging.getLogger(__name__)

STATE_FIELDS = tuple(f.name for f in dataclasses.fields(SimState) if f.name != "derived")


def observation_groups(task: Task, s: SimState, next_ref: dict, ctx: ObsContext) -> list[torch.Tensor]:
    """Every observation group of ``task``, ``(N, D_g)`` float32 each (NaN -> 0), in the task's order."""
    return [torch.nan_to_num(fn(s, next_ref, ctx)).float() for fn in task.observations.values()]


class ExpRewards:
    """The ``weight * exp(-decay * error)`` terms of a task (:func:`~maniptrans.envs.rewards.exp_reward`), evaluated
    together: their error columns concatenated, one ``exp``, and a 0/1 matrix that sums each term's columns (its hands
    or objects) into its reward column. About 4 small ops per term fewer than evaluating them one by one.

    Args:
        task: the task; its terms without an error function are left to :func:`reward_terms`.
    """

    def __init__(self, task: Task):
        self.slots: list[int] = []  # index of each exp term among the task's reward entries
        self.errors: list[tuple] = []  # (error function, its other parameters)
        self.term_weights: list[float] = []  # per exp term, from its config entry
        self.term_decays: list[float] = []
        for i, fn in enumerate(task.rewards.values()):
            params = dict(fn.keywords) if isinstance(fn, functools.partial) else {}
            error = getattr(fn.func if isinstance(fn, functools.partial) else fn, "error", None)
            if error is None or "weight" not in params or "decay" not in params:
                continue
            self.term_weights.append(float(params.pop("weight")))
            self.term_decays.append(float(params.pop("decay")))
            self.slots.append(i)
            self.errors.append((error, params))
        self.widths: tuple[int, ...] | None = None  # error columns of each term, once :meth:`prepare` saw them
        self.weight = self.neg_decay = self.sums = None

    def prepare(self, s: SimState, ref: dict, ctx: RewardContext) -> None:
        """Fix the constants for the scene's error widths (its hands, objects): per error column its weight and
        minus its decay ``(C,)``, and the ``(C, E)`` 0/1 column-to-term sum, on the errors' device and dtype. Call it
        eagerly before the terms run under ``torch.compile`` (which then sees fixed tensors); :meth:`__call__` calls
        it when it was not."""
        errors = [error(s, ref, ctx, **params) for error, params in self.errors]
        widths = tuple(e.shape[-1] for e in errors)
        like = {"dtype": errors[0].dtype, "device": errors[0].device}
        term = [j for j, w in enumerate(widths) for _ in range(w)]
        self.weight = torch.tensor([self.term_weights[j] for j in term], **like)
        self.neg_decay = torch.tensor([-self.term_decays[j] for j in term], **like)
        self.sums = torch.tensor([[float(j == k) for k in range(len(widths))] for j in term], **like)
        self.widths = widths

    def __call__(self, s: SimState, ref: dict, ctx: RewardContext) -> torch.Tensor:
        """``(N, E)`` the exp terms' reward columns, in :attr:`slots` order."""
        if self.widths is None:
            self.prepare(s, ref, ctx)
        flat = torch.cat([error(s, ref, ctx, **params) for error, params in self.errors], -1)  # (N, C)
        return (torch.exp(flat * self.neg_decay) * self.weight) @ self.sums


def reward_terms(task: Task, s: SimState, ref: dict, ctx: RewardContext, exp: ExpRewards | None = None) -> torch.Tensor:
    """``(N, T)`` every reward column of ``task``, in :meth:`Task.reward_names` order (NaN -> 0).

    Args:
        task: which terms.
        s: the state.
        ref: the reference at the frame the state should match.
        ctx: the finger groups.
        exp: ``ExpRewards(task)``, to evaluate its exp terms together (the same values); None calls every term.
    """
    batched = {}
    if exp is not None and exp.slots:
        together = exp(s, ref, ctx)
        batched = {slot: together[:, j] for j, slot in enumerate(exp.slots)}
    columns = []
    for i, fn in enumerate(task.rewards.values()):
        if i in batched:
            columns.append(batched[i])
            continue
        out = fn(s, ref, ctx)
        columns.extend(out.values() if isinstance(out, dict) else [out])
    return torch.nan_to_num(torch.stack(columns, -1), nan=0.0)


def tracking_errors(s: SimState, ref: dict, has_objects: bool, has_articulation: bool = False) -> torch.Tensor:
    """``(N, 4)`` float32: mean keypoint and fingertip distance (m; 1 where undefined), mean object position (m)
    and rotation (rad) error (0 without objects); with articulated objects a fifth column, their mean joint error
    (rad or m)."""
    joint = torch.nan_to_num(point_distances(s, ref).mean((-1, -2)), nan=1.0)
    tip = torch.nan_to_num(tip_distances(s, ref).mean((-1, -2)), nan=1.0)
    if has_objects:
        pos, rot = object_distances(s, ref).mean(-1), object_angles(s, ref).mean(-1)
    else:
        pos = rot = torch.zeros_like(joint)
    columns = [joint, tip, pos, rot]
    if has_articulation:
        columns.append(articulation_errors(s, ref).mean(-1))
    return torch.stack(columns, -1).float()


class StepTerms:
    """The terms of a step from the state and the packed reference rows (see :meth:`ReferenceBank.lookup`).

    Args:
        task: which terms run.
        unpack: packed reference rows ``(N, D)`` -> named views.
        reward_ctx: the finger groups (masks, weights, decays).
        group_threshold: ``(G,)`` hand-failure distances (m).
        obs_ctx: observation constants (BPS codes, joint limits; gravity is passed per call).
        has_objects: whether the scene has objects.
        compile: run through ``torch.compile``.
        has_articulation: whether the scene has articulated objects (a fifth error column).
    """

    def __init__(
        self,
        task: Task,
        unpack: Callable[[torch.Tensor], dict[str, torch.Tensor]],
        reward_ctx: RewardContext,
        group_threshold: torch.Tensor,
        obs_ctx: ObsContext,
        has_objects: bool,
        compile: bool = False,
        has_articulation: bool = False,
    ):
        self.task, self.unpack, self.reward_ctx, self.group_threshold = task, unpack, reward_ctx, group_threshold
        self.obs_ctx, self.has_objects, self.has_articulation = obs_ctx, has_objects, has_articulation
        self.exp_rewards = ExpRewards(task)
        self._run = torch.compile(self.compute, dynamic=False) if compile else self.compute
        # the reset envs' rows: their number changes from call to call, so compiled with a symbolic batch size
        self._run_reset = torch.compile(self.compute_reset) if compile else self.compute_reset
        self._compiled = compile

    def compute(
        self,
        fields: tuple[torch.Tensor | None, ...],
        ref_rows: torch.Tensor,
        next_rows: torch.Tensor,
        no_contact: torch.Tensor,
        gravity: torch.Tensor,
        scale: torch.Tensor,
    ) -> tuple[torch.Tensor, torch.Tensor, tuple[torch.Tensor, ...], torch.Tensor, torch.Tensor]:
        """The terms of one step.

        Args:
            fields: the :class:`SimState` fields in :data:`STATE_FIELDS` order.
            ref_rows: ``(N, D)`` packed reference at the frame the state should match.
            next_rows: ``(N, D)`` packed reference at the next frame (what the observation shows).
            no_contact: ``(N, H, 6)`` frames each contact body, then the whole hand, has not touched the objects,
                before this step.
            gravity: ``(N,)`` gravity magnitude per env (m/s^2).
            scale: ``()`` curriculum threshold scale (relative to its final value).

        Returns:
            ``terms`` ``(N, T)``, ``failures`` ``(N, F)`` bool (the task's terminations, in order), the
            observation groups ``(N, D_g)`` float32 (in the task's order), the updated ``no_contact`` and
            ``errors`` ``(N, 4)`` (see :func:`tracking_errors`).
        """
        s = SimState(**dict(zip(STATE_FIELDS, fields, strict=True)))
        ref, next_ref = self.unpack(ref_rows), self.unpack(next_rows)
        terms = reward_terms(self.task, s, ref, self.reward_ctx, self.exp_rewards)
        touching = contact_magnitudes(s) > 1e-6  # (N, H, 5)
        hand = touching.any(-1, keepdim=True)
        if s.hand_contacts is not None:
            hand = hand | (s.hand_contacts > 0)[..., None]  # any body of the hand, palm included
        touching = torch.cat([touching, hand], -1)
        no_contact = torch.where(touching, torch.zeros_like(no_contact), no_contact + 1)
        p = TerminationContext(scale, self.group_threshold, self.reward_ctx.group_mask, no_contact)
        failures = [fn(s, ref, p) for fn in self.task.terminations.values()]
        failures = torch.stack(failures, -1) if failures else torch.zeros(len(ref_rows), 0, dtype=torch.bool)
        ctx = dataclasses.replace(self.obs_ctx, gravity=gravity)
        observations = tuple(observation_groups(self.task, s, next_ref, ctx))
        errors = tracking_errors(s, ref, self.has_objects, self.has_articulation)
        return terms, failures, observations, no_contact, errors

    def compute_reset(
        self, fields: tuple[torch.Tensor | None, ...], ref_rows: torch.Tensor, next_rows: torch.Tensor, gravity
    ) -> tuple[tuple[torch.Tensor, ...], torch.Tensor]:
        """The terms of envs just reset: their observation groups and tracking errors (no rewards or terminations).

        Args:
            fields: the reset envs' :class:`SimState` fields in :data:`STATE_FIELDS` order (``K`` rows).
            ref_rows: ``(K, D)`` packed reference at their start frames.
            next_rows: ``(K, D)`` packed reference at the frames after (what the observation shows).
            gravity: ``(K,)`` gravity magnitude per env (m/s^2).

        Returns:
            The observation groups ``(K, D_g)`` float32 in the task's order and the errors ``(K, 4)`` (see
            :func:`tracking_errors`).
        """
        s = SimState(**dict(zip(STATE_FIELDS, fields, strict=True)))
        ref, next_ref = self.unpack(ref_rows), self.unpack(next_rows)
        ctx = dataclasses.replace(self.obs_ctx, gravity=gravity)
        observations = tuple(observation_groups(self.task, s, next_ref, ctx))
        return observations, tracking_errors(s, ref, self.has_objects, self.has_articulation)

    def reset_terms(self, state: SimState, ref_rows, next_rows, gravity):
        """:meth:`compute_reset` on ``state`` (compiled when asked, for any number of rows from 2: the batch size is
        marked dynamic, so that one graph serves them all; eager for one row and where compiling fails)."""
        fields = tuple(getattr(state, k) for k in STATE_FIELDS)
        args = (fields, ref_rows, next_rows, gravity)
        if self._run_reset == self.compute_reset or len(ref_rows) < 2:
            return self.compute_reset(*args)
        for k, x in zip(STATE_FIELDS, fields, strict=True):
            if x is not None and k not in CONSTANT_FIELDS:
                torch._dynamo.mark_dynamic(x, 0)
        for x in (ref_rows, next_rows, gravity):
            torch._dynamo.mark_dynamic(x, 0)
        try:
            return self._run_reset(*args)
        except Exception as e:  # noqa: BLE001 - as in __call__
            log.warning("torch.compile of the reset terms failed (%s: %s); running them eagerly", type(e).__name__, e)
            self._run_reset = self.compute_reset
            return self._run_reset(*args)

    def __call__(self, state: SimState, ref_rows, next_rows, no_contact, gravity, scale: float):
        """:meth:`compute` on ``state`` (compiled when asked; eager where compiling fails)."""
        if self.exp_rewards.slots and self.exp_rewards.widths is None:  # eagerly, before any compiled call
            self.exp_rewards.prepare(state, self.unpack(ref_rows), self.reward_ctx)
            state.derived.clear()
        args = (
            tuple(getattr(state, k) for k in STATE_FIELDS),
            ref_rows,
            next_rows,
            no_contact,
            gravity,
            torch.tensor(scale, dtype=TERM_DTYPE),
        )
        try:
            return self._run(*args)
        except Exception as e:  # noqa: BLE001 - any compiler failure: fall back to the same function, eagerly
            if not self._compiled:
                raise
            log.warning("torch.compile of the step terms failed (%s: %s); running them eagerly", type(e).__name__, e)
            self._run, self._compiled = self.compute, False
            return self._run(*args)
