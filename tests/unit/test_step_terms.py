"""The step's terms as one tensor function: torch.compile gives the eager results; a failing compiler falls back."""

import torch

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.step_terms import STATE_FIELDS
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence


def moving_env(compile: bool) -> TrackingEnv:
    seq = fk_sequence(("right", "left"), T=30, with_object=True)
    cfg = EnvConfig(task="residual", num_envs=4, compile=compile)
    env = TrackingEnv(load_embodiment("inspire"), [seq], cfg, SimConfig())
    td = env.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(3):
        td = env.step(td.set("action", torch.rand(4, env.action_dim, generator=g) * 2 - 1))["next"]
    return env


def test_compiled_step_terms_equal_the_eager_ones():
    env = moving_env(compile=True)
    rows, next_rows, gravity = env._current_rows(), env._next_rows(), env.obs_ctx.gravity
    compiled = env.step_terms(env.state, rows, next_rows, env.no_contact, gravity, 0.8)
    assert env.step_terms._compiled, "torch.compile fell back to eager: no C++ compiler?"
    fields = tuple(getattr(env.state, k) for k in STATE_FIELDS)
    eager = env.step_terms.compute(fields, rows, next_rows, env.no_contact, gravity, torch.tensor(0.8))
    flat = [*compiled[:2], *compiled[2], *compiled[3:]], [*eager[:2], *eager[2], *eager[3:]]
    for got, want in zip(*flat, strict=True):
        if want.is_floating_point():
            torch.testing.assert_close(got, want, atol=1e-5, rtol=1e-4)
        else:
            assert torch.equal(got, want)


def test_a_failing_compiler_falls_back_to_eager(monkeypatch, caplog):
    def broken_compile(fn, **kwargs):
        def run(*args):
            raise RuntimeError("no compiler here")

        return run

    monkeypatch.setattr(torch, "compile", broken_compile)
    env = moving_env(compile=True)  # stepping works: the terms run eagerly
    assert not env.step_terms._compiled
    assert "running them eagerly" in caplog.text
    assert torch.isfinite(env.step(env.reset().set("action", torch.zeros(4, env.action_dim)))["next", "reward"]).all()


def test_the_curriculum_scale_sets_the_hand_failure_threshold():
    env = moving_env(compile=False)
    args = (env.state, env._current_rows(), env._next_rows(), env.no_contact, env.obs_ctx.gravity)
    hand = list(env.task.terminations).index("hand")
    tight, loose = env.step_terms(*args, 1e-3)[1][:, hand], env.step_terms(*args, 100.0)[1][:, hand]
    assert tight.all() and not loose.any()
