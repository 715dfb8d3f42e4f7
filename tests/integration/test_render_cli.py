"""``stage=render`` end to end: a short Retarget-Only rollout of a bundled sample to an MP4 and a tracking-error
plot, and a training run's TensorBoard curves."""

import json

from PIL import Image

from tests.integration.test_cli import run_app


def test_render_stage_writes_video_and_plots(tmp_path):
    from torch.utils.tensorboard import SummaryWriter

    train_run = tmp_path / "train"
    w = SummaryWriter(str(train_run / "tensorboard"))
    for i in range(3):
        w.add_scalar("train/reward", 0.1 * i, 1024 * (i + 1))
        w.add_scalar("train/reached_end_rate", 0.2 * i, 1024 * (i + 1))
    w.close()
    run_dir = tmp_path / "render"
    run_app(
        [
            "stage=render",
            "stage.sequence=grasp_lift_box",
            "stage.max_frames=8",
            "stage.width=160",
            "stage.height=120",
            f"stage.run_dir={train_run}",
            f"hydra.run.dir={run_dir}",
        ],
        cwd=tmp_path,
    )
    result = json.loads((run_dir / "result.json").read_text())
    assert result["sequence"] == "grasp_lift_box" and result["frames"] == 8
    assert Image.open(run_dir / "training_curves.png").size == (2 * 320, 240)
    assert Image.open(run_dir / "tracking_errors.png").size == (800, 560)
    if result["video"] is None:  # no GL here: the stage says so and still writes the plots
        assert "MUJOCO_GL" in result["video_skipped"]
        return
    import av

    with av.open(result["video"]) as c:
        frames = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
    assert len(frames) == 8 and frames[0].shape == (120, 160, 3)
