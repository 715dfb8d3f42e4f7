"""A checkpoint is evaluated on the references it was trained on: its run's retargeting settings come with it."""

import pytest
from omegaconf import OmegaConf

from maniptrans.config import EnvConfig, ObjectsConfig, SimConfig
from maniptrans.eval.evaluate import EnvSettings, _checkpoint_settings
from maniptrans.retarget.settings import RetargetSettings

DEFAULT = EnvSettings(
    OmegaConf.structured(EnvConfig()), OmegaConf.structured(SimConfig()), OmegaConf.structured(ObjectsConfig())
)


def _checkpoint(retarget: dict | None) -> dict:
    config = {"embodiment": {"name": "inspire"}}
    if retarget is not None:
        config["embodiment"]["retarget"] = retarget
    return {"config": config, "meta": {"env_task": None}}


def test_the_runs_retarget_block_is_the_evaluations():
    block = {"coupling_weight": 10.0, "clearance_weight": None, "clearance_free_depth": None}
    settings = _checkpoint_settings(_checkpoint(block), DEFAULT)
    assert settings.retarget == RetargetSettings(coupling_weight=10.0)  # null entries keep the defaults
    assert settings.retarget.clearance_free_depth == RetargetSettings().clearance_free_depth


def test_a_checkpoint_without_the_block_keeps_the_evaluations_own():
    assert _checkpoint_settings(_checkpoint(None), DEFAULT).retarget is None  # None: the embodiment's own
    mine = EnvSettings(DEFAULT.env, DEFAULT.sim, DEFAULT.objects, RetargetSettings(clearance_weight=1.0))
    assert _checkpoint_settings(_checkpoint(None), mine).retarget == RetargetSettings(clearance_weight=1.0)


def test_the_evaluation_env_retargets_with_the_jobs_settings(monkeypatch):
    import maniptrans.eval.evaluate as evaluate

    seen = []

    def spy(embodiment, sequences, sides, settings=None):
        seen.append(settings)
        raise RuntimeError("stop before building the env")

    monkeypatch.setattr(evaluate, "retargeted_inits", spy)
    ev = evaluate.Evaluation(None, DEFAULT)
    job = _checkpoint_settings(_checkpoint({"coupling_weight": 10.0}), DEFAULT)

    class Seq:
        sides = ["right"]

    with pytest.raises(RuntimeError, match="stop before"):
        ev._env([Seq()], job, "residual")
    assert seen == [RetargetSettings(coupling_weight=10.0)]
