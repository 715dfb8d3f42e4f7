"""``stage=transfer`` in dataset mode: transfer every sequence of one shard, each into its own folder.

Inside any Hydra launcher's job (joblib, submitit, Ray) one call of :func:`transfer_shard` handles shard
``stage.shard`` of ``stage.num_shards``. For each of its sequences it skips a ``done`` one, takes the folder's lock
(a sequence another live job holds is left to it), writes a ``running`` record, trains the residual (resuming from
the folder's newest checkpoint when an earlier job was killed), rolls out, scores and exports, and writes ``done``
with the metrics; an error marks that sequence ``failed`` with its reason and the job goes on with the next.
"""

from __future__ import annotations

import logging
import time
import traceback
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf, open_dict

from maniptrans.dataset_transfer.shards import check_folder_names, folder_name, shard_names, write_plan
from maniptrans.dataset_transfer.status import State, claim, job_identity, read_status, write_status

log = logging.getLogger(__name__)
#: one sequence's transfer: (config, folder, sequence, hand) -> training result with ``report``
Transfer = Callable[[DictConfig, Path, Any, Any], dict[str, Any]]
#: keys a sequence's rerun may change and still resume its checkpoints (the budget, the sweep, the job's threads)
RERUN_CHANGES = (
    "stage.total_frames",
    "stage.resume",
    "stage.shard",
    "stage.num_shards",
    "stage.max_attempts",
    "stage.output_dir",
    "sim.threads",
    "logger.progress",
)


def dataset_mode(stage_cfg) -> bool:
    """Whether ``stage=transfer`` transfers a dataset (``stage.output_dir`` set, or more than one shard)."""
    return stage_cfg.get("output_dir") is not None or stage_cfg.get("num_shards", 1) > 1


def launch_dir() -> Path:
    """The directory the run or sweep was launched from, which every job of it shares (a launcher's worker may
    run elsewhere)."""
    from hydra.core.hydra_config import HydraConfig

    return Path(HydraConfig.get().runtime.cwd) if HydraConfig.initialized() else Path.cwd()


def resolve_output_dir(output_dir: str | None, default_name: str) -> Path:
    """``stage.output_dir`` as an absolute path (relative: to :func:`launch_dir`); null:
    ``outputs/transfers/<default_name>``."""
    from maniptrans.config import output_root

    if output_dir is None:
        return output_root(launch_dir()) / "transfers" / default_name
    path = Path(str(output_dir)).expanduser()
    return (path if path.is_absolute() else launch_dir() / path).resolve()


def plan_entry(seq) -> dict[str, Any]:
    """What the plan records of a sequence: category (the DexManipNet interaction mode), length (frames), fps,
    hands, objects."""
    from maniptrans.export.dexmanipnet import interaction_mode

    return {
        "category": interaction_mode(len(seq.sides), len(seq.object_names)),
        "length": seq.num_frames,
        "fps": float(seq.fps),
        "sides": list(seq.sides),
        "objects": list(seq.object_names),
    }


def transfer_shard(cfg: DictConfig, run_dir: Path, embodiment, transfer: Transfer) -> dict[str, Any]:
    """Transfer the sequences of shard ``stage.shard`` (see the module docstring).

    Args:
        cfg: the app config (``stage`` a :class:`~maniptrans.config.TransferStageConfig`).
        run_dir: this job's own run folder (Hydra's; it keeps the job's log and ``result.json``).
        embodiment: the validated hand.
        transfer: the one-sequence transfer (``maniptrans.app.transfer_sequence``), called with the sequence's
            config, folder, sequence and hand; it returns the training result with its ``report``.

    Returns:
        ``{"output_dir", "shard", "num_shards", "sequences", "outcomes": {name: outcome}, "counts", "load_s",
        "wall_s"}`` (seconds: the data load and plan; the whole shard); an outcome
        is ``done``, ``failed``, ``skipped_done``, ``skipped_failed`` (out of attempts) or ``skipped_running``
        (another live job holds it).

    Raises:
        ValueError: a bad shard, no sequences with objects in ``data``, or an output folder of another transfer.
    """
    from tqdm import tqdm

    from maniptrans.data.loaders import load_data

    stage = cfg.stage
    start = time.perf_counter()
    shard_names([], stage.num_shards, stage.shard)  # checks the shard index before the data load
    out = resolve_output_dir(stage.output_dir, f"{cfg.data.name}_{cfg.embodiment.name}")
    out.mkdir(parents=True, exist_ok=True)
    seqs = {s.name: s for s in load_data(cfg.data) if s.object_names}
    if not seqs:
        raise ValueError(
            f"data '{cfg.data.name}' (data.path={cfg.data.get('path')}, data.sequences="
            f"{list(cfg.data.get('sequences') or [])}) gave no sequence with objects to transfer"
        )
    check_folder_names(seqs)
    about = {"embodiment": embodiment.name, "data": cfg.data.name, "data_path": str(cfg.data.get("path") or "")}
    write_plan(out, {n: plan_entry(s) for n, s in seqs.items()}, stage.num_shards, about)
    mine = shard_names(seqs, stage.num_shards, stage.shard)
    print(
        f"dataset transfer to {embodiment.name}: shard {stage.shard}/{stage.num_shards} has {len(mine)} of "
        f"{len(seqs)} sequences; output {out}"
    )
    outcomes: dict[str, str] = {}
    load_s = time.perf_counter() - start
    bar = tqdm(mine, desc=f"shard {stage.shard}", unit="seq", disable=not cfg.logger.progress)
    for name in bar:
        outcomes[name] = transfer_in_folder(cfg, out / folder_name(name), seqs[name], embodiment, transfer)
        bar.set_postfix(Counter(outcomes.values()))
    counts = dict(Counter(outcomes.values()))
    print(f"shard {stage.shard}/{stage.num_shards}: {counts}")
    return {
        "output_dir": str(out),
        "shard": stage.shard,
        "num_shards": stage.num_shards,
        "sequences": mine,
        "outcomes": outcomes,
        "counts": counts,
        "load_s": round(load_s, 2),  # loading the data set and writing the plan
        "wall_s": round(time.perf_counter() - start, 2),
    }


