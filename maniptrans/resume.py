"""Resuming a run in place: ``stage.resume=<run dir>`` or ``stage.resume=last``.

Hydra picks a fresh run directory before any of our code runs, so :func:`resume_overrides` rewrites the command
line first: it finds the run directory (``last``: the newest run of the same stage and hand under ``outputs/``)
and points ``hydra.run.dir`` at it. :func:`check_resume_config` then refuses a config that differs from the run's
in anything but the frame budget, naming the keys; the trainer continues from the newest readable checkpoint
(frames, optimiser, curriculum, RNG and TensorBoard step).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

#: keys a resumed run may change: the budget (and the resume request itself)
RESUMABLE_CHANGES = ("stage.total_frames", "stage.resume")
#: keys added to every config after runs were made without them (those runs' functions are the same)
ADDED_KEYS = ("stage.run", "data.loader")
_OFF = ("", "null", "none", "false")


def _choice(argv: list[str], group: str, default: str) -> str:
    for a in argv:
        if a.startswith(f"{group}="):
            return a.split("=", 1)[1]
    return default


def latest_run(stage: str, embodiment: str, outputs: Path) -> Path | None:
    """The newest run directory of ``stage`` on ``embodiment`` under ``outputs`` that has checkpoints."""
    runs = [
        p
        for p in outputs.glob(f"*/*_{stage}_{embodiment}*")
        if (p / "resolved_config.yaml").is_file() and (p / "checkpoints").is_dir()
    ]
    return max(runs, key=lambda p: (p / "resolved_config.yaml").stat().st_mtime) if runs else None


def resume_overrides(argv: list[str]) -> list[str]:
    """``argv`` with ``stage.resume`` made an absolute run directory and ``hydra.run.dir`` pointing at it.

    Raises:
        SystemExit: ``last`` found no run, or the directory is not a run of this project (the message says which).
    """
    from maniptrans.config import output_root

    hits = [i for i, a in enumerate(argv) if a.startswith("stage.resume=")]
    if not hits:
        return argv
    value = argv[hits[-1]].split("=", 1)[1]
    if value.strip().lower() in _OFF:
        return argv
    if value.strip().lower() in ("last", "true"):
        stage, hand = _choice(argv, "stage", "transfer"), _choice(argv, "embodiment", "inspire")
        run_dir = latest_run(stage, hand, output_root())
        if run_dir is None:
            raise SystemExit(
                f"stage.resume={value}: no run of stage '{stage}' on '{hand}' with checkpoints under {output_root()}"
            )
    else:
        run_dir = Path(value).expanduser().resolve()
        if not (run_dir / "resolved_config.yaml").is_file():
            raise SystemExit(f"stage.resume={value}: {run_dir} is not a run directory (no resolved_config.yaml)")
    out = [f"stage.resume={run_dir}" if i == hits[-1] else a for i, a in enumerate(argv)]
    return [*(a for a in out if not a.startswith("hydra.run.dir=")), f"hydra.run.dir={run_dir}"]


def _flat(d: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(d, dict):
        out: dict[str, Any] = {}
        for k, v in d.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: d}


def check_resume_config(run_dir: Path, cfg: DictConfig, allowed: tuple[str, ...] = RESUMABLE_CHANGES) -> None:
    """Refuse to resume ``run_dir`` with a config that differs in anything but the ``allowed`` keys
    (default :data:`RESUMABLE_CHANGES`).

    Raises:
        ValueError: the differing keys, each with the run's value and the new one.
    """
    old = _flat(
        OmegaConf.to_container(OmegaConf.load(run_dir / "resolved_config.yaml"), resolve=True, enum_to_str=True)
    )
    new = _flat(OmegaConf.to_container(cfg, resolve=True, enum_to_str=True))
    diff = [
        f"{k}: {old.get(k, '<absent>')!r} -> {new.get(k, '<absent>')!r}"
        for k in sorted(set(old) | set(new))
        if k not in allowed
        and old.get(k, "<absent>") != new.get(k, "<absent>")
        and not (k in ADDED_KEYS and k not in old)
    ]
    if diff:
        raise ValueError(
            f"stage.resume={run_dir}: the config differs from the run's in more than the budget "
            f"({', '.join(allowed)} may change):\n  " + "\n  ".join(diff)
        )
