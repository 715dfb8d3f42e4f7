"""Dataset transfer throughput on this machine: sequences per hour with joblib running one single-thread job per
core, against one job using every core, side by side on the same sequences, and the fixed costs.

Both layouts transfer the same ``--sequences`` synthetic clips, written once as ``.npz`` files (``data=npz``, so
that each job loads files as it would a real data set), with the same budget through the real entry point
(``python -m maniptrans stage=transfer ...``), each into a fresh output tree:

- ``joblib``: ``-m stage.num_shards=<cores> 'stage.shard=range(<cores>)' hydra/launcher=local`` (each job one thread);
- ``one job``: ``stage.output_dir=... sim.threads=<cores>`` (one process, every core).

Fixed costs, from the wall time measured here and the status records:

- per job (Python and library imports, Hydra, the launcher, loading the data set, the plan): the layout's wall
  time minus the busiest shard's summed sequence times; of which loading the data set and writing the plan
  (``result.json`` ``load_s`` of each job);
- per sequence (retargeting, scene and policy build, normaliser warm-up, before the first PPO batch): the records'
  ``phases_s.setup``, as a share of the sequence's wall time.

Usage: python benchmarks/dataset_throughput.py [--sequences 4] [--seconds 2] [--frames 100000] [--envs 64]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_layout(name: str, extra: list[str], out: Path, args) -> dict:
    common = [
        f"embodiment={args.embodiment}",
        "data=npz",
        f"data.path={out.parent / 'clips'}",
        f"stage.total_frames={args.frames}",
        f"stage.env.num_envs={args.envs}",
        "stage.early_stop=false",
        "stage.eval_every=null",
        "stage.outputs=[table,export]",
        "logger.progress=false",
        f"stage.output_dir={out}",
    ]
    cmd = [sys.executable, "-m", "maniptrans", *extra, *common]
    env = {**os.environ, "HYDRA_FULL_ERROR": "1"}
    env.pop("OMP_NUM_THREADS", None)
    t = time.perf_counter()
    proc = subprocess.run(cmd, cwd=out.parent, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if proc.returncode != 0:
        raise SystemExit(f"{name}: exit {proc.returncode}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    records = [json.loads(p.read_text()) for p in out.glob("*/status.json")]
    if len(records) != args.sequences or any(r["state"] != "done" for r in records):
        raise SystemExit(f"{name}: not every sequence is done: {[(r['sequence'], r['state']) for r in records]}")
    by_shard: dict[int, float] = {}
    for r in records:
        by_shard[r["shard"]] = by_shard.get(r["shard"], 0.0) + r["wall_s"]
    per_job_fixed = wall - max(by_shard.values())
    loads = [json.loads(p.read_text())["load_s"] for p in out.parent.glob(f"{out.name}_jobs/**/result.json")]
    setup_share = statistics.mean(r["phases_s"]["setup"] / r["wall_s"] for r in records)
    return {
        "layout": name,
        "wall_s": wall,
        "sequences_per_hour": 3600 * len(records) / wall,
        "per_job_fixed_s": per_job_fixed,
        "per_job_fixed_share": per_job_fixed / wall,
        "load_s": statistics.mean(loads) if loads else float("nan"),
        "median_sequence_s": statistics.median(r["wall_s"] for r in records),
        "setup_s": statistics.median(r["phases_s"]["setup"] for r in records),
        "setup_share": setup_share,
        "fixed_share_of_sequence": statistics.mean(
            (r["phases_s"]["setup"] + per_job_fixed / len(records) * len(by_shard)) / r["wall_s"] for r in records
        ),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sequences", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=2.0, help="length of each synthetic clip")
    ap.add_argument("--frames", type=int, default=100_000, help="training frames per sequence")
    ap.add_argument("--envs", type=int, default=64)
    ap.add_argument("--embodiment", default="inspire")
    ap.add_argument("--cores", type=int, default=len(os.sched_getaffinity(0)))
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="dataset_throughput_"))
    sys.path.insert(0, str(ROOT))
    from omegaconf import OmegaConf

    from maniptrans.config import SyntheticDataConfig
    from maniptrans.data.npz import save_sequence
    from maniptrans.data.synthetic import generate

    data = OmegaConf.structured(SyntheticDataConfig(num_sequences=args.sequences, seconds=args.seconds))
    for seq in generate(data):
        save_sequence(seq, work / "clips" / f"{seq.name}.npz")
    try:
        rows = [
            run_layout(
                f"joblib, {args.cores} jobs x 1 thread",
                [
                    "-m",
                    f"stage.num_shards={args.cores}",
                    f"stage.shard=range({args.cores})",
                    "hydra/launcher=local",
                    f"hydra.launcher.n_jobs={args.cores}",
                    f"hydra.sweep.dir={work / 'joblib_jobs'}",
                ],
                work / "joblib",
                args,
            ),
            run_layout(
                f"one job x {args.cores} threads",
                [f"sim.threads={args.cores}", f"hydra.run.dir={work / 'one_job_jobs'}"],
                work / "one_job",
                args,
            ),
        ]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(
        f"dataset transfer throughput: {args.sequences} synthetic {args.seconds:g} s clips on {args.embodiment}, "
        f"{args.frames} frames x {args.envs} envs each, {args.cores} cores, measured side by side in one run\n"
    )
    print(
        "| layout | wall (s) | sequences/hour | per-job fixed cost (s, share of wall) | of which data load (s) | "
        "median sequence (s) | per-sequence setup (s, share) | fixed share of a sequence |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['layout']} | {r['wall_s']:.0f} | {r['sequences_per_hour']:.1f} | {r['per_job_fixed_s']:.1f} "
            f"({100 * r['per_job_fixed_share']:.1f}%) | {r['load_s']:.1f} | {r['median_sequence_s']:.1f} | "
            f"{r['setup_s']:.1f} "
            f"({100 * r['setup_share']:.1f}%) | {100 * r['fixed_share_of_sequence']:.1f}% |"
        )
    print(
        f"\njoblib / one job (sequences per hour): {rows[0]['sequences_per_hour'] / rows[1]['sequences_per_hour']:.2f}"
    )
    print(
        "fixed share of a sequence: its own setup plus its part of the job's fixed cost, over its wall time "
        "(target: well under 10%)"
    )


if __name__ == "__main__":
    main()
