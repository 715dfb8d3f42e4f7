"""``python -m maniptrans stage=export`` end to end on a bundled sample, with a resumed rerun."""

import importlib.util
import json

import pytest

from maniptrans.export.dexmanipnet import read_rollouts, read_sequence_info
from maniptrans.export.frames import FrameDataset
from tests.integration.test_cli import run_app


def _has_recorder() -> bool:
    if importlib.util.find_spec("maniptrans.eval.evaluate") is None:
        return False
    from maniptrans.eval import rollout

    return hasattr(rollout, "record_rollouts")


pytestmark = pytest.mark.skipif(
    not _has_recorder(), reason="needs maniptrans.eval.rollout.record_rollouts and maniptrans.eval.evaluate"
)


def test_export_stage_writes_and_resumes(tmp_path):
    out = tmp_path / "ds"
    args = [
        "stage=export",
        "stage.sequences=[grasp_lift_box]",
        "stage.max_frames=12",
        f"stage.output_dir={out}",
        "logger.progress=false",
        "sim.threads=1",
    ]
    proc = run_app([*args, f"hydra.run.dir={tmp_path / 'r1'}"], cwd=tmp_path)
    assert "grasp_lift_box_rh" in proc.stdout and "1 written" in proc.stdout
    result = json.loads((tmp_path / "r1" / "result.json").read_text())
    entry = result["sequences"]["grasp_lift_box_rh"]
    assert entry["status"] == "written" and entry["successful"] + entry["failed"] == 1
    assert result["output_dir"] == str(out) and result["filter_alpha"] == 0.4
    (stored,) = read_rollouts(out, "grasp_lift_box", which="all")
    r = stored.rollout
    assert r.method == "retarget_only" and r.embodiment == "inspire" and 1 < r.num_frames <= 12
    assert r.hands["right"].q.shape[1] == 12 and r.objects[0].name == "object"
    info = read_sequence_info(out / "sequences" / "grasp_lift_box_rh")
    assert info["type"] == "rh" and info["dexhand"] == "inspire" and info["filter_alpha"] == 0.4
    assert info["rollout_metrics"][0]["success"] == stored.success
    frames = FrameDataset(out, which="all").frames
    assert frames["action"].shape == (r.num_frames - 1, 18)

    again = run_app([*args, f"hydra.run.dir={tmp_path / 'r2'}"], cwd=tmp_path)
    assert "0 written, 1 already complete" in again.stdout
    assert json.loads((tmp_path / "r2" / "result.json").read_text())["skipped"] == 1


def test_export_of_a_trained_residual_checkpoint(tmp_path):
    """Imitator -> residual (a few iterations each) -> export from the residual run dir, with no filter."""
    tiny = [
        "algo.network.encoder=[]",
        "algo.network.trunk=[32]",
        "algo.horizon=8",
        "algo.epochs=1",
        "logger.progress=false",
        "sim.threads=1",
        "stage.env.num_envs=8",
        "stage.total_frames=128",
    ]
    imi, res = tmp_path / "imitator", tmp_path / "residual"
    run_app(["stage=imitator", "data=npz", "data.sequences=[grasp_lift_box]", *tiny, f"hydra.run.dir={imi}"], tmp_path)
    ckpt = json.loads((imi / "result.json").read_text())["checkpoint"]
    run_app(
        ["stage=residual", "stage.sequence=grasp_lift_box", f"stage.imitator_ckpt.right={ckpt}", *tiny]
        + [f"hydra.run.dir={res}"],
        tmp_path,
    )
    out = tmp_path / "ds"
    args = ["stage=export", f"stage.checkpoint={res}", "stage.filter_alpha=null", "stage.max_frames=10"]
    proc = run_app(
        [*args, f"stage.output_dir={out}", "logger.progress=false", f"hydra.run.dir={tmp_path / 'e'}"], tmp_path
    )
    assert "grasp_lift_box_rh" in proc.stdout and "maniptrans" in proc.stdout
    (stored,) = read_rollouts(out, which="all")
    assert stored.rollout.method == "maniptrans" and stored.rollout.sequence == "grasp_lift_box"
    assert read_sequence_info(out / "sequences" / "grasp_lift_box_rh")["filter_alpha"] is None
