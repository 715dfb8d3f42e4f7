"""CPUBackend (mujoco.batch) per-simulation model fields."""

import torch

from maniptrans.data.objects import RigidObject, make_mesh
from maniptrans.embodiments import load_embodiment
from maniptrans.sim.cpu import CPUBackend
from maniptrans.sim.scene import build_scene


def test_per_simulation_gravity_acts_from_the_next_step():
    """Each simulation falls with its own gravity (no model-constant recomputation needed), and the
    gravity-compensated hand stays put under every one of them."""
    box = RigidObject.from_mesh("box", make_mesh("box", [0.05, 0.05, 0.05]))
    scene = build_scene(load_embodiment("mano"), ("right",), [box])
    m, ob, hand = scene.model, scene.objects["box"], scene.hands["right"]
    n = 3
    b = CPUBackend(m, n, nthread=1)
    qpos = torch.as_tensor(m.qpos0).repeat(n, 1)
    qpos[:, ob.qpos.start : ob.qpos.start + 3] = torch.tensor([0.4, 0.4, 0.6], dtype=torch.float64)  # in the air
    b.reset(torch.arange(n), qpos, torch.zeros(n, m.nv, dtype=torch.float64))
    gravity = torch.tensor([[0.0, 0.0, -9.81], [0.0, 0.0, -3.0], [2.0, -1.0, -5.0]], dtype=torch.float64)
    b.set_gravity(gravity)
    root0 = b.qpos[:, hand.qpos_root.start : hand.qpos_root.start + 3].clone()
    steps = 12
    for _ in range(steps):
        assert not b.step().any()
    accel = b.qvel[:, ob.dof.start : ob.dof.start + 3] / (steps * m.opt.timestep)
    assert torch.allclose(accel, gravity, rtol=1e-3, atol=1e-3), accel
    root = b.qpos[:, hand.qpos_root.start : hand.qpos_root.start + 3]
    assert (root - root0).abs().max() < 1e-3


def test_nan_control_counts_as_divergence_in_that_simulation_only():
    """MuJoCo zeroes a NaN control, warns and carries on, so the state stays finite: its warning marks it."""
    scene = build_scene(load_embodiment("mano"), ("right",), [])
    m = scene.model
    b = CPUBackend(m, 3, nthread=1)
    b.reset(torch.arange(3), torch.as_tensor(m.qpos0).repeat(3, 1), torch.zeros(3, m.nv, dtype=torch.float64))
    assert not b.step(2).any()
    b.ctrl[1, 0] = float("nan")
    assert b.step(2).tolist() == [False, True, False]
    assert torch.isfinite(b.qpos).all()  # nothing else would have seen it
    assert b.step(2).tolist() == [False, True, False]  # it warns again while the control stays NaN
    b.ctrl[1, 0] = 0.0
    assert not b.step(2).any()  # no new warning: the one counted before is not counted again
    b.ctrl[2, 0] = float("nan")
    assert b.step(2).tolist() == [False, False, True]
    b.ctrl[2, 0] = 0.0
    b.reset(torch.tensor([1]), torch.as_tensor(m.qpos0)[None], torch.zeros(1, m.nv, dtype=torch.float64))
    assert not b.step(2).any()  # the reset cleared it


def test_mujoco_warnings_go_to_the_log_not_a_file(tmp_path, monkeypatch, caplog):
    import mujoco

    from maniptrans.sim.mujoco_log import route_mujoco_warnings

    monkeypatch.chdir(tmp_path)
    previous = mujoco.get_mju_user_warning()
    try:
        sink = route_mujoco_warnings()
        assert route_mujoco_warnings() is sink
        scene = build_scene(load_embodiment("mano"), ("right",), [])
        b = CPUBackend(scene.model, 2, nthread=2)
        b.ctrl[0, 0] = float("nan")
        with caplog.at_level("WARNING", logger="maniptrans.mujoco"):
            assert b.step(1).tolist() == [True, False]
        assert "MuJoCo warning #1: Nan, Inf or huge value in CTRL" in caplog.text
        assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    finally:
        mujoco.set_mju_user_warning(previous)
