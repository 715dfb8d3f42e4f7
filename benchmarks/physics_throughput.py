"""Raw MuJoCo physics steps/s: the project's primitive hand URDFs vs the vendor mesh models, side by side.

Scene: bimanual (right + left) hand with one box on the table, built by ``maniptrans.sim.scene``; fingers
driven to random in-limit targets. Measured with ``mujoco.batch.Batch`` (all threads) and a single-thread
``mj_step`` loop, in one run, and printed as steps/s and the primitive/vendor ratio.

Usage: python benchmarks/physics_throughput.py [--embodiment inspire] [--nsim 256] [--reference ../shared]
"""

from __future__ import annotations

import argparse
import copy
import os
import time
from pathlib import Path

import mujoco
import mujoco.batch
import numpy as np

from maniptrans.config import SimConfig
from maniptrans.data.objects import RigidObject, make_mesh
from maniptrans.embodiments import Embodiment, load_embodiment
from maniptrans.sim.scene import build_scene

VENDOR = {
    "inspire": (
        "assets/hands/inspire/inspire_hand_right.urdf",
        "assets/hands/inspire/inspire_hand_left.urdf",
    ),
    "shadow": (
        "assets/hands/shadow/dexurdf/shadow_hand_right_woarm.urdf",
        "assets/hands/shadow/dexurdf/shadow_hand_left_woarm.urdf",
    ),
    "allegro": (
        "assets/hands/allegro/dexurdf/allegro_hand_right.urdf",
        "assets/hands/allegro/dexurdf/allegro_hand_left.urdf",
    ),
}


def scene_model(emb: Embodiment, sim: SimConfig | None = None) -> tuple[mujoco.MjModel, np.ndarray]:
    """The bimanual scene with a box under ``sim`` (default settings when None) and random in-limit finger targets."""
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.08]))
    scene = build_scene(emb, ("right", "left"), [box], sim)
    rng = np.random.default_rng(0)
    ctrl = np.zeros(scene.model.nu)
    for h in scene.hands.values():
        lo, hi = h.hand.joint_limits.numpy().T
        ctrl[h.joint_actuators] = rng.uniform(lo, hi)
    return scene.model, ctrl


def batch_steps_per_s(model: mujoco.MjModel, ctrl: np.ndarray, nsim: int, nstep: int) -> float:
    batch = mujoco.batch.Batch(model, nsim, nthread=0, persistent=True)
    batch.bind("ctrl")[:] = ctrl
    batch.step(nstep=10)  # warm-up
    t = time.perf_counter()
    batch.step(nstep=nstep)
    return nsim * nstep / (time.perf_counter() - t)


def serial_steps_per_s(model: mujoco.MjModel, ctrl: np.ndarray, nstep: int) -> float:
    data = mujoco.MjData(model)
    data.ctrl[:] = ctrl
    t = time.perf_counter()
    for _ in range(nstep):
        mujoco.mj_step(model, data)
    return nstep / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--embodiment", default="inspire", choices=sorted(VENDOR))
    ap.add_argument("--nsim", type=int, default=256)
    ap.add_argument("--nstep", type=int, default=200)
    ap.add_argument("--reference", default=str(Path(__file__).resolve().parents[2] / "shared"))
    args = ap.parse_args()
    ref = Path(args.reference)
    ours = load_embodiment(args.embodiment)
    vendor_cfg = copy.deepcopy(ours.cfg)
    vendor_cfg.right.urdf, vendor_cfg.left.urdf = (str(ref / p) for p in VENDOR[args.embodiment])
    if not Path(vendor_cfg.right.urdf).exists():
        raise SystemExit(f"vendor model not found under {ref}; pass --reference <folder with assets/hands>")
    vendor = Embodiment(vendor_cfg, "vendor").validate()
    print(
        f"bimanual {args.embodiment} + 1 box, nsim={args.nsim}, {os.cpu_count()} CPUs, "
        f"timestep {SimConfig().timestep:.4f} s"
    )
    rows = {}
    for label, emb in (("project (primitives)", ours), ("vendor (meshes)", vendor)):
        model, ctrl = scene_model(emb)
        rows[label] = (
            batch_steps_per_s(model, ctrl, args.nsim, args.nstep),
            serial_steps_per_s(model, ctrl, args.nstep * 5),
            model.ngeom,
        )
    print(f"{'model':<24}{'ngeom':>7}{'batch steps/s':>16}{'1-thread steps/s':>18}")
    for label, (b, s, ng) in rows.items():
        print(f"{label:<24}{ng:>7}{b:>16,.0f}{s:>18,.0f}")
    (bp, sp, _), (bv, sv, _) = rows.values()
    print(f"{'ratio project/vendor':<31}{bp / bv:>16.2f}{sp / sv:>18.2f}")


if __name__ == "__main__":
    main()
