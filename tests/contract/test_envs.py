"""Every embodiment x single/bimanual x imitator/residual: the TorchRL env contract and its behaviour."""

import math

import pytest
import torch
from torchrl.envs.utils import check_env_specs

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import list_embodiments, load_embodiment
from maniptrans.envs.tasks import task_config
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence

EMBODIMENTS = sorted(list_embodiments())
SIDES = {"single": ("right",), "bimanual": ("right", "left")}


def make_env(name, sides, task, num_envs=4, **cfg):
    seq = fk_sequence(sides, T=30, with_object=True)
    return TrackingEnv(load_embodiment(name), [seq], EnvConfig(task=task, num_envs=num_envs, **cfg), SimConfig())


@pytest.mark.parametrize("name", EMBODIMENTS)
@pytest.mark.parametrize("hands", sorted(SIDES))
@pytest.mark.parametrize("task", ["imitator", "residual"])
def test_check_env_specs(name, hands, task):
    env = make_env(name, SIDES[hands], task)
    check_env_specs(env, seed=0)
    td = env.rollout(5, break_when_any_done=False)
    assert td["next", "reward"].shape == (4, 5, 1) and torch.isfinite(td["next", "reward"]).all()
    n = env.embodiment.hand("right").num_joints
    assert env.action_spec.shape[-1] == len(SIDES[hands]) * (6 + n)
    assert ("next", "reward_terms", "thumb_tip") in td.keys(True)
    assert (("next", "reward_terms", "object_pos") in td.keys(True)) == (task == "residual")


def test_diverging_env_is_reset_and_counted():
    env = make_env("mano", ("right",), "imitator", num_envs=6)
    td = env.reset()
    td["action"] = torch.zeros(6, env.action_dim)
    env.backend.qpos[3, 0] = float("nan")  # blow up env 3
    out = env.step(td)["next"]
    assert out["info", "diverged"].squeeze(-1).tolist() == [False, False, False, True, False, False]
    assert out["terminated"][3] and not out["done"][[0, 1, 2, 4, 5]].any()
    assert torch.isfinite(out["reward"]).all() and all(torch.isfinite(v).all() for v in out["observation"].values())
    assert env.diverged_total == 1
    td = env.reset(out.select("done").update({"_reset": out["done"]}))
    assert torch.isfinite(env.backend.qpos).all()
    td["action"] = torch.zeros(6, env.action_dim)
    out = env.step(td)["next"]
    assert not out["info", "diverged"].any() and torch.isfinite(out["reward"]).all()


def test_holding_a_reachable_still_pose_earns_nearly_full_finger_reward():
    """A still reference made by the hand's own FK, initialised on it, with actions that hold the pose."""
    seq, init = fk_sequence(("right",), T=30, still=True, return_init=True)
    env = TrackingEnv(load_embodiment("mano"), [seq], EnvConfig(num_envs=2, training=False), SimConfig(), inits=[init])
    env.reset()
    lo, hi = env.limits[..., 0], env.limits[..., 1]
    hold = (
        torch.cat([torch.zeros(2, 1, 6, dtype=torch.float64), 2 * (env.joint_target - lo) / (hi - lo) - 1], -1)
        .reshape(2, -1)
        .float()
    )
    td = env.reset()
    for _ in range(10):
        td["action"] = hold
        td = env.step(td)["next"]
    terms = td["reward_terms"]
    for g, w in (("thumb_tip", 0.9), ("index_tip", 0.8), ("level_1", 0.5)):
        assert terms[g].min() > 0.8 * w, (g, terms[g])
    assert not td["done"].any()


def test_residual_curriculum_ramps_gravity():
    env = make_env("inspire", ("right",), "residual", num_envs=2)
    td = env.reset()
    for _ in range(3):
        td["action"] = torch.zeros(2, env.action_dim)
        td = env.step(td)["next"]
    g = env.backend._gravity
    assert g is not None and abs(g[0, 2]) < 9.81 * 0.01  # gravity starts near zero in residual training


