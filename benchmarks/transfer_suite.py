"""A fixed transfer benchmark that tells methods apart: ManipTrans, Retarget-Only, RL-Only and Retarget+Residual on
a versioned, seeded set of capture-like sequences (single-hand, bimanual on one large object, bimanual on two
objects, handovers; 2-12 s).

Each sequence is made by the project's synthetic generator, then written as a real-capture-like ``tracks`` clip by
``maniptrans.data.realism`` (30 fps, lost end frames, mm units, an off-centre non-watertight mesh, fingertip
keypoints off the skin, hand size varied) and run through the main job's pipeline as a user would:
``python -m maniptrans stage=transfer data=tracks data.unit_scale=0.001 stage.sequence=<name>`` with the bundled
imitators for a fixed frame budget, stopping at the first successful deterministic rollout
(``stage.base=imitator`` ManipTrans, ``none`` RL-Only, ``retarget`` Retarget+Residual; every transfer also rolls
out Retarget-Only). ``--methods maniptrans_wrist_pd`` adds ManipTrans with a wrist PD in its base
(``stage.base=imitator_wrist_pd``, a departure from the paper), ``maniptrans_retarget_joints`` the imitators' wrist
commands with the retargeted joint targets (``stage.base=imitator_wrist``, a departure), ``maniptrans_capture`` the
measured best departures together (``recipe=capture``: ``conf/recipe/capture.yaml``).

The suite is resumable: each (sequence, method) run leaves ``<out>/runs/<sequence>/<method>/result.json`` and is
skipped when rerun; jobs run one single-thread process per core (``--jobs``). The sequences are regenerated
deterministically from :data:`SUITE` and checked against the digests in ``<out>/suite.json``: tuning cannot change
them silently (bump :data:`SUITE_VERSION` when the list or the generator changes on purpose).

One seed's result is noisy (on ``single_box_2s`` and ``single_cyl_4s`` a method that succeeds with one seed fails
with another): ``--seeds 0,1`` trains every (sequence, method) once per seed (``<method>-seed<k>`` beside seed 0's
folder) and the SR counts every run.

``--long`` is the long protocol: 2M frames per run and no early stop (a stalled evaluation history often recovers
later; the budget changes no schedule, so a run that succeeds within 500k succeeds at the same frame either way).

``--budgets 250000,500000,1000000,2000000`` also prints each method's SR at those budgets, from the finished runs:
a run with a budget ``B`` would have trained the same frames up to ``B`` and stopped at the same first success, so
one ``--long`` run answers every smaller budget (the runs that ended on fewer frames without a success count at
none larger).

``--suite articulated`` runs the articulated suite instead (issue #16: box lids, laptops, bottle caps; generated
clips as npz, E_a in the table).

``--floor`` trains nothing: it retargets every clip (as each transfer does, from the same disk cache) and prints
the errors the kinematic fit alone leaves, per clip and fingertip: the floor under any simulated hand's E_j and
E_ft. Each transfer's ``result.json`` records it too (``retarget_floor``), and the table averages it.

Usage: python benchmarks/transfer_suite.py [--suite capture|articulated] [--out DIR] [--frames 500000] [--jobs 2]
    [--only single_2s,...] [--methods maniptrans,rl_only,retarget_residual] [--embodiment inspire] [--seeds 0,1]
    [--full-budget] [--long] [--table-only [--per-clip] [--budgets 250000,500000,1000000] | --floor]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import statistics
import subprocess
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUITE_VERSION = 1
#: name -> (task, seed, seconds, shapes): at least 4 single, 4 bimanual on one large object, 2 on two objects,
#: 2 handovers, 2 s up to 12 s
SUITE = {
    "single_box_2s": ("single", 11, 2.0, ("box",)),
    "single_cyl_4s": ("single", 12, 4.0, ("cylinder",)),
    "single_sphere_6s": ("single", 13, 6.0, ("sphere",)),
    "single_box_12s": ("single", 14, 12.0, ("box",)),
    "bimanual_box_5s": ("bimanual_lift", 21, 5.0, ("box",)),
    "bimanual_box_4s": ("bimanual_lift", 22, 4.0, ("box",)),
    "bimanual_cyl_6s": ("bimanual_lift", 23, 6.0, ("cylinder",)),
    "bimanual_box_12s": ("bimanual_lift", 24, 12.0, ("box",)),
    "two_objects_4s": ("bimanual_two", 31, 4.0, ("box", "cylinder")),
    "two_objects_8s": ("bimanual_two", 32, 8.0, ("box", "cylinder", "sphere")),
    "handover_4s": ("handover", 41, 4.0, ("box",)),
    "handover_8s": ("handover", 42, 8.0, ("cylinder",)),
}
#: the articulated suite (issue #16, ``--suite articulated``): a base and a hinged part, generated clips stored as
#: npz (the capture-like ``tracks`` form has no joint); name -> (task, seed, seconds, shapes)
ARTICULATED_VERSION = 1
ARTICULATED_SUITE = {
    "box_lid_4s": ("box_lid_open", 51, 4.0, ("box",)),
    "box_lid_5s": ("box_lid_open", 52, 5.0, ("box",)),
    "laptop_3s": ("laptop_open", 61, 3.0, ("box",)),
    "laptop_4s": ("laptop_open", 62, 4.0, ("box",)),
    "bottle_cap_4s": ("bottle_cap", 71, 4.0, ("cylinder",)),
    "bottle_cap_5s": ("bottle_cap", 72, 5.0, ("cylinder",)),
}
#: the default frame budget per run, and the long protocol's (``--long``, which also turns the early stop off)
FRAMES, LONG_FRAMES = 500_000, 2_000_000
SUITES = {"capture": (SUITE, SUITE_VERSION), "articulated": (ARTICULATED_SUITE, ARTICULATED_VERSION)}
#: method -> its overrides of the main job; maniptrans_wrist_pd, maniptrans_retarget_joints and maniptrans_capture
#: (departures) run on request only
METHODS = {
    "maniptrans": ("stage.base=imitator",),
    "rl_only": ("stage.base=none",),
    "retarget_residual": ("stage.base=retarget",),
    "maniptrans_wrist_pd": ("stage.base=imitator_wrist_pd",),
    "maniptrans_retarget_joints": ("stage.base=imitator_wrist",),
    "maniptrans_capture": ("recipe=capture",),  # conf/recipe/capture.yaml: the measured best departures together
}
DEFAULT_METHODS = ("maniptrans", "rl_only", "retarget_residual")  # the paper's Table 1 (and Retarget-Only)
ROW_ORDER = (
    "maniptrans",
    "retarget_only",
    "rl_only",
    "retarget_residual",
    "maniptrans_wrist_pd",
    "maniptrans_retarget_joints",
    "maniptrans_capture",
)


def make_clips(out: Path, names: list[str], suite: str = "capture") -> Path:
    """Generate the suite's clips into ``out/clips`` (deterministic) and check them against ``out/suite.json``."""
    sys.path.insert(0, str(ROOT))
    from maniptrans.data.npz import save_sequence
    from maniptrans.data.realism import CaptureRealism, write_capture_clip
    from maniptrans.data.synthetic import hand_object_sequence, sequence_generator

    sequences, version = SUITES[suite]
    clips = out / "clips"
    manifest_file = out / "suite.json"
    manifest = json.loads(manifest_file.read_text()) if manifest_file.is_file() else {"version": version}
    manifest.setdefault("suite", suite)
    if manifest["version"] != version or manifest["suite"] != suite:
        raise SystemExit(
            f"{manifest_file}: suite {manifest['suite']} version {manifest['version']}, this is {suite} v{version}"
        )
    digests = manifest.setdefault("digests", {})
    for name in names:
        task, seed, seconds, shapes = sequences[name]
        path = clips / f"{name}.npz"
        if not path.is_file():
            seq, _ = hand_object_sequence(task, sequence_generator(seed, 0), seconds, shapes=shapes, name=name)
            if suite == "articulated":
                save_sequence(seq, path)
            else:
                realism = CaptureRealism(seed=seed, hand_scale=0.9 + 0.2 * ((seed * 7919) % 100) / 100)
                write_capture_clip(seq, clips, realism)
        digest = hashlib.sha1(path.read_bytes()).hexdigest()
        if digests.setdefault(name, digest) != digest:
            raise SystemExit(
                f"{path}: the clip differs from the one the suite recorded (generator changed?); bump SUITE_VERSION"
            )
    tmp = manifest_file.with_name(f"suite.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(manifest, indent=1))
    tmp.replace(manifest_file)
    return clips


def run_dir_of(out: Path, name: str, method: str, seed: int) -> Path:
    """Where one (sequence, method, seed) run lives: ``runs/<sequence>/<method>`` for seed 0 (the layout of
    single-seed suites, so that their results carry over), ``runs/<sequence>/<method>-seed<k>`` for the others."""
    return out / "runs" / name / (method if seed == 0 else f"{method}-seed{seed}")


def run_command(clips: Path, run_dir: Path, name: str, method: str, seed: int, args) -> list[str]:
    """The main job's command line for one (sequence, method, seed) run, as a user would type it."""
    return [
        sys.executable,
        "-m",
        "maniptrans",
        "stage=transfer",
        f"embodiment={args.embodiment}",
        *(["data=npz", f"data.path={clips}"] if args.suite == "articulated" else ["data=tracks", f"data.path={clips}"]),
        *(["data.unit_scale=0.001"] if args.suite != "articulated" else []),
        f"stage.sequence={name}",
        *METHODS[method],
        f"stage.total_frames={args.frames}",
        # wall time and frames to the first successful deterministic rollout; or the whole budget, the best
        # evaluation kept (--full-budget)
        f"stage.stop_on_success={str(not args.full_budget).lower()}",
        "stage.outputs=[table]",
        "sim.threads=1",
        "logger.progress=false",
        f"hydra.run.dir={run_dir}",
        *([f"seed={seed}", f"stage.env.seed={seed}"] if seed else []),  # networks and sampling; the envs' starts
        *args.overrides,
    ]


def run_one(clips: Path, out: Path, name: str, method: str, seed: int, args) -> dict | None:
    """Train and evaluate one method on one sequence with one seed (skipped when its result exists)."""
    run_dir = run_dir_of(out, name, method, seed)
    result_file = run_dir / "result.json"
    if result_file.is_file():
        return json.loads(result_file.read_text())
    cmd = run_command(clips, run_dir, name, method, seed, args)
    env = {**os.environ, "OMP_NUM_THREADS": "1", "HYDRA_FULL_ERROR": "1"}
    t = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "stdout.log").write_text(proc.stdout + proc.stderr)
    where = f"{name}/{run_dir.name}"
    if proc.returncode != 0 or not result_file.is_file():
        print(f"  {where}: failed (exit {proc.returncode}); see {run_dir / 'stdout.log'}", flush=True)
        return None
    result = json.loads(result_file.read_text())
    result["suite_wall_s"] = wall
    tmp = result_file.with_name(f"result.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(result))
    tmp.replace(result_file)
    print(f"  {where}: done in {wall:.0f} s", flush=True)
    return result


def _mean(values: list[float]) -> float:
    values = [v for v in values if v is not None and math.isfinite(v)]
    return sum(values) / len(values) if values else math.nan


def finished_runs(out: Path, name: str, seeds: tuple[int, ...]):
    """Yield ``(method, seed, result)`` for every finished run of one clip, methods in :data:`METHODS` order."""
    for method in METHODS:
        for seed in seeds:
            f = run_dir_of(out, name, method, seed) / "result.json"
            if f.is_file():
                yield method, seed, json.loads(f.read_text())


def table(out: Path, names: list[str], suite: str = "capture", seeds: tuple[int, ...] = (0,)) -> str:
    """The summary table (one row per method) from every finished run under ``out/runs`` of ``seeds``: the SR
    counts every (sequence, seed) run; Retarget-Only, deterministic and without training, once per sequence (from the
    first run found)."""
    episodes: dict[str, list[dict]] = {m: [] for m in ROW_ORDER}
    walls: dict[str, list[float]] = {m: [] for m in ROW_ORDER}
    to_success: dict[str, list[int]] = {m: [] for m in ROW_ORDER}
    floors: dict[str, dict] = {}  # per sequence, the kinematic retargeting's errors (the same for every method)
    for name in names:
        # the first run (of any method and seed) with the sequence's Retarget-Only rollout: it trains nothing, so
        # every run of the clip rolls out the same one
        retarget_only_from = None
        for method, seed, r in finished_runs(out, name, seeds):
            if "retarget_floor" in r:
                floors.setdefault(name, r["retarget_floor"])
            for ep in r["report"].get("episodes", []):
                key = ep["method"] if ep["method"] == "retarget_only" else method
                if key == "retarget_only":  # once per sequence (every transfer rolls it out)
                    if retarget_only_from not in (None, (method, seed)):
                        continue
                    retarget_only_from = (method, seed)
                episodes[key].append(ep)
            walls[method].append(r.get("suite_wall_s", r.get("wall_s", math.nan)))
            if r.get("first_success"):
                to_success[method].append(r["first_success"]["frames"])
    keys = ("E_r", "E_t", "E_j", "E_ft") + (("E_a",) if suite == "articulated" else ())
    lines = [
        f"transfer suite {suite} v{SUITES[suite][1]}: {len(names)} sequences, seeds {','.join(map(str, seeds))}",
        "",
        "| method | SR single (%) | SR bimanual (%) | E_r (deg) | E_t (cm) | E_j (cm) | E_ft (cm) | "
        + ("E_a (deg) | E_a all (deg) | " if suite == "articulated" else "")
        + "done | failures (termination@frame/length) | median wall (s) | median frames to success |",
        "|---|---:|---:|---:|---:|---:|---:|"
        + ("---:|---:|" if suite == "articulated" else "")
        + "---:|---|---:|---:|",
    ]
    for method in ROW_ORDER:
        eps = episodes[method]
        if not eps and method not in (*DEFAULT_METHODS, "retarget_only"):
            continue  # a method on request only, not run
        single = [e for e in eps if not e["bimanual"]]
        bi = [e for e in eps if e["bimanual"]]
        ok = [e for e in eps if e["success"]]

        def sr(group):
            return f"{100 * sum(e['success'] for e in group) / len(group):.0f}" if group else "-"

        fails = Counter(f"{e['failure']}@{e['failure_frame']}/{e['seq_len']}" for e in eps if e["failure"])
        errs = [f"{_mean([e.get(k) for e in ok]):.2f}" if ok else "-" for k in keys]
        if suite == "articulated":  # E_a over every rollout too: how far the part follows when the rollout fails
            errs.append(f"{_mean([e.get('E_a') for e in eps]):.2f}" if eps else "-")
        wall = walls.get(method) or []
        med = f"{statistics.median(wall):.0f}" if wall else "-"
        fail_text = ", ".join(f"{k}" + (f" x{v}" if v > 1 else "") for k, v in fails.most_common(6)) or "-"
        hits = to_success.get(method) or []
        frames = f"{statistics.median(hits) / 1e3:.0f}k" if hits else "-"
        lines.append(
            f"| {method} | {sr(single)} | {sr(bi)} | {' | '.join(errs)} | {len(eps)} | {fail_text} | {med} | {frames} |"
        )
    lines.append("")
    lines.append("Errors over successful rollouts (paper criteria); Retarget-Only's wall time is in every transfer's.")
    if floors:
        e_j, e_ft = (_mean([f[k] for f in floors.values()]) for k in ("E_j_cm", "E_ft_cm"))
        lines.append(
            f"Kinematic retargeting, no physics (over all frames of {len(floors)} sequences): E_j {e_j:.2f} cm, "
            f"E_ft {e_ft:.2f} cm, the floor under any simulated hand's."
        )
    return "\n".join(lines)


def _own_episodes(result: dict) -> list[dict]:
    """A run's rollouts of its own method (every transfer also rolls out Retarget-Only)."""
    return [e for e in result["report"].get("episodes", []) if e["method"] != "retarget_only"]


def _passed(result: dict) -> bool:
    """Whether a run reached a successful rollout of its own method."""
    own = _own_episodes(result)
    return bool(result.get("first_success")) and bool(own) and all(e["success"] for e in own)


def _outcome(result: dict) -> str:
    """One run's cell in the per-clip table: frames to the first success (``389k``), or the kept policy's failure
    (``object@174/467``: its termination, frame and the clip's length; a bimanual clip's earliest)."""
    if result.get("first_success"):
        return f"{result['first_success']['frames'] / 1e3:.0f}k"
    own = _own_episodes(result)
    failed = sorted((e for e in own if e["failure"]), key=lambda e: e["failure_frame"] or 0)
    if failed:
        return f"{failed[0]['failure']}@{failed[0]['failure_frame']}/{failed[0]['seq_len']}"
    return "passed" if own and all(e["success"] for e in own) else "?"


def per_clip_table(out: Path, names: list[str], seeds: tuple[int, ...] = (0,)) -> str:
    """Per clip and method, each seed's outcome (frames to the first success, or termination@frame/length), the
    seeds joined by `` / `` in the order given; Retarget-Only's from the first run found (it trains nothing); a last row
    counts each method's passes over its finished runs."""
    runs: dict[tuple[str, str], list[str]] = {}
    passes: Counter = Counter()  # method -> passed runs
    finished: Counter = Counter()  # method -> finished runs
    retarget_only: dict[str, str] = {}
    for name in names:
        for method, seed, r in finished_runs(out, name, seeds):
            runs.setdefault((name, method), ["-"] * len(seeds))[seeds.index(seed)] = _outcome(r)
            passes[method] += _passed(r)
            finished[method] += 1
            ro = [e for e in r["report"].get("episodes", []) if e["method"] == "retarget_only"]
            if ro and name not in retarget_only:
                e = ro[0]
                retarget_only[name] = "passed" if e["success"] else f"{e['failure']}@{e['failure_frame']}"
    methods = [m for m in METHODS if any((n, m) in runs for n in names)]
    lines = [
        f"per clip: frames to the first success or termination@frame/length, seeds {' / '.join(map(str, seeds))}",
        "",
        "| clip | retarget_only | " + " | ".join(methods) + " |",
        "|---|---|" + "---|" * len(methods),
    ]
    for name in names:
        cells = [" / ".join(runs.get((name, m), ["-"] * len(seeds))) for m in methods]
        lines.append(f"| {name} | {retarget_only.get(name, '-')} | " + " | ".join(cells) + " |")
    counts = [f"{passes[m]} of {finished[m]}" for m in methods]
    ro_done = list(retarget_only.values())
    lines.append(f"| passed | {ro_done.count('passed')} of {len(ro_done)} | " + " | ".join(counts) + " |")
    return "\n".join(lines)


def common_passes_table(out: Path, names: list[str], seeds: tuple[int, ...] = (0,)) -> str:
    """Each method's errors and frames over only the (clip, seed) runs that every method with a run there passed:
    the main table averages each method over its own passes, which differ in number and difficulty."""
    passed: dict[str, dict[tuple[str, int], tuple[list[dict], int] | None]] = {}  # method -> run -> (episodes, frames)
    for name in names:
        for method, seed, r in finished_runs(out, name, seeds):
            ok = _passed(r)
            passed.setdefault(method, {})[(name, seed)] = (
                (_own_episodes(r), r["first_success"]["frames"]) if ok else None
            )
    methods = [m for m in METHODS if m in passed]
    keys = {k for m in methods for k in passed[m]}
    common = sorted(k for k in keys if all(passed[m].get(k) for m in methods))
    lines = [
        f"over the {len(common)} (clip, seed) runs that every method ({', '.join(methods)}) passed",
        "",
        "| method | E_r (deg) | E_t (cm) | E_j (cm) | E_ft (cm) | median frames to success |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for m in methods:
        eps = [e for k in common for e in passed[m][k][0]]
        frames = [passed[m][k][1] for k in common]
        errs = " | ".join(f"{_mean([e.get(k) for e in eps]):.2f}" for k in ("E_r", "E_t", "E_j", "E_ft"))
        med = f"{statistics.median(frames) / 1e3:.0f}k" if frames else "-"
        lines.append(f"| {m} | {errs} | {med} |")
    return "\n".join(lines)


def _budget_label(frames: int) -> str:
    return f"{frames / 1e6:g}M" if frames >= 1_000_000 else f"{frames / 1e3:g}k"


def budget_table(out: Path, names: list[str], seeds: tuple[int, ...], budgets: list[int]) -> str:
    """Each method's SR single / bimanual at smaller frame budgets, from the runs made with a larger one.

    A run stops at its first success, and the budget changes no schedule (curriculum horizons count steps, the
    learning rate follows the KL), so a run with budget ``B`` would have trained the same frames up to ``B``: it
    passes at ``B`` when it passed with its first success within ``B`` frames, and fails at ``B`` when it passed
    later or failed after training at least ``B`` frames. A run that ended on less than ``B`` frames without a
    success (the early stop of the default protocol) has no outcome at ``B`` and is left out of that column; the
    last column says how many runs each budget counted.
    """
    outcome: dict[str, dict[int, list[tuple[bool, bool]]]] = {}  # method -> budget -> [(bimanual, passed)]
    for name in names:
        for method, _seed, r in finished_runs(out, name, seeds):
            own = _own_episodes(r)
            if not own:
                continue
            bimanual, ok = own[0]["bimanual"], _passed(r)
            first = r["first_success"]["frames"] if ok else None
            for b in budgets:
                if ok or r.get("frames", 0) >= b:
                    outcome.setdefault(method, {}).setdefault(b, []).append((bimanual, ok and first <= b))
    labels = [_budget_label(b) for b in budgets]
    lines = [
        f"SR single / bimanual (%) at frame budgets up to the runs' own, seeds {','.join(map(str, seeds))} "
        "(a run passes at a budget when its first success came within it)",
        "",
        "| method | " + " | ".join(labels) + " | runs at each budget |",
        "|---|" + "---:|" * len(budgets) + "---|",
    ]

    def sr(group: list[bool]) -> str:
        return f"{100 * sum(group) / len(group):.0f}" if group else "-"

    for method in (m for m in METHODS if m in outcome):
        cells, counts = [], []
        for b in budgets:
            runs = outcome[method].get(b, [])
            cells.append(f"{sr([p for bi, p in runs if not bi])} / {sr([p for bi, p in runs if bi])}")
            counts.append(str(len(runs)))
        lines.append(f"| {method} | " + " | ".join(cells) + f" | {' / '.join(counts)} |")
    return "\n".join(lines)


def floor_table(clips: Path, names: list[str], embodiment: str, overrides: list[str]) -> str:
    """Per clip, the kinematic retargeting's E_j and E_ft (cm, all frames, every hand; no physics), through the
    transfers' own data config (``data=tracks`` with its preprocessing, the fingertips pressed as they are)."""
    from maniptrans.app import load_embodiment_from_cfg
    from maniptrans.config import compose_config
    from maniptrans.data.loaders import load_data
    from maniptrans.retarget import kinematic_floor, retarget_sequence

    data = ["data=tracks", f"data.path={clips}", "data.unit_scale=0.001"]
    cfg = compose_config(["stage=transfer", f"embodiment={embodiment}", *data, *overrides])
    emb = load_embodiment_from_cfg(cfg)
    seqs = {s.name: s for s in load_data(cfg.data)}
    lines = [
        f"kinematic retargeting floor ({embodiment}, no physics, all frames)",
        "",
        "| clip | E_j (cm) | E_ft (cm) | E_ft per fingertip, thumb..pinky (cm) |",
        "|---|---:|---:|---|",
    ]
    floors = []
    for name in names:
        seq = seqs[name]
        floors.append(f := kinematic_floor(retarget_sequence(seq, emb, sides=seq.sides)))
        tips = ", ".join(f"{x:.2f}" for x in f["E_ft_cm_per_finger"])
        lines.append(f"| {name} | {f['E_j_cm']:.2f} | {f['E_ft_cm']:.2f} | {tips} |")
    e_j, e_ft = (_mean([f[k] for f in floors]) for k in ("E_j_cm", "E_ft_cm"))
    lines.append(f"| mean of {len(floors)} | {e_j:.2f} | {e_ft:.2f} | |")
    return "\n".join(lines)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    """The command line, with ``--long``'s budget and overrides applied."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--suite", choices=list(SUITES), default="capture", help="capture-like clips, or articulated")
    ap.add_argument("--out", type=Path, default=None, help="default: outputs/transfer_suite[_articulated]")
    ap.add_argument(
        "--frames", type=int, default=None, help=f"training frame budget per (sequence, method); default {FRAMES:,}"
    )
    ap.add_argument(
        "--long",
        action="store_true",
        help=f"the long protocol: {LONG_FRAMES:,} frames per run (unless --frames) and no early stop "
        "(stage.early_stop=false), so that a stalled evaluation history still gets the whole budget",
    )
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel single-thread runs")
    ap.add_argument("--only", default="", help="comma-separated sequence names (default: all)")
    ap.add_argument("--methods", default=",".join(DEFAULT_METHODS), help=f"comma-separated, of {list(METHODS)}")
    ap.add_argument("--embodiment", default="inspire")
    ap.add_argument(
        "--seeds", default="0", help="comma-separated training seeds (seed and stage.env.seed); SR counts every run"
    )
    ap.add_argument(
        "--full-budget",
        action="store_true",
        help="train for the whole frame budget instead of stopping at the first success (the best evaluation is kept)",
    )
    ap.add_argument("--table-only", action="store_true", help="print the table of the finished runs")
    ap.add_argument(
        "--per-clip",
        action="store_true",
        help="also print each clip's outcome per method and seed (frames or failure), and the errors over "
        "the runs every method passed",
    )
    ap.add_argument(
        "--budgets",
        default="",
        help="comma-separated frame budgets (e.g. 250000,500000,1000000,2000000): also print each method's SR at "
        "each, from the finished runs' frames to their first success",
    )
    ap.add_argument("--floor", action="store_true", help="print each clip's kinematic retargeting errors; no training")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides for every run (e.g. sim.impratio=10)")
    args = ap.parse_args(argv)
    if args.frames is None:
        args.frames = LONG_FRAMES if args.long else FRAMES
    if args.long:
        args.overrides = ["stage.early_stop=false", *args.overrides]
    return args


def main() -> None:
    args = parse_args()
    sequences = SUITES[args.suite][0]
    if args.out is None:
        args.out = ROOT / "outputs" / ("transfer_suite" if args.suite == "capture" else f"transfer_suite_{args.suite}")
    names = [n for n in args.only.split(",") if n] or list(sequences)
    unknown = [n for n in names if n not in sequences]
    if unknown:
        raise SystemExit(f"unknown sequences {unknown}; the suite has {list(sequences)}")
    methods = [m for m in args.methods.split(",") if m]
    if bad := [m for m in methods if m not in METHODS]:
        raise SystemExit(f"--methods: unknown {bad}; expected some of {list(METHODS)}")
    try:
        seeds = tuple(dict.fromkeys(int(x) for x in args.seeds.split(",") if x.strip()))
    except ValueError:
        raise SystemExit(f"--seeds {args.seeds!r}: expected comma-separated integers, e.g. 0,1,2") from None
    if not seeds or min(seeds) < 0:
        raise SystemExit(f"--seeds {args.seeds!r}: expected at least one seed, none negative")
    try:
        budgets = sorted({int(float(x)) for x in args.budgets.split(",") if x.strip()})
    except ValueError:
        raise SystemExit(f"--budgets {args.budgets!r}: expected comma-separated frame counts, e.g. 5e5,2e6") from None
    if budgets and budgets[0] <= 0:
        raise SystemExit(f"--budgets {args.budgets!r}: frame budgets must be positive")
    args.out.mkdir(parents=True, exist_ok=True)
    if args.floor:
        if args.suite != "capture":
            raise SystemExit("--floor: the capture suite's tracks clips only")
        print(floor_table(make_clips(args.out, names, args.suite), names, args.embodiment, args.overrides))
        return
    if not args.table_only:
        clips = make_clips(args.out, names, args.suite)
        jobs = [(n, m, k) for k in seeds for n in names for m in methods]
        print(f"transfer suite {args.suite}: {len(jobs)} runs, {args.jobs} at a time, {args.frames} frames each")
        with ThreadPoolExecutor(args.jobs) as pool:
            list(pool.map(lambda job: run_one(clips, args.out, *job, args), jobs))
    print(table(args.out, names, args.suite, seeds))
    if args.per_clip:
        print()
        print(per_clip_table(args.out, names, seeds))
        print()
        print(common_passes_table(args.out, names, seeds))
    if budgets:
        print()
        print(budget_table(args.out, names, seeds, budgets))


if __name__ == "__main__":
    main()
