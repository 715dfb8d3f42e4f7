"""WarpBackend (MuJoCo-Warp, on Warp's CPU device) against CPUBackend (C MuJoCo) on a MANO hand + box scene.

Tolerances: Warp computes in float32 (C MuJoCo in float64) and has its own collision pipeline and solver (its
solver tolerance is raised to >= 1e-6), so agreement is float32 round-off amplified by contact events: a finger
knocking the box changes its spin slightly, and a contact that is just forming is found one step apart. Measured over
40 steps (3 worlds): |dqpos| <= 1.2e-4 (the box quaternion, after a finger hit), |dxpos| <= 7e-6 m, contact-sensor
force |df| <= 5e-3 N (at a contact forming; 1e-4 N otherwise). Asserted with a ~4-10x margin: qpos 1e-3, xpos
1e-4 m, contact-sensor forces 2e-2 N + 5 % relative, contact counts within 1. These run without the noslip solver
(``sim.noslip_iterations=0``); with it (the default, 10 iterations) MuJoCo-Warp's noslip stage resolves a finger
hitting the box differently: |dqpos| jumps from 5e-4 to 7e-3 at that step and stays at 6-8e-3 over 40 steps
(the same with 50 iterations), asserted below at 2e-2.

Run time: ~12 s once MuJoCo-Warp's CPU kernels are in Warp's kernel cache (``~/.cache/warp``, or
``$WARP_CACHE_PATH``); the first run on a machine compiles them, ~100 s in all. Not marked slow for that one-time cost.
"""

from __future__ import annotations

import pytest
import torch

pytest.importorskip("mujoco_warp", reason="mujoco_warp (MuJoCo-Warp) is not installed: pip install mujoco-warp")

import warp as wp  # noqa: E402

from maniptrans.config import SimConfig  # noqa: E402
from maniptrans.data.objects import RigidObject, make_mesh  # noqa: E402
from maniptrans.embodiments import load_embodiment  # noqa: E402
from maniptrans.sim.backend import TIME_ORIGIN  # noqa: E402
from maniptrans.sim.cpu import CPUBackend  # noqa: E402
from maniptrans.sim.scene import build_scene  # noqa: E402
from maniptrans.sim.warp import WarpBackend  # noqa: E402

wp.config.quiet = True

N = 3
QPOS_TOL = 1e-3  # rad or m (quaternion components)
XPOS_TOL = 1e-4  # m
FORCE_ATOL, FORCE_RTOL = 2e-2, 0.05  # N, relative


NOSLIP_QPOS_TOL = 2e-2  # with the noslip solver (see above)


def _scene(noslip_iterations: int):
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.05]))
    return build_scene(load_embodiment("mano"), ("right",), [box], SimConfig(noslip_iterations=noslip_iterations))


@pytest.fixture(scope="module")
def scene():
    return _scene(0)


def _initial_state(scene, drop=(0.0, 0.02, 0.05), vx=(0.0, 0.3, -0.2)):
    """``(N, nq)``, ``(N, nv)``: the box dropped from ``drop`` m above the table, sliding at ``vx`` m/s."""
    m, ob = scene.model, scene.objects["box"]
    qpos = torch.as_tensor(m.qpos0).repeat(N, 1)
    qpos[:, ob.qpos.start + 2] += torch.tensor(drop, dtype=torch.float64)
    qvel = torch.zeros(N, m.nv, dtype=torch.float64)
    qvel[:, ob.dof.start] = torch.tensor(vx, dtype=torch.float64)
    return qpos, qvel


def _controls(scene, seed=0) -> torch.Tensor:
    """``(N, nu)``: fingers to random in-limit targets, a small downward wrist force."""
    m, h = scene.model, scene.hands["right"]
    g = torch.Generator().manual_seed(seed)
    lo, hi = h.hand.joint_limits.double().T
    ctrl = torch.zeros(N, m.nu, dtype=torch.float64)
    ctrl[:, h.joint_actuators] = lo + (hi - lo) * torch.rand(N, len(lo), generator=g, dtype=torch.float64)
    ctrl[:, h.wrist_actuators[2]] = -0.3
    return ctrl


