"""Learning tests: measured improvement within a fixed frame budget, seeded (``-m slow``, a few minutes)."""

import json

import pytest

from tests.integration.test_cli import run_app


@pytest.mark.slow
def test_imitator_lowers_fingertip_error_on_synthetic_hand_only_data(tmp_path):
    """The Inspire imitator on 9 synthetic hand-only clips (8 train, 1 held out), 300k frames: the held-out mean
    fingertip error of the deterministic policy falls by at least a third (measured: 6.41 -> 3.57 cm, seed 0)."""
    run_dir = tmp_path / "imitator"
    run_app(
        [
            "stage=imitator",
            "data=hand_only",
            "data.num_sequences=9",
            "stage.total_frames=300000",
            "stage.env.num_envs=256",
            "logger.progress=false",
            "seed=0",
            f"hydra.run.dir={run_dir}",
        ],
        cwd=tmp_path,
        timeout=3600,  # a hang guard
    )
    result = json.loads((run_dir / "result.json").read_text())
    before, after = result["eval_initial"], result["eval"]
    assert after["E_ft_cm"] < 2 / 3 * before["E_ft_cm"], (before, after)
