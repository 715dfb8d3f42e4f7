"""``stage=export``: roll out a policy on sequences and write them as a DexManipNet dataset, resumably.

The policy is a built-in method (``stage.method``, e.g. ``retarget_only``: no checkpoint needed) or a trained
residual checkpoint (``stage.checkpoint``: a ``.pt``, a run dir whose ``result.json`` names it, a sweep dir or a
glob), each rolled out on the sequence it was trained on with the settings it was trained with. Rollouts are the
deterministic ones of :func:`~maniptrans.eval.rollout.record_rollouts` (one per sequence, from frame 0); success is
:func:`~maniptrans.eval.metrics.score` on the unfiltered rollout, before the optional low-pass filter is applied to
the published arrays. Sequences the output's manifest lists as complete are skipped unless ``stage.overwrite``.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf
from tqdm import tqdm

from maniptrans.embodiments import Embodiment
from maniptrans.eval.evaluate import BASELINES, EnvSettings, Evaluation, group_sequences, select_sequences
from maniptrans.eval.metrics import RolloutMetrics
from maniptrans.export.dexmanipnet import sequence_dir_name, write_rollouts
from maniptrans.export.manifest import completed, remove_stale_temp

log = logging.getLogger(__name__)


def _rollout_metrics(m: RolloutMetrics) -> dict[str, Any]:
    """Scalars of a rollout's metrics for ``seq_info.json`` (NaN as null)."""
    keys = ("E_r", "E_t", "E_j", "E_ft", "E_a", "success", "terminated", "frames")
    return {k: None if isinstance(v, float) and math.isnan(v) else v for k, v in ((k, getattr(m, k)) for k in keys)}


def _jobs(cfg, emb: Embodiment, settings: EnvSettings) -> list[tuple]:
    """``(method, [sequences], make_policy, settings or None)`` for the stage's policy source."""
    from maniptrans.data.loaders import load_data

    stage = cfg.stage
    seqs = load_data(cfg.data)
    if stage.checkpoint:
        # the evaluation's resolution of checkpoints (sequence, training settings, method name), shared so that
        # export and evaluate roll a checkpoint out the same way
        from maniptrans.eval.evaluate import checkpoint_jobs

        spec = OmegaConf.create({"checkpoints": [str(stage.checkpoint)]})
        return checkpoint_jobs(spec, emb, {s.name: s for s in seqs}, settings)
    if stage.method not in BASELINES:
        raise ValueError(
            f"stage.method={stage.method!r}: not a built-in method ({sorted(BASELINES)}); "
            "give a trained policy with stage.checkpoint=<.pt file or run dir>"
        )
    chosen = select_sequences(seqs, list(stage.sequences), stage.hand_only)
    return [(stage.method, group, BASELINES[stage.method], None) for group in group_sequences(chosen)]


def run_export(cfg, run_dir: Path, emb: Embodiment) -> dict[str, Any]:
    """``stage=export`` (module docstring): writes ``<output_dir>/sequences/<id>_<tag>/`` and the manifest.

    Args:
        cfg: the app config (``cfg.stage`` an ``ExportStageConfig``).
        run_dir: the run directory (``stage.output_dir`` is relative to it unless absolute).
        emb: the embodiment.

    Returns:
        ``{"output_dir", "method", "filter_alpha", "sequences": {folder: {...}}, "successful", "failed",
        "written", "skipped"}``.
    """
    stage = cfg.stage
    out = Path(stage.output_dir)
    out = out if out.is_absolute() else run_dir / out
    out.mkdir(parents=True, exist_ok=True)
    for p in remove_stale_temp(out):
        log.info("export: removed %s left by an earlier run", p)
    settings = EnvSettings(stage.env, cfg.sim, cfg.objects)
    jobs = _jobs(cfg, emb, settings)
    if not jobs:
        raise ValueError(f"stage=export: no sequences selected from data '{cfg.data.name}'")

    done = {} if stage.overwrite else completed(out)
    summary: dict[str, dict[str, Any]] = {}
    pending = []
    for method, group, make_policy, job_settings in jobs:
        todo = []
        for s in group:
            folder = sequence_dir_name(s.name, s.sides)
            if folder in done:
                summary[folder] = {**done[folder], "status": "skipped"}
            else:
                todo.append(s)
        if todo:
            pending.append((method, todo, make_policy, job_settings))

    bar = tqdm(total=sum(len(g) for _, g, _, _ in pending), unit="seq", disable=not cfg.logger.progress)
    for method, group, make_policy, job_settings in pending:
        bar.set_description(f"{method} on {', '.join(s.name for s in group)}")
        ev = Evaluation(emb, settings, max_frames=stage.max_frames)
        ev.run(group, method, make_policy, job_settings)
        for seq, rollout, metrics in zip(group, ev.rollouts, ev.metrics, strict=True):
            extra = {"source": seq.source, "rollout_metrics": [_rollout_metrics(metrics)]}
            folder = write_rollouts(out, seq.name, [rollout], [metrics.success], stage.filter_alpha, extra)
            summary[folder.name] = {
                "sequence": seq.name,
                "method": method,
                "successful": int(metrics.success),
                "failed": int(not metrics.success),
                "frames": rollout.num_frames,
                "status": "written",
            }
            bar.update(1)
    bar.close()

    print(f"DexManipNet export ({emb.name}) -> {out}")
    for folder, s in sorted(summary.items()):
        print(
            f"  {folder:<32} {s['method']:<16} successful {s['successful']}  failed {s['failed']}  "
            f"frames {s['frames']:>4}  {s['status']}"
        )
    written = sum(s["status"] == "written" for s in summary.values())
    print(f"  {written} written, {len(summary) - written} already complete (skipped)")
    return {
        "output_dir": str(out),
        "embodiment": emb.name,
        "filter_alpha": stage.filter_alpha,
        "sequences": summary,
        "successful": sum(s["successful"] for s in summary.values()),
        "failed": sum(s["failed"] for s in summary.values()),
        "written": written,
        "skipped": len(summary) - written,
    }
