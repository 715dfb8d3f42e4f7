import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, NetworkConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.tracking import TrackingEnv
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.rl.train import build_residual_policy
from tests.sequences import fk_sequence

NET = OmegaConf.structured(NetworkConfig(encoder=[], trunk=[32]))


def _env(task):
    seq, init = fk_sequence(("right",), T=30, seed=1, with_object=True, return_init=True)
    cfg = OmegaConf.structured(EnvConfig(task=task, num_envs=3, training=False))
    return TrackingEnv(load_embodiment("mano"), [seq], cfg, OmegaConf.structured(SimConfig()), ["right"], [init])


def _loc(policy, td):
    return policy.actor_net(*[td["observation", g] for g in policy.groups])[0]


def test_retarget_residual_starts_as_the_retarget_only_baseline():
    """Retarget+Residual: before training its mean action is the Retarget-Only action (zero-mean residual head)."""
    env = _env("residual_retarget")
    policy = build_residual_policy(env, NET, base="retarget")
    td = env.reset()
    expected = RetargetOnlyPolicy(env)(td.clone())["action"]
    assert torch.allclose(_loc(policy, td), expected, atol=0.05)
    assert expected.abs().max() > 0.2  # the baseline's action is not trivially zero


def test_rl_only_has_no_base_action():
    env = _env("residual")
    policy = build_residual_policy(env, NET, base="none")
    assert _loc(policy, env.reset()).abs().max() < 0.05


def test_retarget_base_needs_the_retarget_observation():
    with pytest.raises(ValueError, match="residual_retarget"):
        build_residual_policy(_env("residual"), NET, base="retarget")
    with pytest.raises(ValueError, match="expected one of"):
        build_residual_policy(_env("residual"), NET, base="oracle")


def test_a_clamped_base_lets_the_correction_act_on_joints_the_base_drives_past_their_limits():
    """A base of -1.9 on a joint: unclamped, a +0.5 correction leaves the env's clamped action at -1 (no effect);
    clamped first, the same correction moves it to -0.5. Within the bounds both agree."""
    from maniptrans.rl.residual import ResidualPolicyNet

    env = _env("residual")
    A = env.action_dim
    base_value = torch.full((A,), 0.3)
    base_value[7] = -1.9  # a joint the base drives past its lower limit

    class Constant(torch.nn.Module):
        def forward(self, *groups):
            return base_value.expand(groups[0].shape[0], -1)

    def net(clamp: bool) -> ResidualPolicyNet:
        spec = env.action_spec
        bounds = (spec.space.low[0], spec.space.high[0]) if clamp else None
        policy = build_residual_policy(env, NET, base="none")
        n = policy.actor_net
        return ResidualPolicyNet(Constant(), n.concat, n.residual, bounds=bounds)

    td = env.reset()
    groups = [td["observation", g] for g in build_residual_policy(env, NET, base="none").groups]
    correction = torch.full((A,), 0.5)
    for clamp, expected in ((False, -1.0), (True, -0.5)):
        n = net(clamp)
        applied = (n.base_action(*groups)[0] + correction).clamp(-1, 1)  # what the env does with the joints
        assert applied[7].item() == pytest.approx(expected)
        assert applied[0].item() == pytest.approx(0.8)
    assert not build_residual_policy(env, NET, base="none").actor_net.clamp_base  # the paper's, the default
    on = OmegaConf.merge(NET, {"clamp_base": True})
    assert build_residual_policy(env, on, base="none").actor_net.clamp_base
    old = OmegaConf.create({k: v for k, v in OmegaConf.to_container(NET).items() if k != "clamp_base"})
    assert not build_residual_policy(env, old, base="none").actor_net.clamp_base  # checkpoints from before it


