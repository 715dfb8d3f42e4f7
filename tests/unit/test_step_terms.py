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
    rows, next_rows, gravity = env.reference_rows(), env.next_reference_rows(), env.obs_ctx.gravity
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


def test_the_compiled_step_terms_have_no_graph_break():
    """A graph break splits the compiled terms into pieces, and a piece that takes the per-step reference dict as an
    input recompiles on every step until torch.compile gives up on it (the env then runs slower than eager)."""
    from torch._dynamo.utils import counters

    torch._dynamo.reset()
    counters.clear()
    env = moving_env(compile=True)  # three compiled steps
    assert env.step_terms._compiled
    assert not counters["graph_break"], dict(counters["graph_break"])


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
    args = (env.state, env.reference_rows(), env.next_reference_rows(), env.no_contact, env.obs_ctx.gravity)
    hand = list(env.task.terminations).index("hand")
    tight, loose = env.step_terms(*args, 1e-3)[1][:, hand], env.step_terms(*args, 100.0)[1][:, hand]
    assert tight.all() and not loose.any()


def test_the_hand_contact_counter_counts_a_touching_palm():
    env = moving_env(compile=False)
    s = env.state
    s.contact_force = torch.zeros_like(s.contact_force)  # no contact body touches
    s.hand_contacts = torch.tensor([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0], [3.0, 4.0]])  # the palms do, in some envs
    args = (
        env.reference_rows(),
        env.next_reference_rows(),
        torch.full_like(env.no_contact, 2),
        env.obs_ctx.gravity,
        0.8,
    )
    lost = env.step_terms(s, *args)[3]  # (N, H, 6): the five contact bodies, then the whole hand
    assert (lost[..., :5] == 3).all()  # the paper's scope: every finger lost contact
    assert lost[..., 5].tolist() == [[3, 3], [0, 3], [3, 0], [0, 0]]  # the hand's counter: the palms touch


def test_the_whole_hand_contact_sensor_sees_the_palm():
    """On the bundled bimanual box hold the palms carry the box: the whole-hand sensor counts contacts there."""
    from omegaconf import OmegaConf

    from maniptrans.config import DATA_SCHEMAS, project_root
    from maniptrans.data.loaders import load_data
    from maniptrans.eval.baselines import RetargetOnlyPolicy

    cfg = OmegaConf.merge(
        OmegaConf.structured(DATA_SCHEMAS["npz"]), {"path": str(project_root() / "datasets" / "samples")}
    )
    seq = next(s for s in load_data(cfg) if s.name == "bimanual_lift")
    env_cfg = EnvConfig(task="residual", num_envs=1, training=False, check_after=10_000)
    env = TrackingEnv(load_embodiment("inspire"), [seq], env_cfg, SimConfig(), seq.sides)
    policy, td = RetargetOnlyPolicy(env), env.reset()
    touching = []
    for _ in range(90):
        td = env.step(policy(td))["next"]
        touching.append(env.state.hand_contacts[0].clone())
    touching = torch.stack(touching)  # (90, 2)
    assert (touching[:40] == 0).all()  # approaching: nothing touches
    assert (touching[80:] > 0).all()  # holding: both hands touch


def test_the_exp_terms_evaluated_together_equal_each_term_called_alone():
    """ExpRewards: one exp over every ``weight * exp(-decay * error)`` term gives each term's own value."""
    from maniptrans.envs.step_terms import ExpRewards, reward_terms

    env = moving_env(compile=False)
    ref = env.bank.unpack(env.reference_rows())
    together = ExpRewards(env.task)
    assert len(together.slots) >= 10  # the wrist, velocity, power, object and contact terms
    env.state.derived.clear()
    alone = reward_terms(env.task, env.state, ref, env.reward_ctx)
    env.state.derived.clear()
    batched = reward_terms(env.task, env.state, ref, env.reward_ctx, together)
    assert alone.abs().sum() > 0
    torch.testing.assert_close(batched, alone, atol=1e-6, rtol=1e-6)


def test_an_exp_term_keeps_its_parameters_checked():
    """A term made by exp_reward takes weight and decay plus its error's own parameters, and nothing else."""
    import pytest

    from maniptrans.envs.tasks import build_term

    entry = {"_target_": "maniptrans.envs.rewards.contact", "_partial_": True, "weight": 1.0, "decay": 1.0}
    with pytest.raises(ValueError, match="near"):
        build_term(entry, ("state", "ref", "ctx"), "rewards.contact")  # its error needs near and width
    term = build_term({**entry, "near": 0.03, "width": 0.01}, ("state", "ref", "ctx"), "rewards.contact")
    assert term.keywords == {"weight": 1.0, "decay": 1.0, "near": 0.03, "width": 0.01}
    with pytest.raises(ValueError, match="gain"):
        build_term({**entry, "near": 0.03, "width": 0.01, "gain": 2.0}, ("state", "ref", "ctx"), "rewards.contact")


def test_the_compiled_reset_terms_equal_the_eager_ones_with_one_graph_for_any_row_count():
    """The reset envs' observations and errors (a different number of rows each step) compile once, with a
    symbolic row count, and give the eager values."""
    from torch._dynamo.utils import counters

    torch._dynamo.reset()
    counters.clear()
    env = moving_env(compile=True)
    compiled_before = counters["stats"]["unique_graphs"]
    for ids in (torch.tensor([0, 2]), torch.tensor([1, 2, 3]), torch.arange(4)):
        state = env.state.rows(ids)
        ref_rows, next_rows = env.bank.lookup(env.seq[ids], env.t[ids]), env.next_reference_rows(ids)
        got = env.step_terms.reset_terms(state, ref_rows, next_rows, env.obs_ctx.gravity[ids])
        fields = tuple(getattr(state, k) for k in STATE_FIELDS)
        want = env.step_terms.compute_reset(fields, ref_rows, next_rows, env.obs_ctx.gravity[ids])
        for a, b in zip([*got[0], got[1]], [*want[0], want[1]], strict=True):
            assert a.shape[0] == len(ids)
            torch.testing.assert_close(a, b, atol=1e-5, rtol=1e-4)
    assert env.step_terms._run_reset != env.step_terms.compute_reset, "compiling the reset terms fell back to eager"
    assert counters["stats"]["unique_graphs"] - compiled_before == 1  # one graph for 2, 3 and 4 rows
