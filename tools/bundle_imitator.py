"""Make a trained imitator checkpoint into the bundled ``embodiments/<hand>/imitator_<side>.pt``.

Keeps what the residual stage needs (the actor network with its observation normaliser, the checkpoint's meta)
and a training summary from the run's ``result.json``; drops the critic and the optimiser state. The config is
kept for provenance, without machine paths.

Usage: python tools/bundle_imitator.py <imitator run dir> [--out embodiments/<hand>/imitator_<side>.pt]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from maniptrans.rl.checkpoint import load_checkpoint, save_checkpoint

ROOT = Path(__file__).resolve().parents[1]


def _strip_paths(value):
    """Config values without absolute paths (replaced by their last two parts)."""
    if isinstance(value, dict):
        return {k: _strip_paths(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_strip_paths(v) for v in value]
    if isinstance(value, str) and value.startswith("/"):
        return "/".join(Path(value).parts[-2:])
    return value


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path, help="an imitator run directory (with result.json)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    result_path = args.run_dir / "result.json"
    if not result_path.exists():
        raise SystemExit(f"{result_path}: not found (is {args.run_dir} a finished imitator run?)")
    result = json.loads(result_path.read_text())
    ck = load_checkpoint(result["checkpoint"])
    meta = ck["meta"]
    if meta.get("task") != "imitator":
        raise SystemExit(f"{result['checkpoint']}: a '{meta.get('task')}' checkpoint, expected an imitator")
    out = args.out or ROOT / "embodiments" / meta["embodiment"] / f"imitator_{meta['side']}.pt"
    summary = {
        k: result[k] for k in ("frames", "iterations", "wall_s", "frames_per_s", "eval_initial", "eval") if k in result
    }
    payload = {
        "format": ck["format"],
        "meta": {**meta, "training": summary},
        "actor_net": ck["actor_net"],
        "ppo_state": {"iteration": ck["ppo_state"]["iteration"], "frames": ck["ppo_state"]["frames"]},
        "config": _strip_paths(ck["config"]),
    }
    save_checkpoint(out, payload)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB): {json.dumps(summary)}")


if __name__ == "__main__":
    main()