def test_threshold_curriculum_length_comes_from_the_task_node():
    def after(frames, env):
        env.curriculum.advance(frames)
        return env.curriculum.value("threshold_scale")

    s_T = 0.7 + 0.3 / (2 * math.e)  # after T frames
    assert after(3200, make_env("mano", ("right",), "residual", num_envs=2)) == pytest.approx(s_T)
    assert after(128000, make_env("mano", ("right",), "imitator", num_envs=2)) == pytest.approx(s_T)
    task = task_config("residual")
    task["curriculum"]["threshold_scale"]["horizon"] = 50.0
    env = make_env("mano", ("right",), task, num_envs=2)
    assert after(50, env) == pytest.approx(s_T) and env.curriculum.scale == pytest.approx(s_T / 0.7)


def test_partial_reset_matches_a_full_recompute():
    """Through TorchRL's reset: the reset envs get their recomputed outputs, the others keep their step outputs."""
    env = make_env("inspire", ("right", "left"), "residual", num_envs=6)
    td = env.reset()
    for _ in range(3):
        td["action"] = torch.rand(6, env.action_dim) * 2 - 1
        td = env.step(td)["next"]
    mask = torch.tensor([True, False, True, False, False, False])
    reset = mask | env.needs_reset  # envs that finished are reset too
    before = td.clone()
    out = env.reset(td.clone().update({"_reset": mask[:, None]}))
    full = env._reset_output(env._observations())  # every env recomputed as if all were reset
    for key in full["observation"].keys():
        got, want = out["observation", key], full["observation", key]
        assert torch.allclose(got[mask], want[mask], atol=1e-6), key
        assert torch.equal(got[~reset], before["observation", key][~reset]), key
    assert (out["info", "episode_steps"][mask] == 0).all() and not out["info", "reached_end"][mask].any()
    assert (out["info", "frame"][mask] == env.t[mask, None]).all()
    assert (out["info", "frame"][~reset] == before["info", "frame"][~reset]).all()
    for key in full["reward_terms"].keys():  # zero at a reset, the others keep theirs
        assert (out["reward_terms", key][mask] == 0).all()
        assert torch.equal(out["reward_terms", key][~reset], before["reward_terms", key][~reset])
    assert not out["done"][mask].any()


def test_maybe_reset_matches_torchrl_and_leaves_the_step_output_alone():
    """Twin envs, one resetting through TorchRL's EnvBase.maybe_reset: the same roots after every step (keys,
    values, the reset rows included), and each step's ``next`` as the step returned it."""
    from torchrl.envs import EnvBase

    ours, theirs = (make_env("inspire", ("right", "left"), "residual", num_envs=6) for _ in range(2))
    root_a, root_b = ours.reset(), theirs.reset()
    g = torch.Generator().manual_seed(0)
    resets = 0
    for _ in range(12):
        action = torch.rand(6, ours.action_dim, generator=g) * 4 - 2  # large: some envs terminate
        root_a["action"], root_b["action"] = action, action.clone()
        step_a = ours.step(root_a)
        next_a = step_a["next"].clone()
        root_a = ours.maybe_reset(ours._step_mdp(step_a))
        step_b = theirs.step(root_b)
        root_b = EnvBase.maybe_reset(theirs, theirs._step_mdp(step_b))
        resets += int(step_a["next", "done"].sum())
        assert set(root_a.keys(True, True)) == set(root_b.keys(True, True))
        for key in root_b.keys(True, True):
            assert torch.equal(root_a[key], root_b[key]), key
        for key in next_a.keys(True, True):
            assert torch.equal(step_a["next", key], next_a[key]), key
    assert resets > 0


def test_noiseless_start_states_come_from_their_table_unchanged():
    """The residual's resets look their start states up in a table made once; they are the states built directly
    from the same reference frames, bit for bit (and the imitator's noisy starts are still drawn per reset)."""
    env = make_env("inspire", ("right", "left"), "residual", num_envs=6)
    env.reset()
    assert env._start_table is not None
    seq, t = torch.zeros(5, dtype=torch.long), torch.tensor([0, 3, 7, 20, 29])
    rows = env.bank.row_ids(seq, t)
    direct = env._start_states(env.bank.unpack(env.bank.lookup(seq, t)), noise=False)
    for tabled, built in zip(env._start_table, direct, strict=True):
        assert torch.equal(tabled[rows], built)
    noisy = make_env("inspire", ("right",), "imitator", num_envs=4)
    noisy.reset()
    assert noisy._start_table is None


