"""The evaluation (``stage=evaluate``): deterministic rollouts of each method, scored and tabulated like Table 1.

Methods are built-in baselines (:data:`BASELINES`, e.g. ``retarget_only``), evaluated on every selected sequence,
and trained checkpoints, each evaluated on the sequence its ``meta`` names with the environment settings it was
trained with (``training=False``). With ``noise_sigma > 0`` the methods see the reference hand keypoints plus
Gaussian noise (the robustness study); the errors are then measured against the clean reference unless
``score_clean`` is off.
"""

from __future__ import annotations

import logging
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf
from tqdm import tqdm

from maniptrans.config import DATA_SCHEMAS, TIPS, DataConfig, ObjectsConfig, SimConfig
from maniptrans.data.preprocess import add_keypoint_noise
from maniptrans.data.schema import Sequence
from maniptrans.embodiments import Embodiment
from maniptrans.envs.config import evaluation_env_config, upgrade_env_config
from maniptrans.envs.reference import retargeted_inits
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.eval.metrics import PAPER_CRITERIA, RolloutMetrics, SuccessCriteria, score, summarize
from maniptrans.eval.rollout import Rollout, record_rollouts
from maniptrans.eval.table import format_markdown, to_csv, write_text_atomic
from maniptrans.retarget.sequence import settings_from_block

log = logging.getLogger(__name__)

#: printed under the tables when a rollout had an articulated object
ARTICULATION_NOTE = (
    "\nE_a: the articulated part's joint error, deg for a hinge and cm for a slide (success needs E_a < "
    f"{PAPER_CRITERIA.max_articulation_deg:g} deg or {PAPER_CRITERIA.max_articulation_cm:g} cm); '-': none of the "
    "rollouts averaged has an articulated object.\n"
)

#: built-in methods: ``env -> policy`` (``td -> td`` writing ``"action"``)
BASELINES: dict[str, Callable[[TrackingEnv], Any]] = {"retarget_only": RetargetOnlyPolicy}


@dataclass
class EnvSettings:
    """What an evaluation env is built from (typed configs or plain dataclasses)."""

    env: Any  # EnvConfig
    sim: Any  # SimConfig
    objects: Any  # ObjectsConfig
    retarget: Any = None  # RetargetSettings of the reference (None: the embodiment's own)


def noisy(seq: Sequence, sigma: float, seed: int) -> Sequence:
    """``seq`` with ``N(0, sigma^2)`` (m) on its hand keypoints, seeded by ``seed`` and the sequence name (the same
    noise for a sequence whatever else is evaluated)."""
    if sigma <= 0:
        return seq
    gen = torch.Generator().manual_seed(int(seed) + zlib.crc32(seq.name.encode()))
    return add_keypoint_noise(seq, sigma, gen)


def with_reference(rollout: Rollout, seq: Sequence, embodiment: Embodiment) -> Rollout:
    """``rollout`` with its hand references (keypoints, fingertips, human keypoints) taken from ``seq`` instead
    (e.g. the clean sequence of a rollout run on noisy keypoints); objects are unchanged."""
    for side, h in rollout.hands.items():
        joints = seq.hands[side].joints[rollout.start_frame : rollout.start_frame + rollout.num_frames].double().numpy()
        kp = embodiment.hand(side).keypoint_points[0].numpy()
        h.human_keypoints, h.ref_keypoints, h.ref_tips = joints, joints[:, kp], joints[:, TIPS]
    return rollout


def group_sequences(seqs: list[Sequence]) -> list[list[Sequence]]:
    """Sequences that can share one env (same hands, object names and meshes, and the same part and joint of each
    articulated object), in first-seen order."""
    groups: dict[tuple, list[Sequence]] = {}
    for s in seqs:
        objects = tuple(
            (n, s.objects[n].mesh_path, s.objects[n].part_mesh_path or "", s.objects[n].joint or "")
            for n in s.object_names
        )
        key = (tuple(s.sides), objects)
        groups.setdefault(key, []).append(s)
    return list(groups.values())


