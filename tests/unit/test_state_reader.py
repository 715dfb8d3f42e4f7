"""The env's state read (column gathers, point sites, ``cvel``) against the plain definitions from body poses."""

import pytest
import torch

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.geometry import quat_apply
from tests.sequences import fk_sequence


@pytest.fixture(scope="module")
def moving_env():
    """A bimanual Inspire env with an object, after a few steps of random actions (everything in motion)."""
    seq = fk_sequence(("right", "left"), T=30, with_object=True)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="residual", num_envs=3), SimConfig())
    td = env.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(4):
        td["action"] = torch.rand(3, env.action_dim, generator=g) * 2 - 1
        td = env.step(td)["next"]
    return env


def body_points(env, links, offsets):
    """``(N, H, P, 3)`` world positions of ``offsets`` on hand links, from MuJoCo's body poses."""
    m, out = env.scene.model, []
    for side in env.sides:
        h = env.scene.hands[side]
        ids = torch.tensor([m.body(f"{h.prefix}{h.hand.tree.link_names[int(i)]}").id for i in links(h.hand)])
        pos, quat = env.backend.xpos[:, ids], env.backend.xquat[:, ids]
        out.append(pos + quat_apply(quat, offsets(h.hand).double().expand_as(pos)))
    return torch.stack(out, 1)


def test_points_and_tips_match_the_body_poses(moving_env):
    env = moving_env
    s = env.reader.read(env.backend, None)
    points = body_points(env, lambda h: h.keypoint_points[1], lambda h: h.keypoint_points[2])
    tips = body_points(env, lambda h: h.fingertip_points[0], lambda h: h.fingertip_points[1])
    torch.testing.assert_close(s.points, points.to(s.points), atol=1e-6, rtol=0)  # float32: sub-micrometre
    torch.testing.assert_close(s.tips, tips.to(s.tips), atol=1e-6, rtol=0)


def test_velocities_and_joints_match_the_generalized_state(moving_env):
    b, r = moving_env.backend, moving_env.reader
    s = r.read(b, None)
    root_q, root_v = b.qpos[:, r.qpos_root], b.qvel[:, r.dof_root]
    assert s.root_ang_vel.abs().max() > 1e-3  # the hands do turn

    def close(got, want):
        torch.testing.assert_close(got, want.to(got), atol=1e-5, rtol=1e-6)

    close(s.root_ang_vel, quat_apply(root_q[..., 3:], root_v[..., 3:]))
    close(s.root_lin_vel, root_v[..., :3])
    close(s.root_quat, root_q[..., 3:])
    close(s.q, b.qpos[:, r.qpos_joints])
    obj_q, obj_v = b.qpos[:, r.obj_qpos], b.qvel[:, r.obj_dof]
    close(s.obj_pos, obj_q[..., :3])
    close(s.obj_ang_vel, quat_apply(obj_q[..., 3:], obj_v[..., 3:]))
    close(s.joint_torque, b.actuator_force[:, r.joint_act])


def test_reading_some_envs_gives_their_rows(moving_env):
    env = moving_env
    full = env.reader.read(env.backend, None)
    ids = torch.tensor([2, 0])
    part = env.reader.read(env.backend, None, ids)
    for name in ("root_pos", "q", "points", "tips", "contact_force", "obj_com", "root_ang_vel"):
        torch.testing.assert_close(getattr(part, name), getattr(full, name)[ids])
