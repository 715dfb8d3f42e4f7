"""PNG plots: training curves from a TensorBoard log, per-frame tracking errors of rollouts."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from PIL import Image

from maniptrans.export.frame_errors import frame_errors, running_mean
from maniptrans.export.plots import plot_tracking_errors, plot_training_curves, read_scalars, select_tags
from tests.visual_fixtures import fk_rollout


@pytest.fixture(scope="module")
def tb_log(tmp_path_factory):
    from torch.utils.tensorboard import SummaryWriter

    run = tmp_path_factory.mktemp("run")
    w = SummaryWriter(str(run / "tensorboard"))
    for i in range(6):
        frames = 4096 * (i + 1)
        w.add_scalar("train/reward", 0.1 * i, frames)
        w.add_scalar("train/E_ft_cm", 5.0 - 0.5 * i, frames)
        w.add_scalar("reward_terms/object_pos", 0.2 * i, frames)
        w.add_scalar("perf/frames_per_s", 900.0, frames)
    w.close()
    return run


def test_scalars_are_read_in_frame_order(tb_log):
    series = read_scalars(tb_log / "tensorboard")
    assert set(series) == {"train/reward", "train/E_ft_cm", "reward_terms/object_pos", "perf/frames_per_s"}
    steps, values = series["train/E_ft_cm"]
    assert steps.tolist() == [4096 * k for k in range(1, 7)]
    np.testing.assert_allclose(values, 5.0 - 0.5 * np.arange(6), rtol=1e-6)
    assert set(read_scalars(tb_log)) == set(series)  # the run dir works too


def test_training_curves_png_has_one_panel_per_tag(tb_log, tmp_path):
    out = plot_training_curves(tb_log / "tensorboard", tmp_path / "curves.png", ncols=2)
    assert Image.open(out).size == (2 * 320, 2 * 240)  # 4 tags, 2 columns
    out = plot_training_curves(tb_log, tmp_path / "train.png", tags=["train/*"])
    assert Image.open(out).size == (2 * 320, 240)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["curves.png", "train.png"]  # no temporary files


def test_tags_are_ordered_and_missing_ones_are_named():
    tags = ["perf/x", "reward_terms/a", "train/E_ft_cm", "train/reward", "curriculum/g"]
    assert select_tags(tags, None) == ["train/reward", "train/E_ft_cm", "reward_terms/a", "curriculum/g", "perf/x"]
    with pytest.raises(KeyError, match="'eval/\\*' is not in the log"):
        select_tags(tags, ["eval/*"])


def test_no_event_files_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no TensorBoard event files"):
        plot_training_curves(tmp_path, tmp_path / "x.png")


def test_frame_errors_in_cm_and_degrees():
    r = copy.deepcopy(fk_rollout(("right",), T=6))
    h, o = r.hands["right"], r.objects[0]
    h.tips = h.tips + np.array([0.02, 0.0, 0.0])  # 2 cm
    h.keypoints = h.keypoints + np.array([0.0, 0.0, 0.05])  # 5 cm
    o.state[:, :3] += np.array([0.0, 0.03, 0.04])  # 5 cm
    o.state[:, 3:7] = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]  # 90 deg about z from the identity reference
    o.ref_quat[:] = [1.0, 0, 0, 0]
    e = frame_errors(r)
    np.testing.assert_allclose(e["E_ft"], 2.0)
    np.testing.assert_allclose(e["E_j"], 5.0)
    np.testing.assert_allclose(e["E_t"], 5.0)
    np.testing.assert_allclose(e["E_r"], 90.0, atol=1e-6)
    np.testing.assert_allclose(running_mean(np.array([1.0, 3.0, 5.0])), [1.0, 2.0, 3.0])


def test_tracking_error_plot_of_rollouts(tmp_path):
    a = fk_rollout(("right",), T=10, method="exact")
    b = copy.deepcopy(a)
    b.method, b.terminated = "drifting", True
    b.objects[0].state[:, 0] += np.linspace(0, 0.05, 10)
    out = plot_tracking_errors([a, b], tmp_path / "errors.png")
    assert Image.open(out).size == (2 * 400, 2 * 280)  # E_t, E_r, E_j, E_ft
    hand_only = fk_rollout(("right", "left"), T=5, with_object=False)
    out = plot_tracking_errors(hand_only, tmp_path / "hands.png")
    assert Image.open(out).size == (2 * 400, 280)  # E_j, E_ft
    with pytest.raises(ValueError, match="2 labels for 1 rollouts"):
        plot_tracking_errors(hand_only, tmp_path / "bad.png", labels=["a", "b"])


def test_frame_errors_average_to_the_paper_metrics():
    from maniptrans.eval.metrics import score

    r = copy.deepcopy(fk_rollout(("right",), T=8))
    rng = np.random.default_rng(0)
    h, o = r.hands["right"], r.objects[0]
    h.tips, h.keypoints = (
        h.tips + rng.normal(0, 0.01, h.tips.shape),
        h.keypoints + rng.normal(0, 0.01, h.keypoints.shape),
    )
    o.state[:, :3] += rng.normal(0, 0.01, (8, 3))
    m, e = score(r), frame_errors(r)
    for k in ("E_ft", "E_j", "E_t", "E_r"):
        assert e[k].mean() == pytest.approx(getattr(m, k), rel=1e-6, abs=1e-9), k
