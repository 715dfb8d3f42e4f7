"""PNG plots: training curves from TensorBoard logs, and per-frame tracking errors of rollouts.

Matplotlib with the Agg backend (no display). Figures have a fixed pixel size (``panel`` pixels per subplot at
100 dpi, no tight bounding box), written to a temporary name and renamed.
"""

from __future__ import annotations

import fnmatch
import logging
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from maniptrans.atomic import temp_path
from maniptrans.eval.metrics import ARTICULATION_UNITS, articulation_scale
from maniptrans.eval.rollout import Rollout
from maniptrans.export.frame_errors import SUCCESS_THRESHOLDS, UNITS, frame_errors

DPI = 100
#: Tag groups in the order they are drawn (``maniptrans/rl/train.py`` writes these); others follow, sorted.
TAG_ORDER = ("train/", "eval/", "reward_terms/", "curriculum/", "perf/")
TRAIN_FIRST = ("train/reward", "train/reached_end_rate", "train/E_ft_cm", "train/E_j_cm", "train/episode_frames")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG atomically and close it."""
    plt = _pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path, keep_suffix=True)
    try:
        fig.savefig(tmp, format="png", dpi=DPI)
        tmp.replace(path)
    finally:
        plt.close(fig)
        tmp.unlink(missing_ok=True)
    return path


def _grid(n: int, ncols: int, panel: tuple[int, int]):
    plt = _pyplot()
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(ncols * panel[0] / DPI, nrows * panel[1] / DPI), dpi=DPI, squeeze=False
    )
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def read_scalars(tensorboard_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every scalar series of a TensorBoard log folder.

    Args:
        tensorboard_dir: the folder holding ``events.out.tfevents.*`` files (a run's ``tensorboard/``); a run
            folder with a ``tensorboard/`` inside is accepted too.

    Returns:
        ``{tag: (steps (K,), values (K,))}``, sorted by step (the training loop logs frames as the step).

    Raises:
        FileNotFoundError: no event files in the folder (the message names it).
    """
    from tensorboard.backend.event_processing.event_accumulator import SCALARS, EventAccumulator

    d = Path(tensorboard_dir)
    if not any(d.glob("events.out.tfevents.*")) and any((d / "tensorboard").glob("events.out.tfevents.*")):
        d = d / "tensorboard"
    if not any(d.glob("events.out.tfevents.*")):
        raise FileNotFoundError(f"{tensorboard_dir}: no TensorBoard event files (events.out.tfevents.*)")
    acc = EventAccumulator(str(d), size_guidance={SCALARS: 0})  # 0: keep every point
    tb_log = logging.getLogger("tensorboard")
    level = tb_log.level
    tb_log.setLevel(max(level, logging.WARNING))  # it logs each file it reads at INFO
    try:
        acc.Reload()
    finally:
        tb_log.setLevel(level)
    out = {}
    for tag in acc.Tags()[SCALARS]:
        events = acc.Scalars(tag)
        steps = np.array([e.step for e in events], dtype=np.int64)
        values = np.array([e.value for e in events], dtype=np.float64)
        order = np.argsort(steps, kind="stable")
        out[tag] = (steps[order], values[order])
    return out


def _ordered(tags: list[str]) -> list[str]:
    def key(tag: str):
        group = next((i for i, p in enumerate(TAG_ORDER) if tag.startswith(p)), len(TAG_ORDER))
        first = TRAIN_FIRST.index(tag) if tag in TRAIN_FIRST else len(TRAIN_FIRST)
        return group, first, tag

    return sorted(tags, key=key)


