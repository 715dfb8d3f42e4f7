"""Rollout videos: readable MP4s, keypoints and ghosts drawn where they belong, a clear error without GL."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest

from maniptrans.embodiments import load_embodiment
from maniptrans.export.render import RenderingUnavailable
from maniptrans.export.video import (
    build_render_model,
    keypoint_offsets,
    render_frames,
    render_rollout,
    rollout_objects,
    set_frame,
    write_mp4,
)
from tests.visual_fixtures import fk_rollout

W, H = 160, 120


@pytest.fixture(scope="module")
def rollout():
    return fk_rollout(("right",), T=12, with_object=True)


@pytest.fixture(scope="module")
def mano():
    return load_embodiment("mano")


def read_mp4(path):
    import av

    with av.open(str(path)) as c:
        return [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]


def frames(rollout, emb, ghost=True, hand_alpha=1.0, **kw):
    rm = build_render_model(emb, list(rollout.hands), rollout_objects(rollout), ghost=ghost, hand_alpha=hand_alpha)
    return np.stack(list(render_frames(rollout, rm, width=W, height=H, overlay=False, **kw)))


def test_rollout_renders_to_a_readable_mp4(gl, rollout, mano, tmp_path):
    out = render_rollout(rollout, mano, tmp_path / "v" / "roll.mp4", width=W, height=H, fps=30)
    video = read_mp4(out)
    assert len(video) == rollout.num_frames
    assert video[0].shape == (H, W, 3)
    assert [p.name for p in out.parent.iterdir()] == ["roll.mp4"]  # no temporary file left
    assert video[0].std() > 5  # not a blank frame


def test_keypoints_are_drawn_beside_and_over(gl, rollout, mano):
    # a fixed camera: the auto camera frames the keypoints too
    none = frames(rollout, mano, keypoints="none", max_frames=2, camera="overview")
    beside = frames(rollout, mano, keypoints="beside", max_frames=2, camera="overview")
    # over the hand: a translucent hand shows the skeleton inside it (render_rollout's default for "over")
    none_half = frames(rollout, mano, keypoints="none", max_frames=2, camera="overview", hand_alpha=0.5)
    over = frames(rollout, mano, keypoints="over", max_frames=2, camera="overview", hand_alpha=0.5)
    for drawn, base in ((beside, none), (over, none_half)):
        changed = np.abs(drawn.astype(int) - base.astype(int)).sum(-1) > 30
        assert changed.mean() > 0.002, changed.mean()
    # the skeleton is pink: the changed pixels of the side-by-side view are mostly red-dominant
    diff = np.abs(beside.astype(int) - none.astype(int)).sum(-1) > 30
    px = beside[diff].astype(int)
    assert (px[:, 0] > px[:, 1] + 30).mean() > 0.5


def test_beside_offsets_go_away_from_the_rest_of_the_scene():
    r = fk_rollout(("right", "left"), T=4, with_object=False)
    right_axis = np.array([0.0, 1.0, 0.0])  # the right hand is at lower y than the left
    off = keypoint_offsets(r, "beside", 0.2, right_axis)
    assert off["right"][1] == pytest.approx(-0.2) and off["left"][1] == pytest.approx(0.2)
    assert np.allclose(keypoint_offsets(r, "over", 0.2, right_axis)["right"], 0)
    assert np.allclose(keypoint_offsets(r, "beside", [0, 0, 0.1], right_axis)["left"], [0, 0, 0.1])
    with pytest.raises(ValueError, match="keypoints='sideways'"):
        keypoint_offsets(r, "sideways", 0.2, right_axis)


def test_ghost_sits_at_the_reference_and_is_drawn(gl, rollout, mano):
    moved = copy.deepcopy(rollout)
    moved.objects[0].state[:, 0] += 0.12  # the simulated object 12 cm away from its reference
    rm = build_render_model(mano, ["right"], rollout_objects(moved))
    set_frame(rm, moved, 5)
    o = moved.objects[0]
    ghost = rm.ghost_body[o.name]
    np.testing.assert_allclose(rm.data.xpos[ghost], o.ref_pos[5], atol=1e-9)
    np.testing.assert_allclose(rm.data.xquat[ghost], o.ref_quat[5], atol=1e-9)
    np.testing.assert_allclose(rm.data.xpos[rm.model.body(o.name).id], o.state[5, :3], atol=1e-9)
    assert (rm.model.geom_contype[rm.model.geom_bodyid == ghost] == 0).all()
    assert np.allclose(rm.model.geom_rgba[rm.model.geom_bodyid == ghost, 3], 0.3)
    with_ghost = frames(moved, mano, ghost=True, keypoints="none", max_frames=1, camera="overview")
    without = frames(moved, mano, ghost=False, keypoints="none", max_frames=1, camera="overview")
    assert (np.abs(with_ghost.astype(int) - without.astype(int)).sum(-1) > 20).mean() > 0.002


def test_without_gl_the_error_says_what_to_install(rollout, mano, tmp_path, monkeypatch):
    def no_gl(*args, **kwargs):
        raise RuntimeError("gladLoadGL error")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    with pytest.raises(RenderingUnavailable, match="MUJOCO_GL=.*libegl1"):
        render_rollout(rollout, mano, tmp_path / "x.mp4", width=W, height=H)
    assert not list(tmp_path.iterdir())


def test_write_mp4_checks_its_frames(tmp_path):
    with pytest.raises(ValueError, match="even"):
        write_mp4([np.zeros((11, 16, 3), np.uint8)], tmp_path / "a.mp4", 30)
    with pytest.raises(ValueError, match="no frames"):
        write_mp4([], tmp_path / "b.mp4", 30)
    with pytest.raises(ValueError, match="frame 1"):
        write_mp4([np.zeros((16, 16, 3), np.uint8), np.zeros((8, 16, 3), np.uint8)], tmp_path / "c.mp4", 30)
    assert not list(tmp_path.iterdir())
    path, n = write_mp4((np.full((16, 32, 3), 40 * i, np.uint8) for i in range(5)), tmp_path / "d.mp4", 24)
    assert n == 5 and len(read_mp4(path)) == 5


def test_unknown_camera_is_named(rollout, mano, tmp_path):
    with pytest.raises(ValueError, match="camera='top'.*overview"):
        render_rollout(rollout, mano, tmp_path / "x.mp4", width=W, height=H, camera="top")
    assert not list(tmp_path.iterdir())