def evaluate_policy(
    env_factory: Callable[[], TrackingEnv],
    policy,
    method: str,
    sequences: list[Sequence] | None = None,
    max_frames: int | None = None,
    criteria: SuccessCriteria = PAPER_CRITERIA,
) -> tuple[list[dict], list[Rollout]]:
    """Deterministic rollouts of ``policy`` in a fresh ``training=False`` env, scored: one row of Table 1.

    Args:
        env_factory: ``() -> TrackingEnv`` with ``training=False`` (env ``i`` plays sequence ``i % S``).
        policy: a TorchRL actor (or a baseline) writing ``"action"``.
        method: the row name.
        sequences: the env's sequences in bank order (object mesh paths and descriptions of the records).
        max_frames: at most this many frames per rollout.
        criteria: success thresholds.

    Returns:
        ``([row], rollouts)``: the summary row (see :func:`~maniptrans.eval.metrics.summarize`; print it with
        :func:`~maniptrans.eval.table.format_markdown`) and the records.
    """
    rollouts = record_rollouts(env_factory(), policy, method, max_frames, sequences)
    return [summarize([score(r, criteria) for r in rollouts], method)], rollouts


class Evaluation:
    """Runs methods over sequences and collects rollouts and their metrics.

    Args:
        embodiment: the hand.
        settings: env, sim and object settings of the baselines' envs.
        noise_sigma: keypoint noise (m) of the robustness study; 0 for none.
        noise_seed: seed of that noise.
        score_clean: measure errors against the clean reference when noise is on.
        max_frames: at most this many frames per rollout.
        criteria: success thresholds.
    """

    def __init__(
        self,
        embodiment: Embodiment,
        settings: EnvSettings,
        noise_sigma: float = 0.0,
        noise_seed: int = 0,
        score_clean: bool = True,
        max_frames: int | None = None,
        criteria: SuccessCriteria = PAPER_CRITERIA,
    ):
        self.emb, self.settings = embodiment, settings
        self.noise_sigma, self.noise_seed, self.score_clean = float(noise_sigma), int(noise_seed), score_clean
        self.max_frames, self.criteria = max_frames, criteria
        self.rollouts: list[Rollout] = []
        self.metrics: list[RolloutMetrics] = []

    def _env(self, seqs: list[Sequence], settings: EnvSettings, task: str | None) -> TrackingEnv:
        sides = seqs[0].sides
        env_cfg = evaluation_env_config(settings.env, len(seqs), **({} if task is None else {"task": task}))
        return TrackingEnv(
            self.emb,
            seqs,
            env_cfg,
            settings.sim,
            sides,
            retargeted_inits(self.emb, seqs, sides, settings.retarget),
            settings.objects,
        )

    def run(self, clean: list[Sequence], method: str, make_policy, settings: EnvSettings | None = None) -> None:
        """Roll out ``make_policy(env)`` on sequences ``clean`` (that can share an env) and score the rollouts.

        Args:
            clean: the sequences, without noise.
            method: the name of the rows.
            make_policy: ``env -> policy``.
            settings: env settings (default: the baselines'); the task follows the sequences (``env.task`` with
                objects, ``imitator`` without) unless given by ``settings.env.task`` for a checkpoint.
        """
        seqs = [noisy(s, self.noise_sigma, self.noise_seed) for s in clean]
        task = None if settings is not None else ("imitator" if not seqs[0].object_names else None)
        env = self._env(seqs, settings or self.settings, task)
        rollouts = record_rollouts(env, make_policy(env), method, self.max_frames, seqs)
        if self.noise_sigma > 0 and self.score_clean:
            rollouts = [with_reference(r, c, self.emb) for r, c in zip(rollouts, clean, strict=True)]
        self.rollouts.extend(rollouts)
        self.metrics.extend(score(r, self.criteria) for r in rollouts)

    def rows(self, successful_only: bool = True) -> list[dict]:
        """One summary row per method, in the order the methods ran."""
        methods = list(dict.fromkeys(m.method for m in self.metrics))
        return [
            summarize([m for m in self.metrics if m.method == k], k, successful_only=successful_only) for k in methods
        ]