def _pair(scene, reuse_stages=False):
    m = scene.model
    cpu, gpu = CPUBackend(m, N), WarpBackend(m, N, device="cpu", reuse_stages=reuse_stages)
    ids = torch.arange(N)
    qpos, qvel = _initial_state(scene)
    for b in (cpu, gpu):
        b.reset(ids, qpos, qvel)
        b.ctrl[:] = _controls(scene).to(b.ctrl)
    return cpu, gpu


def _err(a: torch.Tensor, b: torch.Tensor) -> float:
    return (a.double().cpu() - b.double().cpu()).abs().max().item()


def _assert_close(cpu: CPUBackend, gpu: WarpBackend, scene, worlds=slice(None)) -> None:
    assert _err(cpu.qpos[worlds], gpu.qpos[worlds]) < QPOS_TOL
    assert _err(cpu.xpos[worlds], gpu.xpos[worlds]) < XPOS_TOL
    sensors = scene.hands["right"].contact_sensors[:, 0]  # [found, fx, fy, fz] per contact body
    for adr in sensors:
        found_c, found_g = cpu.sensordata[worlds, adr], gpu.sensordata[worlds, adr].double()
        assert (found_c - found_g).abs().max() <= 1  # a contact forming may be found one step apart
        fc, fg = cpu.sensordata[worlds, adr + 1 : adr + 4], gpu.sensordata[worlds, adr + 1 : adr + 4].double()
        assert torch.allclose(fg, fc, atol=FORCE_ATOL, rtol=FORCE_RTOL), (fc, fg)


def test_views_dtypes_and_shapes(scene):
    m = scene.model
    gpu = WarpBackend(m, N, device="cpu")
    assert gpu.device == torch.device("cpu")
    shapes = {
        "qpos": (N, m.nq),
        "qvel": (N, m.nv),
        "ctrl": (N, m.nu),
        "xpos": (N, m.nbody, 3),
        "xquat": (N, m.nbody, 4),
        "xipos": (N, m.nbody, 3),
        "site_xpos": (N, m.nsite, 3),
        "cvel": (N, m.nbody, 6),
        "actuator_force": (N, m.nu),
        "sensordata": (N, m.nsensordata),
        "time": (N,),
    }
    for name, shape in shapes.items():
        t = getattr(gpu, name)
        assert t.shape == shape and t.dtype == torch.float32, name
    gpu.qpos[1, 0] += 0.25  # a live view: the write reaches the simulator
    assert abs(float(gpu.d.qpos.numpy()[1, 0]) - float(gpu.qpos[1, 0])) == 0.0


@pytest.mark.parametrize("reuse_stages", [False, True])
def test_rollout_matches_cpu_backend_with_contacts_and_friction(scene, reuse_stages):
    cpu, gpu = _pair(scene, reuse_stages)
    box_geoms = torch.tensor([scene.model.body_geomadr[scene.objects["box"].body]])
    friction = torch.tensor([[0.2], [0.6], [1.0]], dtype=torch.float64)  # (N, 1): per-world box friction
    cpu.set_geom_friction(box_geoms, friction)
    gpu.set_geom_friction(box_geoms, friction)
    assert torch.allclose(gpu.geom_friction[:, box_geoms[0], 0].double(), friction[:, 0], atol=1e-6)
    _assert_close(cpu, gpu, scene)
    touched = torch.zeros(N, dtype=torch.bool)
    for k in range(40):
        assert not cpu.step().any() and not gpu.step().any()
        assert _err(cpu.time, gpu.time) < 1e-5
        if k % 4 == 3:
            _assert_close(cpu, gpu, scene)
        sensors = scene.hands["right"].contact_sensors[:, 0]
        touched |= (cpu.sensordata[:, sensors] > 0).any(-1)
    assert touched.any(), "the rollout should bring fingers into contact with the box"
    assert _err(cpu.actuator_force, gpu.actuator_force) < 1e-3
    assert int(gpu.overflow.abs().sum()) == 0
    # the box slid at different speeds on the table: friction differs per world
    vx = gpu.qvel[:, scene.objects["box"].dof.start]
    assert _err(cpu.qvel[:, scene.objects["box"].dof.start], vx) < 1e-2


