"""What the main job leaves behind: deterministic rollouts of each method scored as a Table-1 table, the trained
method's rollouts exported as a DexManipNet dataset, a video and plots."""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from maniptrans.data.schema import Sequence as MotionSequence
from maniptrans.eval.evaluate import ARTICULATION_NOTE, evaluate_policy
from maniptrans.eval.metrics import score, summarize
from maniptrans.eval.table import format_markdown, to_csv, write_text_atomic
from maniptrans.export.dexmanipnet import write_rollouts
from maniptrans.export.render import RenderingUnavailable

log = logging.getLogger(__name__)
OUTPUTS = ("table", "export", "video", "plots")


def write_report(
    methods: dict[str, tuple[Callable[[], Any], Any]],
    seq: MotionSequence,
    embodiment,
    run_dir: Path,
    outputs: Sequence[str] = OUTPUTS,
    objects_cfg=None,
    sim_cfg=None,
    filter_alpha: float | None = 0.4,
) -> dict[str, Any]:
    """Roll out every method on ``seq``, score them, and write the chosen outputs into ``run_dir``.

    Args:
        methods: ``{row name: (env factory, policy)}``; the first is the method whose rollouts are exported and
            rendered, the others are compared with it in the table and the error plot.
        seq: the sequence (names the records' objects and the dataset entry).
        embodiment: the hand.
        run_dir: output folder.
        outputs: any of ``table`` (``table.md``, ``table.csv``), ``export`` (``dexmanipnet/``, the low-pass filtered
            DexManipNet dataset of the first method's rollouts), ``video`` (``rollout.mp4``), ``plots``
            (``tracking_errors.png``, and ``training_curves.png`` when ``run_dir/tensorboard`` exists).
        objects_cfg: object asset settings (for rendering the same convex parts).
        sim_cfg: physics settings of the scene (for rendering).
        filter_alpha: the export's low-pass filter (REFERENCE.md section 10); None exports the raw rollouts.

    Returns:
        ``{"rows": [...], "rows_all_rollouts": [...], "episodes": [...], "table_markdown": str,
        "files": {name: path}}`` (``episodes``: one :func:`episode_record` per rollout).
    """
    unknown = sorted(set(outputs) - set(OUTPUTS))
    if unknown:
        raise ValueError(f"stage.outputs: unknown {unknown}; expected any of {list(OUTPUTS)}")
    rows, rows_all, rollouts, episodes = [], [], {}, []
    for name, (make_env, policy) in methods.items():
        method_rows, method_rollouts = evaluate_policy(make_env, policy, name, sequences=[seq])
        rows += method_rows
        metrics = [score(r) for r in method_rollouts]
        rows_all.append(summarize(metrics, name, successful_only=False))
        episodes += [episode_record(r, m) for r, m in zip(method_rollouts, metrics, strict=True)]
        rollouts[name] = method_rollouts
    articulated = any(o.articulated for rs in rollouts.values() for r in rs for o in r.objects)
    markdown = (
        "Errors over successful rollouts (the paper's convention):\n\n"
        + format_markdown(rows, articulated)
        + "\n\nErrors over all rollouts (frames until termination):\n\n"
        + format_markdown(rows_all, articulated)
        + ("\n" + ARTICULATION_NOTE.rstrip("\n") if articulated else "")
    )
    files: dict[str, str] = {}
    main = next(iter(rollouts))
    if "table" in outputs:
        files["table"] = str(write_text_atomic(run_dir / "table.md", markdown + "\n"))
        all_rows = [{**r, "rollouts_scored": "successful"} for r in rows] + [
            {**r, "rollouts_scored": "all"} for r in rows_all
        ]
        files["table_csv"] = str(write_text_atomic(run_dir / "table.csv", to_csv(all_rows)))
    if "export" in outputs:
        flags = [score(r).success for r in rollouts[main]]
        path = write_rollouts(run_dir / "dexmanipnet", seq.name, rollouts[main], flags, filter_alpha=filter_alpha)
        files["dataset"] = str(path)
    if "video" in outputs:
        from maniptrans.export.video import render_rollout

        try:
            files["video"] = str(
                render_rollout(
                    rollouts[main][0], embodiment, run_dir / "rollout.mp4", sim=sim_cfg, objects_cfg=objects_cfg
                )
            )
        except RenderingUnavailable as e:
            log.warning("video skipped: %s", e)
    if "plots" in outputs:
        from maniptrans.export.plots import plot_tracking_errors, plot_training_curves

        every = [r for name in rollouts for r in rollouts[name]]
        labels = [name for name in rollouts for _ in rollouts[name]]
        files["tracking_errors"] = str(plot_tracking_errors(every, run_dir / "tracking_errors.png", labels=labels))
        if list((run_dir / "tensorboard").glob("events.*")):
            files["training_curves"] = str(
                plot_training_curves(run_dir / "tensorboard", run_dir / "training_curves.png")
            )
    return {
        "rows": rows,
        "rows_all_rollouts": rows_all,
        "episodes": episodes,
        "table_markdown": markdown,
        "files": files,
    }


def episode_record(rollout, m) -> dict:
    """One rollout and its :class:`~maniptrans.eval.metrics.RolloutMetrics` ``m`` as plain values: method, success,
    errors (``E_a`` NaN without an articulated object), frames reached and what ended it (termination name and
    frame; empty when it reached the end)."""
    return {
        "method": rollout.method,
        "sequence": rollout.sequence,
        "bimanual": rollout.bimanual,
        "success": bool(m.success),
        "frames": int(rollout.num_frames),
        "seq_len": int(rollout.seq_len),
        "failure": rollout.failure,
        "failure_frame": int(rollout.num_frames) if rollout.terminated else None,
        **{k: float(getattr(m, k)) for k in ("E_r", "E_t", "E_j", "E_ft", "E_a")},
    }