def select_tags(available: Sequence[str], tags: Sequence[str] | None) -> list[str]:
    """The tags to draw: all (in :data:`TAG_ORDER`), or those matching ``tags`` (names or ``fnmatch`` patterns).

    Raises:
        KeyError: a name or pattern matches nothing (the message lists the available tags).
    """
    if tags is None:
        return _ordered(list(available))
    chosen: list[str] = []
    for pattern in tags:
        hits = [t for t in _ordered(list(available)) if fnmatch.fnmatchcase(t, pattern)]
        if not hits:
            raise KeyError(f"tag {pattern!r} is not in the log; available: {sorted(available)}")
        chosen += [t for t in hits if t not in chosen]
    return chosen


def plot_training_curves(
    tensorboard_dir: str | Path,
    path: str | Path,
    tags: Sequence[str] | None = None,
    *,
    ncols: int = 4,
    panel: tuple[int, int] = (320, 240),
    title: str | None = None,
) -> Path:
    """A grid of training curves from a TensorBoard log, x = frames.

    Args:
        tensorboard_dir: a run's ``tensorboard/`` folder (or the run folder).
        path: output ``.png``.
        tags: scalar tags or ``fnmatch`` patterns (``"train/*"``); default every scalar, grouped as
            :data:`TAG_ORDER`.
        ncols: subplots per row.
        panel: pixels per subplot ``(width, height)``; the image is ``(ncols * w, nrows * h)`` pixels.
        title: figure title (default: the run folder's name).

    Returns:
        The written path.

    Raises:
        FileNotFoundError: no event files.
        KeyError: a requested tag is missing.
        ValueError: the log has no scalars.
    """
    series = read_scalars(tensorboard_dir)
    if not series:
        raise ValueError(f"{tensorboard_dir}: the TensorBoard log holds no scalars")
    chosen = select_tags(list(series), tags)
    fig, axes = _grid(len(chosen), ncols, panel)
    for ax, tag in zip(axes, chosen, strict=True):
        steps, values = series[tag]
        ax.plot(steps, values, lw=1.2, marker="." if len(steps) < 30 else None)
        ax.set_title(tag, fontsize=9)
        ax.set_xlabel("frames", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4))
        ax.xaxis.get_offset_text().set_fontsize(7)
        ax.grid(alpha=0.3)
    d = Path(tensorboard_dir).resolve()
    fig.suptitle(title if title is not None else (d.parent.name if d.name == "tensorboard" else d.name), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return _save(fig, path)


def _label(r: Rollout, rollouts: Sequence[Rollout]) -> str:
    one_seq = len({x.sequence for x in rollouts}) == 1
    label = r.method if one_seq else f"{r.sequence} ({r.method})"
    return label + (" [terminated]" if r.terminated else "")


def plot_tracking_errors(
    rollouts: Rollout | Sequence[Rollout],
    path: str | Path,
    *,
    labels: Sequence[str] | None = None,
    panel: tuple[int, int] = (400, 280),
    title: str | None = None,
) -> Path:
    """Per-frame tracking errors of one or more rollouts, with the success thresholds as dashed lines.

    Panels: object position error E_t (cm) and rotation error E_r (deg) when any rollout has objects, then
    keypoint error E_j (cm) and fingertip error E_ft (cm) (definitions: :func:`frame_errors`; thresholds:
    REFERENCE.md section 9, 3 cm, 30 deg, 8 cm, 6 cm), and when any rollout has an articulated object a last panel
    of its part's joint value, simulated (solid) and reference (dashed, the same colour), in deg for a hinge and cm
    for a slide. x = the rollout's frame (control steps; frame 0 is the reset). Each rollout is one line; a
    terminated one ends with a cross.

    Args:
        rollouts: a rollout or a list of them.
        path: output ``.png``.
        labels: one legend entry per rollout (default: method, with the sequence when they differ).
        panel: pixels per subplot; the grid has two columns.
        title: figure title (default: the sequence names).

    Returns:
        The written path.

    Raises:
        ValueError: no rollouts, or ``labels`` of the wrong length.
    """
    rollouts = [rollouts] if isinstance(rollouts, Rollout) else list(rollouts)
    if not rollouts:
        raise ValueError("plot_tracking_errors: no rollouts")
    if labels is not None and len(labels) != len(rollouts):
        raise ValueError(f"plot_tracking_errors: {len(labels)} labels for {len(rollouts)} rollouts")
    errors = [frame_errors(r) for r in rollouts]
    keys = (["E_t", "E_r"] if any("E_t" in e for e in errors) else []) + ["E_j", "E_ft"]
    articulated = any(o.articulated for r in rollouts for o in r.objects)
    fig, axes = _grid(len(keys) + articulated, 2, panel)
    names = {"E_t": "object position", "E_r": "object rotation", "E_j": "keypoints", "E_ft": "fingertips"}
    if articulated:
        _articulation_panel(axes[-1], rollouts, labels)
    for ax, key in zip(axes[: len(keys)], keys, strict=True):
        for k, (r, e) in enumerate(zip(rollouts, errors, strict=True)):
            if key not in e:
                continue
            y = e[key]
            (line,) = ax.plot(np.arange(len(y)), y, lw=1.3, label=labels[k] if labels else _label(r, rollouts))
            if r.terminated and len(y):
                ax.plot([len(y) - 1], [y[-1]], "x", color=line.get_color(), ms=7)
        ax.axhline(SUCCESS_THRESHOLDS[key], ls="--", color="0.35", lw=1.0, label="success threshold")
        ax.set_title(f"{key}: {names[key]} ({UNITS[key]})", fontsize=9)
        ax.set_xlabel("frame", fontsize=8)
        ax.set_ylabel(UNITS[key], fontsize=8)
        ax.set_ylim(bottom=0)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper left")
    seqs = sorted({r.sequence for r in rollouts})
    fig.suptitle(title if title is not None else f"tracking errors: {', '.join(seqs)}", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return _save(fig, path)


def _articulation_panel(ax, rollouts: list[Rollout], labels: Sequence[str] | None) -> None:
    """Joint value of every articulated object of every rollout over its frames: simulated solid, reference dashed
    (deg for a hinge, cm for a slide)."""
    units, reference_labelled = set(), False
    for k, r in enumerate(rollouts):
        arts = [o for o in r.objects if o.articulated]
        for o in arts:
            scale = articulation_scale(o.joint_type)
            units.add(ARTICULATION_UNITS[o.joint_type])
            label = labels[k] if labels else _label(r, rollouts)
            label += f" {o.name}" if len(arts) > 1 else ""
            x = np.arange(len(o.articulation))
            (line,) = ax.plot(x, scale * np.asarray(o.articulation), lw=1.3, label=label)
            ax.plot(
                x,
                scale * np.asarray(o.ref_articulation),
                ls="--",
                lw=1.0,
                color=line.get_color(),
                label=None if reference_labelled else "reference",
            )
            reference_labelled = True
            if r.terminated and len(x):
                ax.plot([x[-1]], [scale * o.articulation[-1]], "x", color=line.get_color(), ms=7)
    unit = "/".join(sorted(units, reverse=True))  # deg, cm or deg/cm
    ax.set_title(f"articulation: joint value, simulated vs reference ({unit})", fontsize=9)
    ax.set_xlabel("frame", fontsize=8)
    ax.set_ylabel(unit, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def plot_error_cdf(
    errors: dict[str, Sequence[float]], path: str | Path, *, panel: tuple[int, int] = (400, 280)
) -> Path:
    """Cumulative distributions of per-sequence tracking errors, with the success thresholds as dashed lines.

    Args:
        errors: ``{"E_r": [...], "E_t": [...], "E_j": [...], "E_ft": [...]}``, one value per sequence (deg or
            cm; NaN values are left out); keys with no values are drawn empty.
        path: output ``.png``.
        panel: pixels per subplot (two columns).

    Returns:
        The written path.
    """
    keys = [k for k in ("E_t", "E_r", "E_j", "E_ft") if k in errors]
    fig, axes = _grid(len(keys), 2, panel)
    for ax, key in zip(axes, keys, strict=True):
        x = np.sort([v for v in errors[key] if v is not None and np.isfinite(v)])
        if len(x):
            share = np.arange(1, len(x) + 1) / len(x)
            ax.step(np.r_[x[0], x], np.r_[0.0, share], where="post", lw=1.5)
        ax.axvline(SUCCESS_THRESHOLDS[key], ls="--", color="0.35", lw=1.0, label="success threshold")
        ax.set_title(f"{key} ({UNITS[key]}), {len(x)} sequences", fontsize=9)
        ax.set_xlabel(UNITS[key], fontsize=8)
        ax.set_ylabel("share of sequences", fontsize=8)
        ax.set_ylim(0, 1.02)
        ax.set_xlim(left=0)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower right")
    fig.suptitle("per-sequence tracking errors (all frames until termination)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return _save(fig, path)


def plot_success_by_category(
    rates: dict[str, dict[str, float]], counts: dict[str, int], path: str | Path, *, size: tuple[int, int] = (640, 320)
) -> Path:
    """Grouped bars of success rate (%) per category and method.

    Args:
        rates: ``{method: {category: SR in %}}``.
        counts: ``{category: sequences scored}`` (printed under each group).
        path: output ``.png``.
        size: figure pixels.

    Returns:
        The written path.
    """
    plt = _pyplot()
    categories = list(counts)
    fig, ax = plt.subplots(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    width = 0.8 / max(len(rates), 1)
    for i, (method, by_cat) in enumerate(rates.items()):
        x = np.arange(len(categories)) + (i - (len(rates) - 1) / 2) * width
        values = [by_cat.get(c, 0.0) for c in categories]
        bars = ax.bar(x, values, width, label=method)
        ax.bar_label(bars, labels=[f"{v:.0f}%" for v in values], fontsize=7, padding=2)
    ax.set_xticks(np.arange(len(categories)), [f"{c}\n({counts[c]} seq)" for c in categories], fontsize=8)
    ax.set_ylabel("success rate (%)", fontsize=8)
    ax.set_ylim(0, 100)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7)
    ax.set_title("success rate by category (Table 1 criteria)", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def plot_replay_errors(
    path: str | Path,
    times: np.ndarray,
    replay_e_t: np.ndarray,
    floating_e_t: np.ndarray,
    ik: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    fit: dict[str, np.ndarray],
) -> Path:
    """``stage=deploy``'s per-frame errors as one PNG of three panels.

    Args:
        path: the PNG.
        times: ``(T,)`` s of the rollout frames.
        replay_e_t: ``(T,)`` object position error (cm) of the arm replay.
        floating_e_t: ``(T,)`` the same of the floating-hand rollout.
        ik: side tag -> ``(ticks (K,) s, position error (K,) m, rotation error (K,) deg)`` of the arm IK.
        fit: side tag -> ``(T,)`` mean fingertip error (m) of the coupled-hand fit.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
    ax[0].plot(times, replay_e_t, label="arm + coupled hand replay")
    ax[0].plot(times, floating_e_t, label="floating-hand rollout")
    ax[0].set(title="object position error", xlabel="s", ylabel="cm")
    ax[0].legend()
    for tag, (ticks, pos, rot) in ik.items():
        ax[1].plot(ticks, pos * 1000, label=f"{tag} position (mm)")
        ax[1].plot(ticks, rot, "--", label=f"{tag} rotation (deg)")
    ax[1].set(title="arm IK error (hand root)", xlabel="s")
    ax[1].legend()
    for tag, err in fit.items():
        ax[2].plot(times[: len(err)], err * 1000, label=tag)
    ax[2].set(title="coupled-hand fit, mean fingertip error", xlabel="s", ylabel="mm")
    ax[2].legend()
    fig.tight_layout()
    return _save(fig, path)