# --------------------------------------------------------------------------------------------- the stage
def _checkpoint_settings(ck: dict, default: EnvSettings) -> EnvSettings:
    """The env, sim, object and retargeting settings a checkpoint was trained with (``default`` where it has no
    config), with the env task its meta names (``env_task``); the simulation backend and its threads are the
    evaluation's. The retargeting is the run's (its ``embodiment.retarget`` block, e.g. a coupling or clearance
    weight): the policy was trained on those references and their joint targets."""
    conf = ck.get("config") or {}
    task = ck["meta"].get("env_task")  # the task node (older checkpoints: the task's name)
    env = (conf.get("stage") or {}).get("env")
    if env is None:
        env = OmegaConf.create(default.env)
        if task:
            env.task = task
    else:
        env = dict(env, task=task) if task else dict(env)
        env = OmegaConf.create(upgrade_env_config(env))
    run_on = {"backend": default.sim.backend, "threads": default.sim.threads}
    sim = OmegaConf.merge(OmegaConf.structured(SimConfig), conf.get("sim", default.sim), run_on)
    objects = OmegaConf.merge(OmegaConf.structured(ObjectsConfig), conf.get("objects", default.objects))
    block = (conf.get("embodiment") or {}).get("retarget")
    retarget = default.retarget if block is None else settings_from_block(block)
    return EnvSettings(env, sim, objects, retarget)


def _find_sequence(name: str, pool: dict[str, Sequence], ck: dict, path: Path) -> Sequence:
    """Sequence ``name`` from the evaluated data, else from the data the checkpoint was trained on."""
    if name in pool:
        return pool[name]
    from maniptrans.data.loaders import load_data

    data = (ck.get("config") or {}).get("data")
    if data is not None and (data.get("name") in DATA_SCHEMAS or data.get("loader")):
        schema = DATA_SCHEMAS.get(data.get("name"), DataConfig)  # a source of the user's: the common fields
        for s in load_data(OmegaConf.merge(OmegaConf.structured(schema), data)):
            if s.name == name:
                return s
    raise ValueError(
        f"{path}: its sequence '{name}' is neither in the evaluated data (sequences {sorted(pool)}) nor in the data "
        "it was trained on; point data=... at the data holding it"
    )


def checkpoint_jobs(stage, emb: Embodiment, pool: dict[str, Sequence], default: EnvSettings):
    """``(method, [sequence], make_policy, settings)`` per checkpoint in ``stage.checkpoints``."""
    from maniptrans.rl.checkpoint import load_checkpoint
    from maniptrans.rl.loading import load_policy, method_name, resolve_checkpoints

    spec = OmegaConf.to_container(stage.checkpoints) if OmegaConf.is_config(stage.checkpoints) else stage.checkpoints
    if isinstance(spec, dict):
        named = [(name, p) for name, paths in spec.items() for p in ([paths] if isinstance(paths, str) else paths)]
    elif isinstance(spec, list | tuple):
        named = [(None, p) for p in spec]
    else:
        raise ValueError(f"stage.checkpoints: expected a list of paths or {{method: [paths]}}, got {spec!r}")
    jobs = []
    for name, p in named:
        for path in resolve_checkpoints(p):
            ck = load_checkpoint(path)
            meta = ck["meta"]
            if meta.get("embodiment") != emb.name:
                raise ValueError(
                    f"{path}: a policy for '{meta.get('embodiment')}'; "
                    f"evaluate it with embodiment={meta.get('embodiment')}"
                )
            if meta.get("task") != "residual":
                raise ValueError(f"{path}: a '{meta.get('task')}' checkpoint; stage=evaluate takes residual ones")
            if not meta.get("sequence"):
                raise ValueError(f"{path}: meta names no sequence to evaluate on")
            seq = _find_sequence(meta["sequence"], pool, ck, path)
            jobs.append(
                (
                    name or method_name(meta),
                    [seq],
                    lambda env, path=path: load_policy(path, env),
                    _checkpoint_settings(ck, default),
                )
            )
    return jobs