def test_the_wrist_pd_base_adds_the_wrist_feedback_to_the_imitators_wrists_only():
    """``imitator_wrist_pd``: the imitator's joints as they are, its wrist commands plus the ``wrist_feedback``
    observation (a proportional pull towards the retargeted root pose)."""
    from maniptrans.config import project_root
    from maniptrans.envs.observations import wrist_pd
    from maniptrans.rl.residual import wrist_columns

    env = _env("residual_wrist_pd")
    paths = {"right": str(project_root() / "embodiments" / "mano" / "imitator_right.pt")}
    plain = build_residual_policy(env, NET, paths, base="imitator")
    pd = build_residual_policy(env, NET, paths, base="imitator_wrist_pd")
    td = env.reset()
    for _ in range(3):  # off the reference: a wrist error for the feedback to act on
        td = env.step(td.set("action", torch.full((td.shape[0], env.action_dim), 0.5)))["next"]
    imitator = plain.actor_net.base_action(*[td["observation", g] for g in plain.groups])
    with_pd = pd.actor_net.base_action(*[td["observation", g] for g in pd.groups])
    feedback = wrist_pd(env.state, env.reference(env.t + 1), (30.0, 0.0, 0.0, 0.0))[:, 0]  # (N, 6), the one hand
    assert torch.allclose(with_pd[:, 6:], imitator[:, 6:])  # joints: the imitator's
    assert torch.allclose(with_pd[:, :6], imitator[:, :6] + feedback, atol=1e-5)
    assert feedback.abs().max() > 0.05  # the feedback does act
    assert wrist_columns(2 * (6 + 4), 2).tolist() == [0, 1, 2, 3, 4, 5, 10, 11, 12, 13, 14, 15]
    with pytest.raises(ValueError, match="residual_wrist_pd"):
        build_residual_policy(_env("residual"), NET, paths, base="imitator_wrist_pd")


def test_the_retarget_joints_base_takes_the_imitators_wrists_and_the_retargeted_joints():
    """``imitator_wrist``: each hand's six wrist commands from its imitator, its joint targets the retargeted
    ones (the ``retarget_action`` observation)."""
    from maniptrans.config import project_root

    env = _env("residual_retarget")
    paths = {"right": str(project_root() / "embodiments" / "mano" / "imitator_right.pt")}
    plain = build_residual_policy(env, NET, paths, base="imitator")
    hybrid = build_residual_policy(env, NET, paths, base="imitator_wrist")
    td = env.reset()
    for _ in range(3):
        td = env.step(td.set("action", torch.full((td.shape[0], env.action_dim), 0.5)))["next"]
    imitator = plain.actor_net.base_action(*[td["observation", g] for g in plain.groups])
    base = hybrid.actor_net.base_action(*[td["observation", g] for g in hybrid.groups])
    retargeted = td["observation", "retarget_action"]
    assert torch.allclose(base[:, :6], imitator[:, :6])
    assert torch.allclose(base[:, 6:], retargeted[:, 6:])
    assert not torch.allclose(imitator[:, 6:], retargeted[:, 6:], atol=0.05)  # the two joint sources differ
    with pytest.raises(ValueError, match="residual_retarget"):
        build_residual_policy(_env("residual"), NET, paths, base="imitator_wrist")


def test_a_base_observation_group_the_task_already_gives_is_kept():
    from maniptrans.envs.tasks import resolve_task_node, with_base_observations

    node = resolve_task_node("residual")
    mine = {"_target_": "maniptrans.envs.observations.wrist_feedback", "_partial_": True, "gains": [60.0, 0, 6.0, 0]}
    node["observations"]["wrist_feedback"] = mine
    node["rewards"]["power"] = None
    task = with_base_observations(node, "residual_wrist_pd")
    assert task["name"] == "residual_wrist_pd" and task["observations"]["wrist_feedback"] == mine
    assert task["rewards"]["power"] is None
    added = with_base_observations("residual", "residual_wrist_pd")["observations"]["wrist_feedback"]
    assert added["gains"] == [30.0, 0.0, 0.0, 0.0]


def test_the_loss_actor_reads_the_collected_base_action_and_matches_the_actor():
    """The acting actor stores its base action; the loss actor's distribution from it equals the actor's own, with
    gradients reaching the correction network; a changed stored base changes it (it is read, not recomputed)."""
    env = _env("residual_retarget")
    policy = build_residual_policy(env, NET, base="retarget")
    with torch.no_grad():
        policy.actor_net.residual.head.weight.normal_()  # a correction that is not near zero
        td = policy.actor(env.reset())
    assert torch.allclose(td["base_action"], td["observation", "retarget_action"])
    params = policy.loss_actor.get_dist_params(td.exclude("loc", "scale", "action"))
    assert torch.allclose(params["loc"], td["loc"], atol=1e-6) and torch.allclose(params["scale"], td["scale"])
    params["loc"].sum().backward()
    assert policy.actor_net.residual.head.weight.grad.abs().sum() > 0
    moved = td.exclude("loc", "scale", "action").set("base_action", td["base_action"] + 0.5)
    assert not torch.allclose(policy.loss_actor.get_dist_params(moved)["loc"], td["loc"], atol=1e-3)