def test_the_env_steps_in_inference_mode_and_a_collected_batch_still_trains():
    """Steps return inference tensors (no autograd bookkeeping); TorchRL's collector copies them into ordinary
    tensors, which a network can train on, and a partial reset through TorchRL outside inference mode works."""
    from torchrl.collectors import Collector

    env = make_env("inspire", ("right",), "residual", num_envs=4)
    td = env.reset()
    td["action"] = torch.zeros(4, env.action_dim)
    step, root = env.step_and_maybe_reset(td)
    assert step["next", "observation", "proprio"].is_inference() and root["observation", "proprio"].is_inference()
    env.reset(root.clone().set("_reset", torch.tensor([True, False, True, False])[:, None]))
    collector = Collector(env, None, frames_per_batch=8, total_frames=8)
    batch = next(iter(collector))
    collector.shutdown()
    obs = batch["next", "observation", "proprio"]
    assert not obs.is_inference() and obs.shape[:2] == (4, 2)
    net = torch.nn.Linear(obs.shape[-1], 1)
    net(obs).sum().backward()
    assert net.weight.grad is not None and torch.isfinite(net.weight.grad).all()


def test_resets_from_the_frame_caches_match_resets_computed_afresh():
    """Twin residual envs, one without its per-frame reset caches: random actions with many resets give the same
    steps and roots bit for bit, while the caches served most resets (states) and some outputs (kept per unit
    gravity while the gravity curriculum moves)."""
    ours, plain = (make_env("inspire", ("right", "left"), "residual", num_envs=8) for _ in range(2))
    plain._reset_states.enabled = plain._reset_outputs.enabled = False
    hits = {"states": 0, "outputs": 0}
    for name in hits:
        cache = getattr(ours, f"_reset_{name}")
        get = cache.get

        def counted(*args, get=get, name=name):
            got = get(*args)
            hits[name] += got is not None
            return got

        cache.get = counted
    root_a, root_b = ours.reset(), plain.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(40):
        action = torch.rand(8, ours.action_dim, generator=g) * 3 - 1.5
        root_a["action"], root_b["action"] = action, action.clone()
        step_a, root_a = ours.step_and_maybe_reset(root_a)
        step_b, root_b = plain.step_and_maybe_reset(root_b)
        for key in step_b.keys(True, True):
            assert torch.equal(step_a[key], step_b[key]), key
        for key in root_b.keys(True, True):
            assert torch.equal(root_a[key], root_b[key]), key
    assert torch.equal(ours.backend.qpos, plain.backend.qpos)
    assert hits["states"] >= 5 and hits["outputs"] >= 1, hits


def test_cached_reset_outputs_follow_gravity_as_outputs_computed_afresh():
    """Twin residual envs, resets to the same start frames at the gravities the curriculum passes through: the
    outputs one serves from its cache (filled at the first gravity) equal bit for bit those the other computes
    (its cache off), the object's weight in the observations included."""
    ours, plain = (make_env("inspire", ("right", "left"), "residual", num_envs=4) for _ in range(2))
    plain._reset_outputs.enabled = False
    ids, frames = torch.tensor([1, 3]), torch.tensor([2, 5])
    for env in (ours, plain):
        env.reset()
        env.seq[ids], env.t[ids] = 0, frames
    state = ours.state.rows(ids)
    rows = ours.bank.row_ids(ours.seq[ids], frames)
    served = {}
    for scale in (0.25, 0.0, 0.5, 37 / 64, 1.0):
        outs = []
        for env in (ours, plain):
            env.obs_ctx.gravity = torch.full((4,), 9.81 * scale)  # as the curriculum sets it
            env._reset_outputs.gravity_changed()
            with torch.inference_mode():  # as in the env's reset
                outs.append(env._reset_rows(ids, state))
        assert (ours._reset_outputs.get(rows, ours.obs_ctx.gravity[ids]) is not None) and ours._reset_outputs.affine
        for key in outs[1].keys(True, True):
            assert torch.equal(outs[0][key], outs[1][key]), (scale, key)
        served[scale] = outs[0]
    differ = [
        k
        for k in served[0.0]["observation"].keys()
        if not torch.equal(served[0.0]["observation", k], served[1.0]["observation", k])
    ]
    assert differ  # the observations do show gravity
