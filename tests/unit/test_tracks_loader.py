"""The ``tracks`` loader on capture-like clips written by ``maniptrans.data.realism`` from the bundled samples."""

import numpy as np
import pytest
from omegaconf import OmegaConf

from maniptrans.config import DATA_SCHEMAS, project_root
from maniptrans.data.loaders import load_data
from maniptrans.data.loaders.tracks import TrackError, load_track_file
from maniptrans.data.preprocess import resample
from maniptrans.data.realism import CaptureRealism, write_capture_clip
from maniptrans.geometry import quat_to_matrix


def samples(name):
    cfg = OmegaConf.merge(
        OmegaConf.structured(DATA_SCHEMAS["npz"]),
        {"path": str(project_root() / "datasets" / "samples"), "preprocess": {"wrist_shift": False}},
    )
    return next(s for s in load_data(cfg) if s.name == name)


def tracks_cfg(path, **kw):
    return OmegaConf.merge(OmegaConf.structured(DATA_SCHEMAS["tracks"]), {"path": str(path), **kw})


@pytest.fixture(scope="module")
def bimanual():
    return samples("bimanual_lift")


@pytest.mark.parametrize("kind", ["nan", "zeros", "origin"])
def test_30fps_two_hand_clip_in_mm_with_invalid_ends_loads_in_metres(tmp_path, bimanual, kind):
    realism = CaptureRealism(invalid_start=3, invalid_end=4, invalid_kind=kind)
    path = write_capture_clip(bimanual, tmp_path, realism)
    seq = load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001))
    ref = resample(bimanual, 30.0)
    assert seq.fps == 30.0 and seq.sides == ["right", "left"] and seq.object_names == ["object"]
    assert seq.num_frames == ref.num_frames - 7  # the invalid end frames are cropped
    # the off-centre mesh origin is carried by the pose: the object's centre follows the reference to < 0.1 mm
    o = seq.objects["object"]
    centre = o.pos.double().numpy() - np.einsum(
        "tij,j->ti", quat_to_matrix(o.quat.double()).numpy(), np.asarray(realism.mesh_origin)
    )
    assert np.abs(centre - ref.objects["object"].pos.double().numpy()[3:-4]).max() < 1e-4
    wrist = seq.hands["left"].joints[:, 0].double().numpy()
    assert np.abs(wrist - ref.hands["left"].joints[3:-4, 0].double().numpy()).max() < 1e-5
    assert np.isfinite(seq.hands["right"].joints.numpy()).all()


def test_table_at_zero_from_the_lowest_object_point_and_tips_off_the_skin(tmp_path, bimanual):
    write_capture_clip(bimanual, tmp_path / "clip", CaptureRealism())
    # through the full chain (60 fps, tip distances from the repaired mm mesh)
    seq = load_data(tracks_cfg(tmp_path / "clip", unit_scale=0.001))[0]
    assert seq.fps == 60.0
    from maniptrans.data.mano_model import lowest_point
    from maniptrans.data.objects import object_mesh

    o = seq.objects["object"]
    v = np.asarray(object_mesh(o.mesh_path).vertices)
    assert abs(lowest_point(v, quat_to_matrix(o.quat.double()).numpy(), o.pos.double().numpy())) < 1e-4
    d = seq.hands["right"].tip_object_dist.numpy()
    grasp = d[np.isfinite(d) & (np.abs(d) < 0.012)]
    assert len(grasp) > 50 and np.median(grasp) > 0.003  # keypoints sit mm off the surface, not on it
    assert (grasp < 0).any()  # and some frames penetrate it


def test_mm_clip_read_as_metres_is_refused_naming_file_key_and_fix(tmp_path, bimanual):
    path = write_capture_clip(bimanual, tmp_path, CaptureRealism())
    with pytest.raises(TrackError, match=r"bimanual_lift\.npz: key 'right_joints'.*unit_scale=0\.001"):
        load_track_file(path, tracks_cfg(tmp_path))


def test_long_gap_inside_a_clip_is_refused_and_a_short_one_interpolated(tmp_path, bimanual, caplog):
    path = write_capture_clip(bimanual, tmp_path, CaptureRealism(invalid_start=0, invalid_end=0))
    z = dict(np.load(path))
    z["left_joints"][40:43] = np.nan
    np.savez(path, **z)
    seq = load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001))
    assert np.isfinite(seq.hands["left"].joints.numpy()).all() and "40-42" in caplog.text
    z["left_joints"][50:60] = 0.0
    np.savez(path, **z)
    with pytest.raises(TrackError, match=r"invalid frames inside the clip \(40-42, 50-59\).*max_gap=5"):
        load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001))


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("right_joints", np.zeros((10, 20, 3)), r"key 'right_joints' has shape \(10, 20, 3\); expected \(T, 21, 3\)"),
        ("object_pose", np.ones((121, 5)), r"key 'object_pose' has shape \(121, 5\); expected \(T, 7\)"),
        ("object_pose", np.full((121, 7), 2.0), r"key 'object_pose': quaternions .* not unit length"),
        ("object_mesh", np.asarray("missing.obj"), r"missing\.obj: object mesh not found"),
    ],
)
def test_bad_arrays_are_refused_naming_file_and_key(tmp_path, bimanual, key, value, message):
    path = write_capture_clip(bimanual, tmp_path, CaptureRealism(invalid_start=0, invalid_end=0))
    z = dict(np.load(path))
    z[key] = value
    np.savez(path, **z)
    with pytest.raises(TrackError, match=message):
        load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001))


def test_axis_angle_and_matrix_poses_and_y_up_give_the_same_sequence(tmp_path, bimanual):
    from scipy.spatial.transform import Rotation

    path = write_capture_clip(bimanual, tmp_path, CaptureRealism(invalid_start=0, invalid_end=0))
    base = load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001))
    z = dict(np.load(path))
    q = z["object_pose"][:, :4]
    rot = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    z["object_pose"] = np.concatenate([rot.as_rotvec(), z["object_pose"][:, 4:]], -1)
    from maniptrans.data.mano_model import UP_ROTATIONS

    y_up = UP_ROTATIONS["y"].T  # z-up world -> a y-up dataset (the loader applies UP_ROTATIONS["y"])
    z["object_pose"][:, 3:] = z["object_pose"][:, 3:] @ y_up.T
    z["object_pose"][:, :3] = (Rotation.from_matrix(y_up) * Rotation.from_rotvec(z["object_pose"][:, :3])).as_rotvec()
    for side in ("right", "left"):
        z[f"{side}_joints"] = z[f"{side}_joints"] @ y_up.T
    np.savez(path, **z)
    other = load_track_file(path, tracks_cfg(tmp_path, unit_scale=0.001, up_axis="y"))
    assert np.abs(other.objects["object"].pos.numpy() - base.objects["object"].pos.numpy()).max() < 1e-5
    assert np.abs(other.hands["right"].joints.numpy() - base.hands["right"].joints.numpy()).max() < 1e-5
