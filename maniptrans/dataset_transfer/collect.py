"""``stage=collect``: one dataset, a leaderboard, a summary and plots from a dataset transfer's folders.

It reads only ``plan.json`` and the status records (:mod:`.status`), so it runs while shards still work: finished
sequences are merged and scored, the rest are counted as running, interrupted (a ``running`` record whose job
died; the next run resumes it) or pending, with an ETA from the measured sequences per hour.
"""

from __future__ import annotations

import logging
import math
import os
import shutil
import statistics
import time
from collections import Counter
from pathlib import Path
from typing import Any

from maniptrans.atomic import temp_path
from maniptrans.dataset_transfer.shards import read_plan
from maniptrans.dataset_transfer.status import State, read_status, state_of
from maniptrans.eval.table import to_csv, write_text_atomic
from maniptrans.export.dexmanipnet import INFO_FILE, ROLLOUTS_FILE, SEQUENCES
from maniptrans.export.manifest import completed, mark_complete, mark_incomplete

log = logging.getLogger(__name__)
DATASET_DIR = "dexmanipnet"
LEADERBOARD = "leaderboard.csv"
SUMMARY = "summary.md"
LEADERBOARD_COLUMNS = (
    "sequence",
    "category",
    "state",
    "length",
    "success",
    "E_r",
    "E_t",
    "E_j",
    "E_ft",
    "failure",
    "failure_frame",
    "frames_reached",
    "retarget_only_success",
    "frames_trained",
    "wall_s",
    "attempts",
    "shard",
    "host",
    "object_size_cm",
    "object_mass_kg",
    "reason",
)
ERRORS = ("E_r", "E_t", "E_j", "E_ft")
#: bins of the summary's success-rate breakdowns: (label, low, high), high exclusive
LENGTH_BINS_S = (("< 2 s", 0, 2), ("2-5 s", 2, 5), ("5-10 s", 5, 10), ("10-20 s", 10, 20), (">= 20 s", 20, math.inf))
SIZE_BINS_CM = (("< 5 cm", 0, 5), ("5-10 cm", 5, 10), ("10-20 cm", 10, 20), ("20-35 cm", 20, 35), (">= 35", 35, 1e9))
MASS_BINS_KG = (("< 0.1 kg", 0, 0.1), ("0.1-0.3", 0.1, 0.3), ("0.3-0.6", 0.3, 0.6), ("0.6-1", 0.6, 1), (">= 1", 1, 9e9))