def test_rollout_with_the_noslip_solver_stays_close():
    scene = _scene(10)
    cpu, gpu = _pair(scene)
    worst = 0.0
    for _ in range(40):
        assert not cpu.step().any() and not gpu.step().any()
        worst = max(worst, _err(cpu.qpos, gpu.qpos))
    assert gpu.m.opt.noslip_iterations == 10
    assert worst < NOSLIP_QPOS_TOL
    assert _err(cpu.xpos, gpu.xpos) < 1e-2  # m: every body within 1 cm


def test_multiple_substeps_match(scene):
    cpu, gpu = _pair(scene)
    for _ in range(4):
        cpu.step(5)
        gpu.step(5)
    assert _err(cpu.time, gpu.time) < 1e-5
    _assert_close(cpu, gpu, scene)


def test_reset_sets_state_time_and_derived_fields(scene):
    cpu, gpu = _pair(scene)
    for _ in range(10):
        cpu.step()
        gpu.step()
    other = gpu.qpos[[0, 2]].clone()
    qpos, qvel = _initial_state(scene, drop=(0.1, 0.1, 0.1), vx=(0.0, 0.0, 0.0))
    ids = torch.tensor([1])
    for b in (cpu, gpu):
        b.reset(ids, qpos[ids], qvel[ids])
    assert torch.equal(gpu.qpos[[0, 2]], other)  # the other worlds are untouched
    assert torch.allclose(gpu.qpos[1].double(), qpos[1], atol=1e-6)
    assert torch.equal(gpu.qvel[1], torch.zeros_like(gpu.qvel[1]))
    assert float(gpu.time[1]) == TIME_ORIGIN and float(gpu.time[0]) != TIME_ORIGIN
    assert torch.equal(gpu.ctrl[1], torch.zeros_like(gpu.ctrl[1]))  # MuJoCo's reset clears controls
    assert torch.equal(gpu.actuator_force[1], torch.zeros_like(gpu.actuator_force[1]))
    _assert_close(cpu, gpu, scene)  # positions recomputed at the new state
    assert _err(cpu.sensordata, gpu.sensordata) < FORCE_ATOL
    ctrl = _controls(scene, seed=1)
    for b in (cpu, gpu):
        b.ctrl[ids] = ctrl[ids].to(b.ctrl)
    for _ in range(10):
        cpu.step()
        gpu.step()
    _assert_close(cpu, gpu, scene)
    assert gpu.reset(torch.zeros(0, dtype=torch.long), qpos[:0], qvel[:0]) is None  # empty reset: a no-op


def test_forward_recomputes_positions(scene):
    cpu, gpu = _pair(scene)
    ob = scene.objects["box"]
    for b in (cpu, gpu):
        b.qpos[:, ob.qpos.start] += 0.05
        b.forward()
    assert _err(gpu.xpos[:, ob.body], cpu.xpos[:, ob.body]) < XPOS_TOL
    assert _err(gpu.xpos[:, ob.body, 0], cpu.qpos[:, ob.qpos.start]) < XPOS_TOL


def test_state_writes_between_steps_act_at_once(scene):
    """As on the CPU backend, a step starts from the current qpos/qvel, written or not through reset()."""
    cpu, gpu = _pair(scene)
    ob = scene.objects["box"]
    for _ in range(3):
        cpu.step()
        gpu.step()
    for b in (cpu, gpu):
        b.qpos[:, ob.qpos.start + 2] += 0.03
        b.qvel[:, ob.dof.start + 1] = 0.2
    cpu.step()
    gpu.step()
    _assert_close(cpu, gpu, scene)
    assert torch.allclose(gpu.qvel[:, ob.dof].double(), cpu.qvel[:, ob.dof], rtol=1e-2, atol=1e-3)


