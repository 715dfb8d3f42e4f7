"""Resuming refuses a changed config, except the budget and keys that older runs did not have yet."""

import pytest
from omegaconf import OmegaConf

from maniptrans.resume import check_resume_config


def test_only_the_budget_and_newly_added_keys_may_differ(tmp_path):
    old = {"stage": {"name": "transfer", "total_frames": 100}, "data": {"name": "npz"}, "seed": 0}
    OmegaConf.save(OmegaConf.create(old), tmp_path / "resolved_config.yaml")
    new = {
        "stage": {"name": "transfer", "total_frames": 200, "run": "maniptrans.app.transfer_stage"},
        "data": {"name": "npz", "loader": "maniptrans.data.loaders.npz.load_npz"},
        "seed": 0,
    }
    check_resume_config(tmp_path, OmegaConf.create(new))  # a run from before stage.run and data.loader existed
    with pytest.raises(ValueError, match=r"seed: 0 -> 1"):
        check_resume_config(tmp_path, OmegaConf.create({**new, "seed": 1}))
    old["stage"]["run"] = "maniptrans.app.transfer_stage"
    OmegaConf.save(OmegaConf.create(old), tmp_path / "resolved_config.yaml")
    changed = {**new, "stage": {**new["stage"], "run": "my_plugin.transfer"}}
    with pytest.raises(ValueError, match=r"stage.run: 'maniptrans.app.transfer_stage' -> 'my_plugin.transfer'"):
        check_resume_config(tmp_path, OmegaConf.create(changed))