def sequence_rows(output_dir: Path, plan: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per planned sequence: its plan entry, its :class:`State`, and what its status record says."""
    rows = []
    for name, entry in sorted(plan["sequences"].items()):
        folder = output_dir / entry["folder"]
        try:
            record = read_status(folder)
        except ValueError as e:  # an unreadable record (written by hand?): report it, do not stop
            record = {"state": State.failed, "reason": str(e)}
        row: dict[str, Any] = {"sequence": name, **entry, **(record or {})}
        row["state"] = str(state_of(folder, record))
        props = row.get("object_props") or []
        row["object_size_cm"] = round(100 * max(p["size_m"] for p in props), 2) if props else None
        row["object_mass_kg"] = round(sum(p["mass_kg"] for p in props), 4) if props else None
        base = row.get("retarget_only") or {}
        row["retarget_only_success"] = base.get("success")
        rows.append(row)
    return rows


def progress(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts per state, the measured rate and the ETA of what is left.

    The rate is the finished (done or failed) sequences over the wall time from the first start to the last
    finish, so parallel jobs count; the ETA divides the sequences left (running, interrupted, pending) by it.
    """
    counts = Counter(r["state"] for r in rows)
    finished = [r for r in rows if r["state"] in (State.done, State.failed) and r.get("finished")]
    starts = [r["started"] for r in rows if r.get("started")]
    rate = None
    if finished and starts:
        span_h = (max(r["finished"] for r in finished) - min(starts)) / 3600
        rate = len(finished) / span_h if span_h > 0 else None
    left = sum(counts[s] for s in (State.running, State.interrupted, State.pending))
    walls = [r["wall_s"] * r.get("threads", 1) for r in rows if r["state"] == State.done and r.get("wall_s")]
    return {
        "total": len(rows),
        **{str(s): counts[str(s)] for s in State},
        "left": left,
        "sequences_per_hour": rate,
        "eta_s": None if rate is None else 3600 * left / rate,
        "core_hours_per_sequence": statistics.mean(walls) / 3600 if walls else None,
    }


def progress_line(p: dict[str, Any]) -> str:
    """``done 3 · failed 0 · running 2 · interrupted 0 · pending 1 of 6 · 40.0 seq/h · ETA 0:04:30``, and a hint
    when interrupted sequences are left with no job running."""
    rate = p["sequences_per_hour"]
    eta = "-" if p["eta_s"] is None else time.strftime("%H:%M:%S", time.gmtime(p["eta_s"]))
    if p["eta_s"] is not None and p["eta_s"] >= 86400:
        eta = f"{p['eta_s'] / 86400:.1f} days"
    line = (
        " · ".join(f"{s} {p[s]}" for s in ("done", "failed", "running", "interrupted", "pending"))
        + f" of {p['total']} · {'-' if rate is None else f'{rate:.1f}'} seq/h · ETA {eta if p['left'] else '0'}"
    )
    if p["interrupted"] and not p["running"]:
        line += " (nothing runs the interrupted sequences: rerun the sweep to resume them)"
    return line


def _link_or_copy(src: Path, dst: Path) -> None:
    tmp = temp_path(dst)
    try:
        os.link(src, tmp)  # same file system: no copy
    except OSError:
        shutil.copy2(src, tmp)
    os.replace(tmp, dst)


def merge_dataset(output_dir: Path, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Add every ``done`` sequence's export to ``<output_dir>/dexmanipnet`` (hard links where possible).

    A sequence already merged from the same record (its ``finished`` time) is left as it is. The merged folder
    is listed in the dataset's manifest only once both of its files are in place, as the exporter does.

    Returns:
        ``{"root", "merged": [new this time], "sequences": [all listed], "missing": [done but without a complete
        export]}``.
    """
    root = output_dir / DATASET_DIR
    listed = completed(root)
    merged, missing = [], []
    for row in rows:
        if row["state"] != State.done or not row.get("dataset"):
            continue
        src = output_dir / row["folder"] / row["dataset"]
        name = src.name
        entry = completed(src.parents[1]).get(name)
        if entry is None or not all((src / f).is_file() for f in (ROLLOUTS_FILE, INFO_FILE)):
            missing.append(row["sequence"])
            continue
        old = listed.get(name)
        if old is not None and old.get("collected_from") == row["finished"]:
            continue
        dst = root / SEQUENCES / name
        dst.mkdir(parents=True, exist_ok=True)
        mark_incomplete(root, name)
        for f in (ROLLOUTS_FILE, INFO_FILE):
            _link_or_copy(src / f, dst / f)
        mark_complete(root, name, {**entry, "collected_from": row["finished"], "transfer": row["folder"]})
        merged.append(name)
    return {"root": str(root), "merged": merged, "sequences": sorted(completed(root)), "missing": missing}


def _rate(rows: list[dict], key: str = "success") -> str:
    scored = [r for r in rows if r.get(key) is not None]
    return f"{100 * sum(bool(r[key]) for r in scored) / len(scored):.1f}" if scored else "-"


def _mean(rows: list[dict], key: str) -> str:
    values = [r[key] for r in rows if r.get(key) is not None and math.isfinite(r[key])]
    return f"{statistics.mean(values):.2f}" if values else "-"


def _binned(rows: list[dict], value, bins) -> list[str]:
    lines = ["| bin | sequences | SR (%) | Retarget-Only SR (%) |", "|---|---:|---:|---:|"]
    for label, lo, hi in bins:
        inside = [r for r in rows if value(r) is not None and lo <= value(r) < hi]
        if inside:
            lines.append(f"| {label} | {len(inside)} | {_rate(inside)} | {_rate(inside, 'retarget_only_success')} |")
    return lines


def _histogram(counter: Counter, what: str) -> list[str]:
    if not counter:
        return [f"(no {what})"]
    top = max(counter.values())
    lines = [f"| {what} | sequences | |", "|---|---:|---|"]
    for key, n in counter.most_common():
        lines.append(f"| {key} | {n} | {'#' * max(1, round(20 * n / top))} |")
    return lines


def summary_markdown(output_dir: Path, plan: dict[str, Any], rows: list[dict], prog: dict, dataset: dict) -> str:
    """``summary.md``: progress, Table-1 numbers per category, failure histograms, success rate against sequence
    length, object size and mass, throughput, and what is missing."""
    done = [r for r in rows if r["state"] == State.done]
    lines = [
        f"# Dataset transfer to {plan.get('embodiment')}: {plan.get('data')} ({output_dir.name})",
        "",
        f"Progress: {progress_line(prog)}.",
        f"Merged dataset: `{DATASET_DIR}/`, {len(dataset['sequences'])} sequences.",
        "",
        "## Table 1 per category",
        "",
        "SR: the trained policy's deterministic rollout meets the paper's thresholds (E_j 8 cm, E_ft 6 cm, E_t 3 cm, "
        "E_r 30 deg) over the whole sequence. Errors are means over the successful sequences (the paper's "
        "convention); `-` where none succeeded.",
        "",
        "| category | sequences | SR (%) | Retarget-Only SR (%) | E_r (deg) | E_t (cm) | E_j (cm) | E_ft (cm) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    groups = {c: [r for r in done if r["category"] == c] for c in sorted({r["category"] for r in done})}
    for cat, group in [*groups.items(), ("all", done)]:
        ok = [r for r in group if r.get("success")]
        errs = " | ".join(_mean(ok, k) for k in ERRORS)
        lines.append(f"| {cat} | {len(group)} | {_rate(group)} | {_rate(group, 'retarget_only_success')} | {errs} |")
    failures = Counter(
        f"{r['failure']} termination" if r.get("failure") else "reached the end outside the thresholds"
        for r in done
        if not r.get("success")
    )
    errors = Counter(str(r.get("reason", "?")).split(":")[0] for r in rows if r["state"] == State.failed)
    lines += ["", "## What ended the unsuccessful rollouts", "", *_histogram(failures, "failure")]
    frames = [r["failure_frame"] / max(r["length"], 1) for r in done if r.get("failure_frame") is not None]
    if frames:
        lines += ["", f"Median termination point: {100 * statistics.median(frames):.0f}% of the sequence."]
    lines += ["", "## Sequences that failed to run (errors)", "", *_histogram(errors, "error")]
    lines += ["", "## Success rate against sequence length", ""]
    lines += _binned(done, lambda r: r["length"] / r["fps"], LENGTH_BINS_S)
    lines += ["", "## Success rate against object size (largest extent)", ""]
    lines += _binned(done, lambda r: r.get("object_size_cm"), SIZE_BINS_CM)
    lines += ["", "## Success rate against object mass (all objects)", ""]
    lines += _binned(done, lambda r: r.get("object_mass_kg"), MASS_BINS_KG)
    rate, core = prog["sequences_per_hour"], prog["core_hours_per_sequence"]
    walls = [r["wall_s"] for r in done if r.get("wall_s")]
    lines += [
        "",
        "## Throughput",
        "",
        f"- sequences per hour (all jobs, first start to last finish): {'-' if rate is None else f'{rate:.1f}'}",
        f"- core-hours per sequence: {'-' if core is None else f'{core:.4f}'}",
        f"- median wall time per sequence: {f'{statistics.median(walls):.1f} s' if walls else '-'}",
        f"- frames trained per sequence (median): "
        f"{statistics.median([r['frames_trained'] for r in done]) if done else '-'}",
    ]
    left = [r for r in rows if r["state"] not in (State.done, State.failed)]
    lines += ["", "## Missing", ""]
    if not left and not dataset["missing"]:
        lines.append("Nothing: every planned sequence has finished.")
    for r in left[:50]:
        lines.append(f"- {r['sequence']} (shard {r['shard']}): {r['state']}")
    if len(left) > 50:
        lines.append(f"- ... and {len(left) - 50} more")
    for name in dataset["missing"]:
        lines.append(f"- {name}: done, but its export is incomplete (rerun the shard)")
    for r in rows:
        if r["state"] == State.failed:
            lines.append(f"- {r['sequence']}: failed after {r.get('attempts', '?')} attempts: {r.get('reason')}")
    lines += ["", "Files: `leaderboard.csv`, `error_cdf.png`, `sr_by_category.png`, `dexmanipnet/`."]
    return "\n".join(lines) + "\n"


def collect(output_dir: str | Path, plots: bool = True) -> dict[str, Any]:
    """Merge, score and summarise a dataset transfer (see the module docstring); every file is written
    atomically, so a reader never sees half of one.

    Returns:
        ``{"output_dir", "progress", "dataset", "files"}``.

    Raises:
        FileNotFoundError: ``output_dir`` has no ``plan.json`` (no shard has started there).
    """
    from maniptrans.export.plots import plot_error_cdf, plot_success_by_category

    out = Path(output_dir).resolve()
    plan = read_plan(out)
    rows = sequence_rows(out, plan)
    prog = progress(rows)
    dataset = merge_dataset(out, rows)
    table = [{k: round(v, 4) if isinstance(v, float) else v for k, v in r.items()} for r in rows]
    files = {"leaderboard": str(write_text_atomic(out / LEADERBOARD, to_csv(table, LEADERBOARD_COLUMNS)))}
    files["summary"] = str(write_text_atomic(out / SUMMARY, summary_markdown(out, plan, rows, prog, dataset)))
    done = [r for r in rows if r["state"] == State.done]
    if plots and done:
        files["error_cdf"] = str(plot_error_cdf({k: [r[k] for r in done] for k in ERRORS}, out / "error_cdf.png"))
        counts = Counter(r["category"] for r in done)
        rates = {
            name: {c: 100 * statistics.mean(bool(r[key]) for r in done if r["category"] == c) for c in counts}
            for name, key in ((done[0]["method"], "success"), ("retarget_only", "retarget_only_success"))
            if all(r.get(key) is not None for r in done)
        }
        files["sr_by_category"] = str(plot_success_by_category(rates, dict(counts), out / "sr_by_category.png"))
    return {"output_dir": str(out), "progress": prog, "dataset": dataset, "files": files}


def watch(output_dir: str | Path, every_s: float, stream=print) -> dict[str, Any]:
    """:func:`collect` every ``every_s`` seconds, printing the progress line, until nothing is left to run
    (no sequence running, interrupted or pending); Ctrl-C stops it earlier (pending shards may wait in a queue, so
    it does not give up on its own). Returns the last collection."""
    while True:
        result = collect(output_dir)
        stream(progress_line(result["progress"]))
        if result["progress"]["left"] == 0:
            return result
        time.sleep(every_s)
