"""``stage=render``: a rollout of a built-in method (default Retarget-Only) to an MP4 and a tracking-error plot, and
a training run's TensorBoard curves to a PNG.

The rollout is the deterministic one of :func:`~maniptrans.eval.rollout.record_rollouts` on one sequence of
``cfg.data`` (retargeted initial states, ``training=False``). By default terminations are held off
(``env.check_after`` large) so that the video shows the whole clip; set ``stage.env.check_after=null`` to end at
the first termination as the evaluation does.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from maniptrans.data.schema import Sequence
from maniptrans.embodiments import Embodiment
from maniptrans.envs.config import evaluation_env_config

log = logging.getLogger(__name__)


def choose_sequence(seqs: list[Sequence], name: str | None, source: str) -> Sequence:
    """Sequence ``name``, or the first with objects (else the first) when ``name`` is None.

    Raises:
        ValueError: no sequences, or no sequence ``name`` (the message lists the available ones).
    """
    if not seqs:
        raise ValueError(f"data '{source}' gave no sequences")
    if name is None:
        return next((s for s in seqs if s.object_names), seqs[0])
    for s in seqs:
        if s.name == name:
            return s
    names = [s.name for s in seqs]
    raise ValueError(f"stage.sequence={name!r}: no such sequence in data '{source}' (available: {names})")


def _camera(value: Any) -> str | int:
    """A camera name, or an id given as text (``"-1"``)."""
    text = str(value)
    return int(text) if text.lstrip("-").isdigit() else text


def record_one(cfg, emb: Embodiment, seq: Sequence):
    """The rollout of ``cfg.stage.method`` on ``seq`` (one env, deterministic)."""
    from maniptrans.envs.reference import retargeted_inits
    from maniptrans.envs.tracking import TrackingEnv
    from maniptrans.eval.evaluate import BASELINES
    from maniptrans.eval.rollout import record_rollouts

    stage = cfg.stage
    if stage.method not in BASELINES:
        raise ValueError(f"stage.method={stage.method!r}: not a built-in method; expected one of {sorted(BASELINES)}")
    task = "residual" if seq.object_names else "imitator"
    env_cfg = evaluation_env_config(stage.env, 1, task=task)
    inits = retargeted_inits(emb, [seq], seq.sides)
    env = TrackingEnv(emb, [seq], env_cfg, cfg.sim, seq.sides, inits, cfg.objects)
    return record_rollouts(env, BASELINES[stage.method](env), stage.method, stage.max_frames, [seq])[0]


def run_render(cfg, run_dir: Path, emb: Embodiment) -> dict[str, Any]:
    """``stage=render`` (module docstring).

    Args:
        cfg: the app config (``cfg.stage`` a ``RenderStageConfig``).
        run_dir: where the outputs go.
        emb: the validated embodiment.

    Returns:
        ``{"video", "tracking_errors", "training_curves", ...}``: the written paths (None where skipped), the
        sequence, frames rendered, seconds taken.
    """
    import time

    from maniptrans.data.loaders import load_data
    from maniptrans.export.plots import plot_tracking_errors, plot_training_curves
    from maniptrans.export.render import RenderingUnavailable
    from maniptrans.export.video import render_rollout

    stage = cfg.stage
    result: dict[str, Any] = {"video": None, "tracking_errors": None, "training_curves": None}
    if stage.rollout:
        seq = choose_sequence(load_data(cfg.data), stage.sequence, cfg.data.name)
        start = time.perf_counter()
        rollout = record_one(cfg, emb, seq)
        result.update(
            sequence=seq.name,
            method=stage.method,
            frames=rollout.num_frames,
            terminated=rollout.terminated,
            rollout_s=round(time.perf_counter() - start, 2),
        )
        result["tracking_errors"] = str(plot_tracking_errors(rollout, run_dir / stage.errors_plot))
        print(f"wrote {result['tracking_errors']}")
        start = time.perf_counter()
        try:
            video = render_rollout(
                rollout,
                emb,
                run_dir / stage.video,
                width=stage.width,
                height=stage.height,
                fps=stage.fps,
                camera=_camera(stage.camera),
                keypoints=stage.keypoints,
                keypoint_offset=stage.keypoint_offset,
                ghost=stage.ghost,
                overlay=stage.overlay,
                sim=OmegaConf.to_object(cfg.sim),
                objects_cfg=OmegaConf.to_object(cfg.objects),
            )
            result["video"] = str(video)
            result["render_s"] = round(time.perf_counter() - start, 2)
            print(f"wrote {video} ({rollout.num_frames} frames, {result['render_s']} s)")
        except RenderingUnavailable as e:
            log.warning("render: video skipped, %s", e)
            result["video_skipped"] = str(e)
    if stage.run_dir:
        tags = list(stage.tags) if stage.tags else None
        result["training_curves"] = str(plot_training_curves(Path(stage.run_dir), run_dir / stage.curves_plot, tags))
        print(f"wrote {result['training_curves']}")
    return result
