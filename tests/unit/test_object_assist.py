"""The virtual object controller of residual training (``conf/task/residual_assist.yaml``): its wrench on known
errors, its effect in a training env, and that evaluation never has it."""

import math

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.object_assist import pd_wrench
from maniptrans.envs.state import SimState
from maniptrans.envs.tasks import build_task, task_config
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence

GAINS = {"stiffness": 100.0, "damping": 20.0, "rot_stiffness": 50.0, "rot_damping": 10.0}


def object_state(pos, quat, lin_vel, ang_vel, mass):
    """A state with only the object fields the wrench reads ``(N, K, ...)``."""
    fields = {f: None for f in SimState.__dataclass_fields__}
    fields.update(obj_pos=pos, obj_quat=quat, obj_lin_vel=lin_vel, obj_ang_vel=ang_vel, obj_mass=mass)
    return SimState(**fields)


def test_the_wrench_is_a_pd_law_per_unit_mass_plus_the_weight():
    ident = torch.tensor([[[1.0, 0, 0, 0]]])
    zero = torch.zeros(1, 1, 3)
    s = object_state(zero, ident, zero, zero, torch.tensor([2.0]))
    angle = 0.2
    ref = {
        "obj_pos": torch.tensor([[[0.01, 0.0, -0.02]]]),
        "obj_quat": torch.tensor([[[math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]]]),
        "obj_lin_vel": torch.tensor([[[0.0, 0.1, 0.0]]]),
        "obj_ang_vel": torch.tensor([[[0.3, 0.0, 0.0]]]),
    }
    inertia, gravity = torch.tensor([0.004]), torch.tensor([9.81])
    w = pd_wrench(s, ref, inertia, gravity, **GAINS)
    assert w.shape == (1, 1, 6)
    force = 2.0 * torch.tensor([100 * 0.01, 20 * 0.1, 100 * -0.02 + 9.81])
    torque = 0.004 * torch.tensor([10 * 0.3, 0.0, 50 * angle])
    assert torch.allclose(w[0, 0, :3], force, atol=1e-5)
    assert torch.allclose(w[0, 0, 3:], torque, atol=1e-6)
    # at the reference, at rest, it only carries the weight of the gravity the env simulates now
    at_ref = dict(ref)
    s2 = object_state(ref["obj_pos"], ref["obj_quat"], ref["obj_lin_vel"], ref["obj_ang_vel"], torch.tensor([2.0]))
    w2 = pd_wrench(s2, at_ref, inertia, torch.tensor([4.0]), **GAINS)
    assert torch.allclose(w2[0, 0], torch.tensor([0, 0, 8.0, 0, 0, 0]), atol=1e-5)
    w3 = pd_wrench(s2, at_ref, inertia, torch.tensor([4.0]), **GAINS, gravity_compensation=False)
    assert torch.allclose(w3, torch.zeros_like(w3), atol=1e-6)


def test_an_assist_without_its_schedule_is_refused_naming_the_key():
    node = task_config("residual_assist")
    node["curriculum"]["object_assist"] = None
    with pytest.raises(ValueError, match=r"stage.env.task.object_assist: needs .*curriculum.object_assist"):
        build_task(node)


def _object_errors(task: str, training: bool, steps: int = 30) -> tuple[float, torch.Tensor]:
    """Mean object position error (m) over ``steps`` zero-action steps (no terminations, full gravity) and the
    wrench the backend holds at the end."""
    seq, init = fk_sequence(("right",), T=60, seed=1, with_object=True, return_init=True)
    node = task_config(task)
    node["terminations"] = {}  # watch the object without episodes ending
    node["curriculum"]["gravity"] = None
    cfg = OmegaConf.structured(EnvConfig(num_envs=4, training=training, seed=0, task=node, start_fraction=0.0))
    env = TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])
    td = env.reset()
    errs = []
    with torch.no_grad():
        for _ in range(steps):
            td["action"] = torch.zeros(4, env.action_dim)
            td = env.step(td)["next"]
            errs.append(float(td["info", "object_pos_error"].mean()))
    wrench = env.backend.xfrc_applied[:, env.reader.obj_body].clone()
    return sum(errs) / len(errs), wrench


def test_in_training_the_assist_carries_the_object_along_its_reference():
    plain, none = _object_errors("residual", training=True)
    assisted, wrench = _object_errors("residual_assist", training=True)
    assert plain > 0.03  # the zero-action hand lets the box fall away from its reference (measured about 5 cm)
    assert assisted < plain / 3  # measured below 1 cm
    assert float(wrench[..., 2].mean()) > 0  # it holds the box up
    assert float(none.abs().max()) == 0.0


def test_evaluation_and_the_end_of_the_schedule_have_no_assist():
    _, wrench = _object_errors("residual_assist", training=False, steps=3)
    assert float(wrench.abs().max()) == 0.0
    # a schedule that is over by the first step: the wrench is cleared once and the assist stops
    node = task_config("residual_assist")
    node["curriculum"]["object_assist"]["horizon"] = 1.0
    seq, init = fk_sequence(("right",), T=30, seed=1, with_object=True, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(num_envs=2, training=True, task=node))
    env = TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])
    env.backend.xfrc_applied[:] = 1.0  # as if an earlier step had left a wrench
    td = env.reset()
    for _ in range(3):
        td["action"] = torch.zeros(2, env.action_dim)
        td = env.step(td)["next"]
    assert not env._assisting
    assert float(env.backend.xfrc_applied[:, env.reader.obj_body].abs().max()) == 0.0
