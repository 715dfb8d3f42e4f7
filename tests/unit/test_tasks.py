"""Tasks are config: terms are added, removed and re-weighted in YAML alone, and bad entries name their key."""

import math

import pytest
import torch
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, SimConfig
from maniptrans.embodiments import load_embodiment
from maniptrans.envs.config import upgrade_env_config
from maniptrans.envs.tasks import build_task, task_config
from maniptrans.envs.tracking import TrackingEnv
from tests.sequences import fk_sequence

#: a user's task file: the residual task with the joint-power reward off and a tighter wrist term added, reusing a
#: library function under a new name: no Python
MY_TASK = """
defaults:
  - residual
  - _self_

name: my_residual
rewards:
  power: null
  wrist_pos_tight: {_target_: maniptrans.envs.rewards.wrist_pos, _partial_: true, weight: 0.2, decay: 100.0}
terminations:
  sanity: null
"""


@pytest.fixture
def user_conf(tmp_path, monkeypatch):
    (tmp_path / "task").mkdir()
    (tmp_path / "task" / "my_residual.yaml").write_text(MY_TASK)
    monkeypatch.setenv("MANIPTRANS_CONF_DIRS", str(tmp_path))
    return tmp_path


def test_a_yaml_task_adds_and_removes_terms_and_the_env_steps_with_them(user_conf):
    seq = fk_sequence(("right",), T=30, with_object=True)
    env = TrackingEnv(load_embodiment("inspire"), [seq], EnvConfig(task="my_residual", num_envs=3), SimConfig())
    assert env.task.name == "my_residual"
    assert "power" not in env.reward_term_names and "wrist_pos_tight" in env.reward_term_names
    assert "object_pos" in env.reward_term_names and "thumb_tip" in env.reward_term_names  # inherited ones stay
    assert list(env.task.terminations) == ["hand", "object", "contact"]
    td = env.reset()
    td = env.step(td.set("action", torch.zeros(3, env.action_dim)))["next"]
    terms = td["reward_terms"]
    assert set(terms.keys()) == set(env.reward_term_names)
    total = sum(terms[k] for k in terms.keys())
    torch.testing.assert_close(td["reward"], total)
    d = (env.state.root_pos - env.reference(env.t)["root_pos"]).norm(dim=-1).sum(-1)  # one hand
    torch.testing.assert_close(terms["wrist_pos_tight"][:, 0], (0.2 * torch.exp(-100.0 * d)).float())
    assert {f"fail_{k}" for k in ("hand", "object", "contact")} <= set(td["info"].keys())
    assert "fail_sanity" not in td["info"].keys()


def test_the_composed_app_config_takes_term_overrides_from_the_command_line():
    from hydra import compose, initialize_config_dir

    from maniptrans.config import conf_dir, register_configs

    register_configs()
    overrides = [
        "stage=residual",
        "stage.env.task.rewards.contact=null",
        "stage.env.task.rewards.object_pos.weight=7.0",
        "stage.env.task.terminations.contact.scope=fingers",
    ]
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides)
    task = build_task(cfg.stage.env.task)
    assert "contact" not in task.rewards and task.rewards["object_pos"].keywords["weight"] == 7.0
    assert task.terminations["contact"].keywords["scope"] == "fingers"


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"rewards": {"power": {"wieght": 1.0}}}, "stage.env.task.rewards.power: got an unexpected keyword argument"),
        (
            {"terminations": {"object": {"pos": None, "rot_deg": None, "_target_": "maniptrans.envs.rewards.nothing"}}},
            "stage.env.task.terminations.object._target_: cannot import",
        ),
        ({"terminations": {"contact": {"scope": "palm"}}}, "terminations.contact.scope: expected one of"),
        ({"rewards": {"extra": {"weight": 1.0}}}, "stage.env.task.rewards.extra: expected {_target_"),
        ({"colour": "red"}, "stage.env.task: unknown keys ['colour']"),
    ],
)
def test_bad_entries_fail_when_the_task_is_built_naming_the_key(change, message):
    node = OmegaConf.to_container(OmegaConf.merge(task_config("residual"), change))
    with pytest.raises(ValueError) as e:
        build_task(node)
    assert message in str(e.value)


def test_a_missing_parameter_is_named():
    node = task_config("residual")
    del node["rewards"]["object_pos"]["decay"]
    with pytest.raises(ValueError, match=r"rewards.object_pos: missing a required argument: 'decay'"):
        build_task(node)


def test_an_unknown_task_name_lists_the_known_ones():
    known = r"\['imitator', 'imitator_retarget', 'residual', 'residual_articulated', 'residual_assist', " + (
        r"'residual_lookahead', 'residual_release', 'residual_retarget'"
    )
    with pytest.raises(FileNotFoundError, match=rf"known tasks: {known}"):
        task_config("residul")


def test_checkpoints_from_before_tasks_were_config_keep_their_settings():
    old = {
        "task": "residual",
        "num_envs": 8,
        "rewards": {"object_pos": [3.0, 50.0], "power": [0.5, 10.0]},
        "terminations": {"contact_scope": "fingers", "object_pos": 0.03},
        "curriculum": {"threshold_frames": 100.0, "ramp_frames": 1920.0},
    }
    new = upgrade_env_config(old)
    assert set(new) == {"task", "num_envs"}
    task = build_task(new["task"])
    assert task.rewards["object_pos"].keywords == {"weight": 3.0, "decay": 50.0}
    assert task.terminations["contact"].keywords["scope"] == "fingers"
    assert task.terminations["object"].keywords["pos"] == 0.03
    assert task.curriculum["threshold_scale"](100.0) == pytest.approx(0.7 + 0.3 / (2 * math.e))
    assert upgrade_env_config(new) == new  # a current config passes unchanged


def test_the_task_files_carry_the_papers_numbers():
    """REFERENCE.md sections 5-6, read from the YAML (the code has no defaults to drift)."""
    res = task_config("residual")
    weights = {k: (v["weight"], v["decay"]) for k, v in res["rewards"].items() if v and "weight" in v}
    assert weights["wrist_pos"] == (0.1, 40.0) and weights["wrist_rot"] == (0.6, 1.0)
    assert weights["object_pos"] == (5.0, 80.0) and weights["object_rot"] == (1.0, 3.0)
    assert weights["power"] == (0.5, 10.0) and weights["wrist_power"] == (0.5, 2.0)
    assert res["terminations"]["object"]["pos"] == 0.02 and res["terminations"]["object"]["rot_deg"] == 30.0
    assert res["curriculum"]["threshold_scale"]["horizon"] == 3200
    assert task_config("imitator")["curriculum"]["threshold_scale"]["horizon"] == 128000