def _read(folder: Path) -> dict | None:
    try:
        return read_status(folder)
    except ValueError as e:  # not written by us (the writes are atomic): redo the sequence
        log.warning("%s; the sequence is transferred again", e)
        return None


def transfer_in_folder(cfg: DictConfig, folder: Path, seq, embodiment, transfer: Transfer) -> str:
    """Transfer one sequence into ``folder`` under its lock and status record; returns the outcome (see
    :func:`transfer_shard`)."""
    record = _read(folder)
    if _finished(record, cfg.stage.max_attempts):
        return f"skipped_{record['state']}"
    with claim(folder) as got:
        if not got:
            log.info("%s: another live job is transferring it; skipped", seq.name)
            return "skipped_running"
        record = _read(folder)  # again under the lock: a job that held it may have just finished
        if _finished(record, cfg.stage.max_attempts):
            return f"skipped_{record['state']}"
        attempts = (record or {}).get("attempts", 0) + 1
        return _transfer(cfg, folder, seq, embodiment, transfer, attempts)


def _finished(record: dict | None, max_attempts: int) -> bool:
    if record is None:
        return False
    return record["state"] == State.done or (
        record["state"] == State.failed and record.get("attempts", 0) >= max_attempts
    )


def _transfer(cfg: DictConfig, folder: Path, seq, embodiment, transfer: Transfer, attempts: int) -> str:
    from maniptrans.config import available_cores
    from maniptrans.resume import check_resume_config
    from maniptrans.rl.checkpoint import readable_checkpoint

    started = time.time()
    base = {
        "sequence": seq.name,
        "folder": folder.name,
        **plan_entry(seq),
        "shard": cfg.stage.shard,
        "num_shards": cfg.stage.num_shards,
        **job_identity(),
        "attempts": attempts,
        "threads": cfg.sim.threads or available_cores(),
        "started": started,
    }
    write_status(folder, {"state": State.running, **base})
    try:
        found = readable_checkpoint(folder / cfg.stage.checkpoint_dir)
        seq_cfg = cfg.copy()
        with open_dict(seq_cfg):
            seq_cfg.stage.resume = str(folder) if found is not None else None
            seq_cfg.stage.sequence = seq.name
            seq_cfg.stage.outputs = sorted(set(cfg.stage.outputs) | {"table", "export"})
        if found is not None:  # an earlier job was killed mid-training: continue its run in place
            check_resume_config(folder, seq_cfg, allowed=RERUN_CHANGES)
            base["resumed_from_frames"] = int(found[1]["ppo_state"]["frames"])
            log.info("%s: resuming from %s (%d frames)", seq.name, found[0], base["resumed_from_frames"])
        OmegaConf.save(seq_cfg, folder / "resolved_config.yaml", resolve=True)
        result = transfer(seq_cfg, folder, seq, embodiment)
    except Exception as e:  # the sequence fails, the shard goes on
        (folder / "error.log").write_text(traceback.format_exc())
        log.error("%s: failed (%s: %s); see %s", seq.name, type(e).__name__, e, folder / "error.log")
        reason = f"{type(e).__name__}: {e}".splitlines()[0][:500]
        write_status(folder, {"state": State.failed, **base, "reason": reason, "finished": time.time()})
        return "failed"
    finished = time.time()
    record = {"state": State.done, **base, **done_fields(result, folder), "finished": finished}
    write_status(folder, {**record, "wall_s": round(finished - started, 1)})
    return "done"


def done_fields(result: dict[str, Any], folder: Path) -> dict[str, Any]:
    """What a ``done`` record keeps of a transfer's result: the trained method's deterministic rollout (success by
    Table 1, E_r/E_t/E_j/E_ft, what ended it and when), Retarget-Only's for comparison, the training budget and
    time, the objects, and the checkpoint and export paths relative to the folder."""
    episodes = result["report"]["episodes"]
    main = next(e for e in episodes if e["method"] != "retarget_only")
    baseline = next((e for e in episodes if e["method"] == "retarget_only"), None)

    def rel(path: str | None) -> str | None:
        return None if path is None else str(Path(path).resolve().relative_to(folder.resolve()))

    def rollout(e: dict) -> dict:
        return {
            **{k: e[k] for k in ("success", "E_r", "E_t", "E_j", "E_ft", "failure", "failure_frame", "bimanual")},
            "frames_reached": e["frames"],
        }

    return {
        "method": main["method"],
        **rollout(main),
        "retarget_only": None if baseline is None else rollout(baseline),
        "frames_trained": result["frames"],
        "train_wall_s": result["wall_s"],
        "phases_s": result.get("phases_s"),
        "first_success": result.get("first_success"),
        "diverged_envs": result.get("diverged_envs", 0),
        "object_props": result.get("objects", []),
        "checkpoint": rel(result["checkpoint"]),
        "dataset": rel(result["report"]["files"]["dataset"]),
    }