@pytest.mark.parametrize("reuse_stages", [False, True])
def test_set_gravity_per_world_free_fall(scene, reuse_stages):
    m, ob = scene.model, scene.objects["box"]
    gpu = WarpBackend(m, N, device="cpu", reuse_stages=reuse_stages)
    qpos = torch.as_tensor(m.qpos0).repeat(N, 1)
    qpos[:, ob.qpos.start : ob.qpos.start + 3] = torch.tensor([0.4, 0.4, 0.6], dtype=torch.float64)  # in the air
    gpu.reset(torch.arange(N), qpos, torch.zeros(N, m.nv))
    gravity = torch.tensor([[0.0, 0.0, -9.81], [0.0, 0.0, -3.0], [2.0, -1.0, -5.0]])
    gpu.set_gravity(gravity)
    assert torch.equal(gpu.gravity, gravity)
    nstep = 12
    v0 = gpu.qvel[:, ob.dof.start : ob.dof.start + 3].clone()
    x0 = gpu.qpos[:, ob.qpos.start : ob.qpos.start + 3].clone()
    for _ in range(nstep):
        assert not gpu.step().any()
    t = nstep * m.opt.timestep
    v = gpu.qvel[:, ob.dof.start : ob.dof.start + 3]
    accel = (v - v0) / t
    assert torch.allclose(accel, gravity, rtol=1e-3, atol=1e-3), accel
    # semi-implicit Euler: x(t) = x0 + g dt^2 n (n + 1) / 2
    x = gpu.qpos[:, ob.qpos.start : ob.qpos.start + 3]
    expected = x0 + gravity * m.opt.timestep**2 * nstep * (nstep + 1) / 2
    assert torch.allclose(x, expected, atol=1e-5)
    # the hand is gravity-compensated under every world's gravity: it stays put
    root = scene.hands["right"].qpos_root
    assert _err(gpu.qpos[:, root.start : root.start + 3], qpos[:, root.start : root.start + 3]) < 1e-3


def test_nan_in_one_world_is_reported_diverged_and_isolated(scene):
    cpu, gpu = _pair(scene)
    for _ in range(5):
        cpu.step()
        gpu.step()
    ob = scene.objects["box"]
    for b in (cpu, gpu):
        b.qvel[1, ob.dof.start] = float("nan")
    assert cpu.step().tolist() == [False, True, False]
    assert gpu.step().tolist() == [False, True, False]
    for _ in range(5):
        cpu.step()
        gpu.step()
    _assert_close(cpu, gpu, scene, worlds=[0, 2])  # the other worlds are unaffected
    qpos, qvel = _initial_state(scene)
    gpu.reset(torch.tensor([1]), qpos[[1]], qvel[[1]])
    assert not gpu.step().any()  # a reset world is healthy again


def test_tracking_env_on_warp_reads_the_same_state_as_on_cpu():
    """The residual env on both backends, the same actions: its state read (point sites, cvel, contact sensors)
    agrees within the backends' tolerances, and TorchRL's spec check passes on Warp."""
    from torchrl.envs.utils import check_env_specs

    from maniptrans.config import EnvConfig, SimConfig
    from maniptrans.envs.tracking import TrackingEnv
    from tests.sequences import fk_sequence

    seq = fk_sequence(("right",), T=20, with_object=True)
    cfg = EnvConfig(task="residual", num_envs=2, training=False)
    envs = [
        TrackingEnv(load_embodiment("mano"), [seq], cfg, SimConfig(), backend_cls=cls) for cls in (None, WarpBackend)
    ]
    assert isinstance(envs[1].backend, WarpBackend)
    tds = [env.reset() for env in envs]
    g = torch.Generator().manual_seed(0)
    for _ in range(4):
        action = (torch.rand(2, envs[0].action_dim, generator=g) * 2 - 1) * 0.3
        tds = [env.step(td.set("action", action))["next"] for env, td in zip(envs, tds, strict=True)]
    cpu, gpu = (env.reader.read(env.backend, None) for env in envs)
    assert _err(cpu.points, gpu.points) < 1e-3 and _err(cpu.tips, gpu.tips) < 1e-3  # m
    assert _err(cpu.root_ang_vel, gpu.root_ang_vel) < 1e-2 and _err(cpu.obj_ang_vel, gpu.obj_ang_vel) < 1e-2  # rad/s
    assert cpu.root_ang_vel.abs().max() > 1e-3  # the wrists do turn
    check_env_specs(envs[1], seed=0)
