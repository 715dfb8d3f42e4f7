"""Values no schema type can refuse are refused before anything heavy starts, with the key named."""

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from maniptrans.config import conf_dir, register_configs
from maniptrans.validation import ConfigValueError, validate_config


def composed(*overrides):
    register_configs()
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


@pytest.mark.parametrize(
    "override, key",
    [
        ("sim.timestep=0", "sim.timestep=0"),
        ("sim.substeps=0", "sim.substeps=0"),
        ("stage.env.num_envs=0", "stage.env.num_envs=0"),
        ("algo.horizon=-1", "algo.horizon=-1"),
        ("algo.minibatch_size=0", "algo.minibatch_size=0"),
        ("stage.checkpoint_every=0", "stage.checkpoint_every=0"),
        ("logger.log_every=0", "logger.log_every=0"),
        ("stage.total_frames=100", "stage.total_frames=100: less than one batch"),
        ("algo.update_precision=half", "algo.update_precision=half: expected one of auto, float32, bfloat16"),
        ("algo.collect_precision=fp8", "algo.collect_precision=fp8: expected one of auto, float32, bfloat16"),
    ],
)
def test_impossible_values_are_named(override, key):
    validate_config(composed("stage=residual"))  # the defaults pass
    with pytest.raises(ConfigValueError, match=key.replace(".", r"\.")):
        validate_config(composed("stage=residual", override))


def test_the_cli_refuses_before_retargeting(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, "-m", "maniptrans", "stage=residual", "sim.timestep=0", f"hydra.run.dir={tmp_path}"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode != 0 and "sim.timestep=0.0: expected a positive value" in proc.stderr + proc.stdout
    assert not (tmp_path / "resolved_config.yaml").exists()


def test_a_steady_share_of_diverging_steps_fails_the_run():
    from omegaconf import OmegaConf

    from maniptrans.rl.train import DivergenceError, _check_divergence

    stage = OmegaConf.create({"max_diverged_share": 0.02})
    _check_divergence(900, 4 * 1000, 1000, stage)  # too early to judge
    _check_divergence(90, 5 * 1000, 1000, stage)  # 1.8%: physics happens
    with pytest.raises(DivergenceError, match=r"463 of 5000 env steps diverged \(9.3% > stage.max_diverged_share"):
        _check_divergence(463, 5 * 1000, 1000, stage)
