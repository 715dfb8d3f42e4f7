"""Physics steps/s of the MuJoCo-Warp backend (GPU) against the CPU backend, with a CPU/Warp parity check.

Scene: bimanual (right + left) Inspire hands with a 5 cm box on the table, built by ``maniptrans.sim.scene``;
fingers driven to random in-limit targets, a small downward wrist force. Prints steps/s (worlds x physics steps per
second of wall time) for ``WarpBackend`` at each ``--num-envs`` and for ``CPUBackend`` at ``--cpu-envs`` (all cores),
then the largest ``|qpos|`` difference between the two after ``--parity-steps`` steps from the same state.

On a GPU machine (defaults: Warp at 1024, 4096 and 8192 worlds, CUDA graphs on)::

    python benchmarks/gpu_backend.py

Anywhere (Warp's CPU device, small and quick; the first run compiles MuJoCo-Warp's kernels, about two minutes)::

    python benchmarks/gpu_backend.py --device cpu --num-envs 4 --steps 10 --cpu-envs 4 --parity-envs 2
"""

from __future__ import annotations

import argparse
import os
import time

import torch
import warp as wp

wp.config.quiet = True

import mujoco_warp  # noqa: E402

from maniptrans.data.objects import RigidObject, make_mesh  # noqa: E402
from maniptrans.embodiments import load_embodiment  # noqa: E402
from maniptrans.sim.backend import SimBackend  # noqa: E402
from maniptrans.sim.cpu import CPUBackend  # noqa: E402
from maniptrans.sim.scene import Scene, build_scene  # noqa: E402
from maniptrans.sim.warp import WarpBackend  # noqa: E402


def make_scene(embodiment: str) -> Scene:
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.05]))
    return build_scene(load_embodiment(embodiment), ("right", "left"), [box])


def controls(scene: Scene, n: int, seed: int = 0) -> torch.Tensor:
    """``(n, nu)`` float64: random in-limit finger targets, -0.2 (of the wrist force range) along z."""
    g = torch.Generator().manual_seed(seed)
    ctrl = torch.zeros(n, scene.model.nu, dtype=torch.float64)
    for h in scene.hands.values():
        lo, hi = h.hand.joint_limits.double().T
        ctrl[:, h.joint_actuators] = lo + (hi - lo) * torch.rand(n, len(lo), generator=g, dtype=torch.float64)
        ctrl[:, h.wrist_actuators[2]] = -0.2
    return ctrl


def start(backend: SimBackend, scene: Scene) -> None:
    """Reset every world to the scene's default state and set the benchmark controls."""
    n, m = backend.num_envs, scene.model
    qpos = torch.as_tensor(scene.default_qpos()).repeat(n, 1)
    backend.reset(torch.arange(n, device=backend.device), qpos, torch.zeros(n, m.nv, dtype=torch.float64))
    backend.ctrl[:] = controls(scene, n).to(backend.ctrl)


def sync(backend: SimBackend) -> None:
    if backend.device.type == "cuda":
        torch.cuda.synchronize(backend.device)


def steps_per_s(backend: SimBackend, scene: Scene, steps: int, nsub: int, warmup: int = 3) -> tuple[float, int]:
    """Worlds x physics steps per second over ``steps`` calls of ``step(nsub)``, and the worlds that diverged."""
    start(backend, scene)
    for _ in range(warmup):  # compile, then capture the CUDA graph
        backend.step(nsub)
    sync(backend)
    diverged = torch.zeros(backend.num_envs, dtype=torch.bool, device=backend.device)
    t = time.perf_counter()
    for _ in range(steps):
        diverged |= backend.step(nsub)
    sync(backend)
    elapsed = time.perf_counter() - t
    return backend.num_envs * steps * nsub / elapsed, int(diverged.sum())


