"""A benchmark before and after a change, in one run: this checkout against a git revision, interleaved.

The baseline revision is checked out into a temporary git worktree; the benchmark script then runs alternately in
each tree (``--rounds`` times, baseline first), as a fresh process with that tree on ``PYTHONPATH``, so both see the
same machine state. Each run prints a table whose first column is a key (e.g. ``num_envs``); the medians of every
numeric column per tree are printed side by side with their ratio (this checkout / baseline); a row's key is its
leading words, its numbers (``1,234``, ``18k``, ``24%`` read as numbers) are numbered from 1 in table order.

``--scripts-from-this`` runs this checkout's benchmark scripts in both trees (each tree's package still comes from
its own ``PYTHONPATH``): a change to how a benchmark measures, compared on the code before and after it.

Usage: python benchmarks/revision_compare.py --baseline REV [--rounds 3] [--scripts-from-this] -- env_throughput.py
                                             --num-envs 256
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def parse_table(text: str) -> tuple[list[str], dict[str, list[float]]]:
    """The last whitespace table of ``text``: its header and ``{key: numeric values}`` per row (commas dropped)."""
    lines = [ln.split() for ln in text.splitlines() if ln.strip()]
    rows: dict[str, list[float]] = {}
    header: list[str] = []
    for i, cells in enumerate(lines):
        values = [_number(c) for c in cells]
        k = len(values)  # the row's key: its leading words, up to the first of the numbers that end it
        while k and values[k - 1] is not None:
            k -= 1
        if k == len(values) or (k == 0 and len(values) < 2):
            continue
        key = " ".join(cells[: max(k, 1)])
        header = header or _header_above(lines, i)
        rows[key] = [v for v in values[max(k, 1) :]]
    return header, rows


def _number(cell: str) -> float | None:
    """A table cell as a number (thousands commas and a trailing % dropped), or None."""
    text, scale = cell.replace(",", "").rstrip("%"), 1.0
    if text[-1:] in ("k", "M"):
        text, scale = text[:-1], 1e3 if text[-1] == "k" else 1e6
    try:
        return float(text) * scale
    except ValueError:
        return None


def _header_above(lines: list[list[str]], i: int) -> list[str]:
    """The line above the first numeric row (its words)."""
    return lines[i - 1] if i else []


def run(tree: Path, script: str, args: list[str], scripts: Path | None = None) -> str:
    """The output of benchmark ``script`` from ``scripts`` (default: ``tree``'s ``benchmarks/``) with ``tree``'s
    package on ``PYTHONPATH``."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run(
        [sys.executable, str((scripts or tree / "benchmarks") / script), *args],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if out.returncode:
        raise SystemExit(f"{script} failed in {tree} (rc {out.returncode}):\n{out.stdout}\n{out.stderr}")
    return out.stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", required=True, help="git revision to compare against (e.g. HEAD~3, a tag)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument(
        "--scripts-from-this",
        action="store_true",
        help="run this checkout's benchmark scripts in both trees (the baseline's package, this measurement)",
    )
    ap.add_argument("benchmark", nargs=argparse.REMAINDER, help="-- <script in benchmarks/> [its arguments]")
    args = ap.parse_args()
    bench = [a for a in args.benchmark if a != "--"]
    if not bench:
        ap.error("give the benchmark after --, e.g. -- env_throughput.py --num-envs 256")
    script, bench_args = bench[0], bench[1:]
    rev = subprocess.run(["git", "rev-parse", "--short", args.baseline], cwd=ROOT, capture_output=True, text=True)
    if rev.returncode:
        raise SystemExit(f"--baseline {args.baseline}: not a revision ({rev.stderr.strip()})")
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "baseline"
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(base), args.baseline], cwd=ROOT, check=True)
        try:
            results: dict[str, list[dict[str, list[float]]]] = {"baseline": [], "this": []}
            header: list[str] = []
            for r in range(args.rounds):
                for name, tree in (("baseline", base), ("this", ROOT)):
                    text = run(tree, script, bench_args, ROOT / "benchmarks" if args.scripts_from_this else None)
                    header, rows = parse_table(text)
                    results[name].append(rows)
                    print(f"round {r + 1}/{args.rounds} {name}: {len(rows)} rows", file=sys.stderr, flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base)], cwd=ROOT, check=False)
    print(
        f"{script} {' '.join(bench_args)}: this checkout vs {args.baseline} ({rev.stdout.strip()}), medians of "
        f"{args.rounds} interleaved runs each, {os.cpu_count()} CPUs"
    )
    print(f"the benchmark's table: {' '.join(header)}")
    print(f"{'row':>24}{'number':>8}{'baseline':>14}{'this':>14}{'this/baseline':>15}")
    for key in results["this"][0]:
        if any(key not in rows for rows in results["baseline"] + results["this"]):
            print(f"{key:>24}  (not in every run of both trees: the baseline's script may print another table)")
            continue
        if len({len(rows[key]) for rows in results["baseline"] + results["this"]}) > 1:
            print(f"{key:>24}  (its columns differ between the trees: the baseline's script prints another table)")
            for name in ("baseline", "this"):
                for rows in results[name]:
                    print(f"{name:>24}  {' '.join(f'{v:,.3f}' for v in rows[key])}")
            continue
        for c in range(len(results["this"][0][key])):
            b = statistics.median(rows[key][c] for rows in results["baseline"])
            t = statistics.median(rows[key][c] for rows in results["this"])
            ratio = t / b if b else float("nan")
            print(f"{key:>24}{c + 1:>8}{b:>14,.3f}{t:>14,.3f}{ratio:>15.3f}")


if __name__ == "__main__":
    main()
