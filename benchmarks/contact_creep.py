"""How fast a squeezed object slides out of a grip under each contact setting, and what the setting costs.

A 30 x 20 x 20 cm box of 1 kg is held between two plates pushed inward with ``--forces`` newtons each, under
gravity, with the project's physics options and friction (plates: the hand friction, box: the object friction, as
in every scene; ``maniptrans.sim.grip_probe``). After 1 s of settling the box's fall over the next 2 s is
reported as a slide speed (cm/s): a firm grip should give 0. Then the bimanual Inspire scene with a box
(``physics_throughput.py``'s) is stepped single-threaded under each setting, and its steps/s are printed next to
the default's, measured side by side in one run.

MuJoCo's contacts are soft: with pyramidal cones, ``impratio`` 1 and no noslip solver (MuJoCo's defaults) a
grasped object creeps out of the grip at a speed that more squeeze does not reduce; MuJoCo recommends elliptic cones
with a larger ``impratio`` for grasping, and ``noslip_iterations`` removes the slip (the project's default: 10).

Usage: python benchmarks/contact_creep.py [--forces 5 20] [--settings "" "sim.cone=elliptic sim.impratio=10" ...]
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np
from omegaconf import OmegaConf
from physics_throughput import scene_model

from maniptrans.config import SimConfig
from maniptrans.embodiments import Embodiment, load_embodiment
from maniptrans.sim.grip_probe import slide_speed

DEFAULT_SETTINGS = (
    "",  # the project's default: the noslip solver, 10 iterations
    "sim.noslip_iterations=0",  # MuJoCo's defaults
    "sim.noslip_iterations=0 sim.cone=elliptic sim.impratio=10",
    "sim.noslip_iterations=5",
)


def sim_config(setting: str) -> SimConfig:
    """``SimConfig`` with ``setting``'s ``sim.<key>=<value>`` overrides (space-separated) applied."""
    overrides = [o.removeprefix("sim.") for o in setting.split()]
    cfg = OmegaConf.merge(OmegaConf.structured(SimConfig), OmegaConf.from_dotlist(overrides))
    return OmegaConf.to_object(cfg)


def scene_steps_per_s(emb: Embodiment, sim: SimConfig, nstep: int) -> float:
    """Single-thread ``mj_step`` rate of the bimanual scene of ``emb`` with a box under ``sim``."""
    model, ctrl = scene_model(emb, sim)
    data = mujoco.MjData(model)
    data.ctrl[:] = ctrl
    mujoco.mj_step(model, data, nstep=20)
    t = time.perf_counter()
    mujoco.mj_step(model, data, nstep=nstep)
    return nstep / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--forces", type=float, nargs="+", default=[5.0, 20.0], help="squeeze per plate (N)")
    ap.add_argument("--settings", nargs="+", default=list(DEFAULT_SETTINGS), help='"" is the project default')
    ap.add_argument("--steps", type=int, default=2000, help="scene steps timed per setting and round")
    ap.add_argument("--rounds", type=int, default=3, help="alternating timing rounds (medians printed)")
    args = ap.parse_args()
    sims = {s: sim_config(s) for s in args.settings}
    rates: dict[str, list[float]] = {s: [] for s in sims}
    emb = load_embodiment("inspire")
    for _ in range(args.rounds):
        for s, sim in sims.items():
            rates[s].append(scene_steps_per_s(emb, sim, args.steps))
    base = float(np.median(rates[args.settings[0]]))
    head = " | ".join(f"slide at {f:g} N (cm/s)" for f in args.forces)
    print(f"| setting | {head} | scene steps/s | vs {args.settings[0] or 'the default'} |")
    print("|---|" + "---:|" * (len(args.forces) + 2))
    for s, sim in sims.items():
        speeds = " | ".join(f"{slide_speed(sim, f):.2f}" for f in args.forces)
        rate = float(np.median(rates[s]))
        print(f"| {s or 'default (noslip 10)'} | {speeds} | {rate:,.0f} | x{rate / base:.2f} |")


if __name__ == "__main__":
    main()