def parity(scene: Scene, n: int, steps: int, device: str, **kw) -> dict[str, float]:
    """Largest differences between CPU and Warp after ``steps`` steps from the same state and controls."""
    cpu, gpu = CPUBackend(scene.model, n), WarpBackend(scene.model, n, device=device, **kw)
    for b in (cpu, gpu):
        start(b, scene)
        for _ in range(steps):
            b.step()
    sync(gpu)

    def err(a: torch.Tensor, b: torch.Tensor) -> float:
        return (a.double() - b.double().cpu()).abs().max().item()

    obj = next(iter(scene.objects.values()))
    return {
        "qpos": err(cpu.qpos, gpu.qpos),
        "xpos (m)": err(cpu.xpos, gpu.xpos),
        "object xpos (m)": err(cpu.xpos[:, obj.body], gpu.xpos[:, obj.body]),
        "sensordata": err(cpu.sensordata, gpu.sensordata),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--embodiment", default="inspire")
    ap.add_argument("--device", default=None, help="Warp device (default: cuda if available, else cpu)")
    ap.add_argument("--num-envs", type=int, nargs="+", default=[1024, 4096, 8192], help="Warp world counts")
    ap.add_argument("--cpu-envs", type=int, default=256, help="CPUBackend simulations (0: skip)")
    ap.add_argument("--steps", type=int, default=200, help="timed step() calls per configuration")
    ap.add_argument("--nsub", type=int, default=1, help="physics steps per step() call")
    ap.add_argument("--parity-envs", type=int, default=16)
    ap.add_argument("--parity-steps", type=int, default=50)
    ap.add_argument("--nconmax", type=int, default=None)
    ap.add_argument("--njmax", type=int, default=None)
    ap.add_argument("--reuse-stages", action="store_true", help="WarpBackend(reuse_stages=True)")
    ap.add_argument("--no-graph", action="store_true", help="step eagerly (no CUDA graphs)")
    args = ap.parse_args()

    wp.init()
    device = args.device or ("cuda" if wp.is_cuda_available() else "cpu")
    kw = dict(nconmax=args.nconmax, njmax=args.njmax, cuda_graph=not args.no_graph, reuse_stages=args.reuse_stages)
    scene = make_scene(args.embodiment)
    m = scene.model
    dev = wp.get_device(device)
    print(
        f"bimanual {args.embodiment} + box: nq {m.nq}, nv {m.nv}, nu {m.nu}, ngeom {m.ngeom}, "
        f"timestep {m.opt.timestep:.5f} s, nsub {args.nsub}"
    )
    print(
        f"warp {wp.__version__}, mujoco_warp {mujoco_warp.__version__}, device {dev.alias} ({dev.name}); "
        f"{os.cpu_count()} CPUs; reuse_stages={args.reuse_stages}, cuda_graph={not args.no_graph}"
    )
    print(f"{'backend':<10}{'num_envs':>10}{'steps/s':>16}{'diverged':>10}{'nconmax':>9}{'njmax':>7}")
    for n in args.num_envs:
        backend = WarpBackend(m, n, device=device, **kw)
        rate, bad = steps_per_s(backend, scene, args.steps, args.nsub)
        lost = int((backend.overflow != 0).sum())
        note = f"  ({lost} worlds overflowed: raise --nconmax/--njmax)" if lost else ""
        print(f"{'warp':<10}{n:>10}{rate:>16,.0f}{bad:>10}{backend.nconmax:>9}{backend.njmax:>7}{note}")
        del backend
    if args.cpu_envs:
        rate, bad = steps_per_s(CPUBackend(m, args.cpu_envs), scene, max(args.steps // 4, 1), args.nsub)
        print(f"{'cpu':<10}{args.cpu_envs:>10}{rate:>16,.0f}{bad:>10}")
    errs = parity(scene, args.parity_envs, args.parity_steps, device, **kw)
    print(f"parity CPU vs Warp after {args.parity_steps} steps, {args.parity_envs} worlds (max |difference|):")
    for k, v in errs.items():
        print(f"  {k:<18}{v:.2e}")


if __name__ == "__main__":
    main()