def select_sequences(seqs: list[Sequence], names: list[str], hand_only: bool) -> list[Sequence]:
    """Sequences named in ``names`` (all when empty); without names, hand-only ones only when ``hand_only``."""
    if names:
        by_name = {s.name: s for s in seqs}
        missing = [n for n in names if n not in by_name]
        if missing:
            raise ValueError(f"stage.sequences: {missing} not in the data (available: {sorted(by_name)})")
        return [by_name[n] for n in names]
    return [s for s in seqs if s.object_names or hand_only]


def run_evaluation(cfg, run_dir: Path, emb: Embodiment) -> dict[str, Any]:
    """``stage=evaluate``: every method on its sequences; writes ``table.md``, ``table.csv`` and ``rollouts.csv``.

    Args:
        cfg: the app config (``cfg.stage`` an ``EvaluateStageConfig``).
        run_dir: where the tables go.
        emb: the embodiment.

    Returns:
        ``{"table": rows, "table_all_rollouts": rows, "rollouts": per-rollout metrics, "files": {...}}``.
    """
    from maniptrans.data.loaders import load_data

    stage = cfg.stage
    unknown = [m for m in stage.methods if m not in BASELINES]
    if unknown:
        raise ValueError(f"stage.methods: unknown {unknown}; built-in methods are {sorted(BASELINES)}")
    all_seqs = load_data(cfg.data)
    seqs = select_sequences(all_seqs, list(stage.sequences), stage.hand_only)
    settings = EnvSettings(stage.env, cfg.sim, cfg.objects)
    ev = Evaluation(emb, settings, stage.noise_sigma, stage.noise_seed, stage.score_clean, stage.max_frames)
    jobs = [(m, group, BASELINES[m], None) for m in stage.methods for group in group_sequences(seqs)]
    jobs += checkpoint_jobs(stage, emb, {s.name: s for s in all_seqs}, settings)
    if not jobs:
        raise ValueError(
            f"nothing to evaluate: no sequences selected from data '{cfg.data.name}' and no stage.checkpoints"
        )
    bar = tqdm(jobs, unit="job", disable=not cfg.logger.progress, dynamic_ncols=True)
    for method, group, make_policy, job_settings in bar:
        bar.set_description(f"{method} on {', '.join(s.name for s in group)}")
        ev.run(group, method, make_policy, job_settings)
    bar.close()
    rows, rows_all = ev.rows(True), ev.rows(False)
    per_rollout = [m.as_row() for m in ev.metrics]
    noise = f", keypoint noise sigma {stage.noise_sigma * 100:.2f} cm" if stage.noise_sigma > 0 else ""
    articulated = any(m.articulated for m in ev.metrics)  # the E_a column (rigid-only tables: as before)
    md = (
        f"# Evaluation ({emb.name}{noise})\n\n"
        "Errors averaged over successful rollouts (the paper's convention):\n\n"
        f"{format_markdown(rows, articulated)}\n\n"
        "Errors averaged over all rollouts (frames until termination):\n\n"
        f"{format_markdown(rows_all, articulated)}\n" + (ARTICULATION_NOTE if articulated else "")
    )
    files = {
        "table_md": str(write_text_atomic(run_dir / "table.md", md)),
        "table_csv": str(write_text_atomic(run_dir / "table.csv", to_csv(rows))),
        "rollouts_csv": str(write_text_atomic(run_dir / "rollouts.csv", to_csv(per_rollout))),
    }
    print(md)
    print(f"wrote {files['table_md']}, {files['table_csv']}, {files['rollouts_csv']}")
    return {
        "embodiment": emb.name,
        "noise_sigma": float(stage.noise_sigma),
        "table": [_jsonable(r) for r in rows],
        "table_all_rollouts": [_jsonable(r) for r in rows_all],
        "rollouts": [_jsonable(r) for r in per_rollout],
        "files": files,
    }


def _jsonable(row: dict) -> dict:
    """NaN -> None (JSON has no NaN), numpy scalars -> Python."""
    out = {}
    for k, v in row.items():
        if isinstance(v, np.generic):
            v = v.item()
        out[k] = None if isinstance(v, float) and np.isnan(v) else v
    return out
