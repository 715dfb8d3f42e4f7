"""GRAB / OakInk-V2 / ARCTIC loaders and the MANO model reader, end to end on small files in the official layouts.

There is no real MANO model here: ``tests/stand_in_mano.py`` generates a structurally valid stand-in whose rest
joints are known, and ``fk16`` (scipy) is the independent forward kinematics the loaders are checked against.
"""

from __future__ import annotations

import json
import logging
import pickle
import sys

import numpy as np
import pytest
import torch
import trimesh
from scipy.spatial.transform import Rotation

from maniptrans.config import ArcticDataConfig, GrabDataConfig, OakInk2DataConfig
from maniptrans.data.loaders import load_raw
from maniptrans.data.mano_model import (
    KIND_CHUMPY,
    KIND_NPZ,
    KIND_PICKLE,
    ManoModel,
    find_mano_file,
    read_mano_file,
)
from tests import stand_in_mano as S

OP_NON_TIP = [k for k, m in enumerate(S.MANO_TO_OPENPOSE) if m < 16]  # OpenPose slots holding MANO joints
# y-up -> z-up as the official OakInk-V2 code: Rz(-90 deg) @ Rx(90 deg)
Y_UP = Rotation.from_euler("z", -90, degrees=True).as_matrix() @ Rotation.from_euler("x", 90, degrees=True).as_matrix()


@pytest.fixture(scope="module")
def models():
    return {side: S.make_stand_in(side) for side in ("right", "left")}


@pytest.fixture(scope="module")
def mano_dir(tmp_path_factory, models):
    d = tmp_path_factory.mktemp("mano")
    for side, m in models.items():
        S.write_clean_pickle(d, side, m)
    return d


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path / "cache"))


def rotmat(q: torch.Tensor) -> np.ndarray:
    """Rotation matrices of wxyz quaternions."""
    q = q.double().numpy()
    return Rotation.from_quat(q[..., [1, 2, 3, 0]]).as_matrix()


def save_mesh(path, mesh: trimesh.Trimesh):
    path.parent.mkdir(parents=True, exist_ok=True)
    mesh.export(path)
    return path


def box(extents, center=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=extents)
    m.apply_translation(center)
    return m


# --------------------------------------------------------------------------------------------- MANO files
def test_missing_model_file_names_file_folder_and_source(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        find_mano_file("right", tmp_path)
    msg = str(e.value)
    assert "MANO_RIGHT.pkl" in msg and str(tmp_path) in msg and "https://mano.is.tue.mpg.de" in msg


@pytest.mark.parametrize(
    "writer, kind",
    [(S.write_clean_pickle, KIND_PICKLE), (S.write_npz, KIND_NPZ), (S.write_chumpy_pickle, KIND_CHUMPY)],
)
def test_reads_every_model_kind_and_logs_it(tmp_path, caplog, models, writer, kind):
    path = writer(tmp_path / "models", "right")  # the MANO download's mano_v1_2/models style sub-folder
    assert "chumpy" not in sys.modules  # the chumpy route must not need chumpy
    arrays, found = read_mano_file(path)
    assert found == kind
    ref = models["right"]
    np.testing.assert_array_equal(np.asarray(arrays["shapedirs"]), ref["shapedirs"])  # Select picked the 10 real
    np.testing.assert_array_equal(np.asarray(arrays["v_template"]), ref["v_template"])
    np.testing.assert_array_equal(np.asarray(arrays["J_regressor"]), ref["J_regressor"].toarray())
    with caplog.at_level(logging.INFO, logger="maniptrans.data.mano_model"):
        m = ManoModel("right", tmp_path)  # finds models/MANO_RIGHT.*
    assert m.kind == kind and m.path == path
    assert kind in caplog.text and str(path) in caplog.text
    np.testing.assert_allclose(m.rest_joints().numpy(), S.rest_joints(ref), atol=1e-6)


def test_missing_model_key_names_file_and_key(tmp_path, models):
    bad = dict(models["right"])
    del bad["weights"]
    path = S.write_clean_pickle(tmp_path, "right", bad)
    with pytest.raises(ValueError, match="weights") as e:
        ManoModel("right", tmp_path)
    assert str(path) in str(e.value)


def test_forward_keypoint_order_tips_and_wrist(mano_dir, models):
    ref = models["right"]
    rest = S.rest_joints(ref)
    m = ManoModel("right", mano_dir, flat_hand_mean=True)
    T = 4
    go = torch.tensor(Rotation.random(T, random_state=1).as_rotvec())
    tr = torch.tensor([[0.1, -0.2, 0.3]]).double().expand(T, 3)
    out = m(go, torch.zeros(T, 45), None, tr, return_vertices=True)
    assert out.joints.shape == (T, 21, 3) and out.vertices.shape == (T, 778, 3)
    # keypoint 0 is MANO J0: the rotation is about the wrist, so it only moves with transl
    np.testing.assert_allclose(out.joints[:, 0].numpy(), np.broadcast_to(rest[0], (T, 3)) + tr.numpy(), atol=1e-6)
    np.testing.assert_allclose(rotmat(out.wrist_quat), Rotation.from_rotvec(go.numpy()).as_matrix(), atol=1e-9)
    # OpenPose order: thumb CMC/MCP/IP = MANO 13-15, index MCP = MANO 1, ring MCP = MANO 10, pinky MCP = MANO 7
    expect = S.fk16(rest, np.concatenate([go.numpy()[:, None], np.zeros((T, 15, 3))], 1), tr.numpy())
    for k, j in [(1, 13), (2, 14), (3, 15), (5, 1), (9, 4), (13, 10), (17, 7)]:
        np.testing.assert_allclose(out.joints[:, k].numpy(), expect[:, j], atol=1e-6)
    # tips are the mesh vertices 745 (thumb), 317, 444, 556, 673
    for k, v in zip([4, 8, 12, 16, 20], [745, 317, 444, 556, 673], strict=True):
        np.testing.assert_allclose(out.joints[:, k].numpy(), out.vertices[:, v].numpy(), atol=1e-9)
    # the tip of the flat hand rotates rigidly about the wrist
    tip = np.einsum("tij,j->ti", Rotation.from_rotvec(go.numpy()).as_matrix(), ref["v_template"][745] - rest[0])
    np.testing.assert_allclose(out.joints[:, 4].numpy(), tip + rest[0] + tr.numpy(), atol=2e-4)


def test_forward_pca_hands_mean_and_centering(mano_dir, models):
    ref = models["left"]
    rest = S.rest_joints(ref)
    T = 3
    rng = np.random.default_rng(2)
    go, pca, tr = rng.normal(size=(T, 3)), rng.normal(size=(T, 6)), rng.normal(size=(T, 3))
    m = ManoModel("left", mano_dir, use_pca=True, num_pca_comps=6, flat_hand_mean=False)
    out = m(torch.tensor(go), torch.tensor(pca), None, torch.tensor(tr), center_wrist=True)
    fingers = (pca @ ref["hands_components"][:6] + ref["hands_mean"]).reshape(T, 15, 3)
    expect = S.fk16(rest, np.concatenate([go[:, None], fingers], 1))
    expect = expect - expect[:, :1] + tr[:, None]  # centred on the wrist, then moved to transl
    np.testing.assert_allclose(
        out.joints[:, OP_NON_TIP].numpy(), expect[:, np.array(S.MANO_TO_OPENPOSE)[OP_NON_TIP]], atol=1e-6
    )
    np.testing.assert_allclose(out.joints[:, 0].numpy(), tr, atol=1e-9)


# --------------------------------------------------------------------------------------------- GRAB
def write_grab(root, models, T=12, name="mug_drink_1", seed=0, drop=None, nan=None):
    """A GRAB root with tools/ meshes and grab/s1/<name>.npz; returns (npz path, inputs)."""
    rng = np.random.default_rng(seed)
    sub = "tools/subject_meshes/male"
    meshes = "tools/object_meshes/contact_meshes"
    inputs = {"table_top": 0.77}
    hands = {}
    for side, key in (("right", "rhand"), ("left", "lhand")):
        vt = models[side]["v_template"] * 1.03  # the subject's own template
        save_mesh(root / sub / f"s1_{key}.ply", trimesh.Trimesh(vt, models[side]["f"], process=False))
        pca = rng.normal(size=(T, 24)) * 0.5
        params = {
            "global_orient": Rotation.random(T, random_state=seed + len(key)).as_rotvec(),
            "hand_pose": pca,
            "transl": np.array([0.1, 0.2, 0.9]) + rng.normal(scale=0.01, size=(T, 3)),
            "fullpose": pca @ models[side]["hands_components"][:24],
        }
        inputs[side] = dict(params, vtemp=vt)
        hands[key] = {"params": params, "vtemp": f"{sub}/s1_{key}.ply"}
    save_mesh(root / meshes / "mug.ply", box([0.06, 0.06, 0.1]))
    save_mesh(root / meshes / "table.ply", box([1.0, 0.6, 0.04]))  # top at +0.02 in its frame
    obj = {
        "transl": np.array([0.0, 0.1, 0.85]) + rng.normal(scale=0.01, size=(T, 3)),
        "global_orient": Rotation.random(T, random_state=seed + 7).as_rotvec(),
    }
    inputs["object"] = obj
    table = {"transl": np.tile([0.0, 0.0, 0.75], (T, 1)), "global_orient": np.zeros((T, 3))}
    body = {"transl": np.zeros((T, 3)), "global_orient": np.tile([np.pi / 2, 0.0, 0.0], (T, 1))}  # body +y -> z
    data = dict(
        gender="male",
        sbj_id="s1",
        obj_name="mug",
        motion_intent="drink",
        framerate=120.0,
        n_frames=T,
        n_comps=24,
        body={"params": body, "vtemp": "tools/subject_meshes/male/s1.ply"},
        object={"params": obj, "object_mesh": f"{meshes}/mug.ply"},
        table={"params": table, "table_mesh": f"{meshes}/table.ply"},
        contact={"body": np.zeros((T, 10)), "object": np.zeros((T, 8))},
        **hands,
    )
    if drop:
        del data[drop[0]]["params"][drop[1]]
    if nan:
        data[nan[0]]["params"][nan[1]][3, 1] = np.nan
    path = root / "grab" / "s1" / f"{name}.npz"
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, **data)
    return path, inputs


def test_grab_end_to_end(tmp_path, mano_dir, models):
    npz, inp = write_grab(tmp_path, models)
    write_grab(tmp_path, models, name="mug_pass_1", seed=5)
    cfg = GrabDataConfig(path=str(tmp_path / "grab"), sequences=["*drink*"], mano_model_dir=str(mano_dir))
    seqs = load_raw(cfg)
    assert len(seqs) == 1
    seq = seqs[0]
    assert seq.name == "s1/mug_drink_1" and seq.fps == 120.0 and seq.num_frames == 12
    assert seq.sides == ["right", "left"] and seq.object_names == ["mug"] and seq.description == "mug drink"
    shift = np.array([0.0, 0.0, inp["table_top"]])  # table mesh top (0.75 + 0.02) -> z = 0
    for side in ("right", "left"):
        p, h = inp[side], seq.hands[side]
        rest = np.asarray(models[side]["J_regressor"] @ p["vtemp"])  # J0 of the subject template
        np.testing.assert_allclose(h.joints[:, 0].numpy(), rest[0] + p["transl"] - shift, atol=1e-5)
        np.testing.assert_allclose(h.wrist_pos.numpy(), h.joints[:, 0].numpy())
        fingers = (p["hand_pose"] @ models[side]["hands_components"][:24]).reshape(-1, 15, 3)  # flat hand mean
        expect = S.fk16(rest, np.concatenate([p["global_orient"][:, None], fingers], 1), p["transl"] - shift)
        got = h.joints[:, OP_NON_TIP].numpy()
        np.testing.assert_allclose(got, expect[:, np.array(S.MANO_TO_OPENPOSE)[OP_NON_TIP]], atol=1e-5)
        np.testing.assert_allclose(
            rotmat(h.wrist_quat), Rotation.from_rotvec(p["global_orient"]).as_matrix(), atol=1e-5
        )
    o = seq.objects["mug"]
    np.testing.assert_allclose(o.pos.numpy(), inp["object"]["transl"] - shift, atol=1e-6)
    # row-vector convention: v_world = v @ R + t, i.e. the object-to-world rotation is R^T
    R = Rotation.from_rotvec(inp["object"]["global_orient"]).as_matrix()
    np.testing.assert_allclose(rotmat(o.quat), R.transpose(0, 2, 1), atol=1e-5)
    assert o.mesh_path.endswith("mug.ply") and trimesh.load(o.mesh_path).is_watertight
    assert o.articulation is None


def test_grab_bad_input_names_file_and_key(tmp_path, mano_dir, models):
    npz, _ = write_grab(tmp_path, models, drop=("rhand", "global_orient"))
    cfg = GrabDataConfig(path=str(npz), mano_model_dir=str(mano_dir))
    with pytest.raises(ValueError, match=r"rhand\.params\.global_orient") as e:
        load_raw(cfg)
    assert str(npz) in str(e.value)
    npz, _ = write_grab(tmp_path, models, nan=("object", "transl"))
    with pytest.raises(ValueError, match=r"object\.params\.transl.*NaN"):
        load_raw(cfg)


def test_grab_missing_mano_model(tmp_path, models):
    npz, _ = write_grab(tmp_path, models)
    cfg = GrabDataConfig(path=str(npz), mano_model_dir=str(tmp_path / "nowhere"))
    with pytest.raises(FileNotFoundError, match="MANO_RIGHT"):
        load_raw(cfg)


# --------------------------------------------------------------------------------------------- OakInk-V2
SEQ = "scene_01__A001++seq__0123456789abcdef0123__2023-01-01-10-00-00"


def write_oakink2(root, T=10, seed=0, drop_key=None):
    rng = np.random.default_rng(seed)
    fids = list(range(100, 100 + T))
    inputs = {"fids": fids}
    raw_mano = {fid: {} for fid in fids}
    for p in ("rh", "lh"):
        q = rng.normal(size=(T, 16, 4))
        q[:, 1:] = q[:, 1:] * 0.2 + np.array([1.0, 0, 0, 0])  # moderate finger bends
        q /= np.linalg.norm(q, axis=-1, keepdims=True)
        tsl = np.array([0.1, 0.25, 0.3]) + rng.normal(scale=0.01, size=(T, 3))  # y is up here
        betas = rng.normal(scale=0.5, size=(T, 10))
        inputs[p] = {"q": q, "tsl": tsl, "betas": betas}
        for t, fid in enumerate(fids):
            raw_mano[fid][f"{p}__pose_coeffs"] = torch.tensor(q[t][None], dtype=torch.float32)
            raw_mano[fid][f"{p}__tsl"] = torch.tensor(tsl[t][None], dtype=torch.float32)
            raw_mano[fid][f"{p}__betas"] = torch.tensor(betas[t][None], dtype=torch.float32)
    if drop_key:
        del raw_mano[fids[3]][drop_key]
    # O01 slides, O03 turns a little, O02 rests (lowest, it defines the table)
    centers = {
        "O01": np.array([0.0, 0.2, 0.0]) + np.linspace(0, 0.2, T)[:, None] * [1.0, 0.0, 0.0],
        "O02": np.tile([0.3, 0.15, 0.0], (T, 1)),
        "O03": np.tile([-0.3, 0.2, 0.1], (T, 1)),
    }
    rots = {
        "O01": np.tile(np.eye(3), (T, 1, 1)),
        "O02": np.tile(np.eye(3), (T, 1, 1)),
        "O03": Rotation.from_euler("y", np.linspace(0, 0.5, T)[:, None]).as_matrix(),
    }
    obj_transf = {}
    for obj in centers:
        M = np.tile(np.eye(4), (T, 1, 1))
        M[:, :3, :3], M[:, :3, 3] = rots[obj], centers[obj]
        obj_transf[obj] = {fid: M[t].astype(np.float32) for t, fid in enumerate(fids)}
        save_mesh(root / "object_preview" / "align_ds" / obj / f"{obj}.obj", box([0.1, 0.1, 0.1]))
    inputs.update(centers=centers, rots=rots)
    anno = {
        "mocap_frame_id_list": fids,
        "frame_id_list": fids[::4],
        "obj_list": list(centers),
        "obj_transf": obj_transf,
        "raw_mano": raw_mano,
        "raw_smplx": {fid: {"world_rot": torch.tensor([[1.0, 0.0, 0.0, 0.0]])} for fid in fids},  # body +y = up
    }
    path = root / "anno_preview" / f"{SEQ}.pkl"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        pickle.dump(anno, f)
    (root / "program").mkdir(exist_ok=True)
    (root / "program" / "task_target.json").write_text(json.dumps({SEQ.replace("++", "/"): "pour water"}))
    return path, inputs


def test_oakink2_end_to_end(tmp_path, mano_dir, models):
    pkl, inp = write_oakink2(tmp_path)
    seq = load_raw(OakInk2DataConfig(path=str(tmp_path), mano_model_dir=str(mano_dir)))[0]
    assert seq.name == SEQ and seq.fps == 120.0 and seq.num_frames == 10 and seq.description == "pour water"
    assert seq.sides == ["right", "left"]
    assert sorted(seq.object_names) == ["O01", "O03"]  # the two that move; O02 rests
    np.testing.assert_allclose(Y_UP @ [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], atol=1e-12)
    shift = np.array([0.0, 0.0, 0.15 - 0.05])  # O02's bottom (y = 0.10) is the table
    for side, p in (("right", "rh"), ("left", "lh")):
        h, x = seq.hands[side], inp[p]
        np.testing.assert_allclose(h.joints[:, 0].numpy(), x["tsl"] @ Y_UP.T - shift, atol=1e-5)  # wrist = tsl
        aa = Rotation.from_quat(x["q"][..., [1, 2, 3, 0]]).as_rotvec()  # (T, 16, 3)
        sd = models[side]["shapedirs"]
        for t in (0, 7):
            rest = np.asarray(models[side]["J_regressor"] @ (models[side]["v_template"] + sd @ x["betas"][t]))
            e = S.fk16(rest, aa[t : t + 1])[0]
            e = (e - e[0] + x["tsl"][t]) @ Y_UP.T - shift
            np.testing.assert_allclose(
                h.joints[t, OP_NON_TIP].numpy(), e[np.array(S.MANO_TO_OPENPOSE)[OP_NON_TIP]], atol=2e-5
            )
        wrist = Y_UP @ Rotation.from_quat(x["q"][:, 0, [1, 2, 3, 0]]).as_matrix()
        np.testing.assert_allclose(rotmat(h.wrist_quat), wrist, atol=1e-5)
    for name in ("O01", "O03"):
        o = seq.objects[name]
        np.testing.assert_allclose(o.pos.numpy(), inp["centers"][name] @ Y_UP.T - shift, atol=1e-6)
        np.testing.assert_allclose(rotmat(o.quat), Y_UP @ inp["rots"][name], atol=1e-5)
        assert o.mesh_path.endswith(f"{name}.obj")
    # no kept object goes below the table (the resting O02's bottom): box bottom = z - 0.05 * sum |R[2, :]|
    for o in seq.objects.values():
        assert (o.pos[:, 2].numpy() - 0.05 * np.abs(rotmat(o.quat)[:, 2]).sum(-1)).min() >= -1e-6


def test_oakink2_bad_input_and_smplx_route(tmp_path, mano_dir):
    pkl, _ = write_oakink2(tmp_path, drop_key="rh__tsl")
    cfg = OakInk2DataConfig(path=str(tmp_path), mano_model_dir=str(mano_dir))
    with pytest.raises(ValueError, match=r"raw_mano\[103\]\.rh__tsl") as e:
        load_raw(cfg)
    assert str(pkl) in str(e.value)
    with pytest.raises(NotImplementedError, match="use_smplx"):
        load_raw(OakInk2DataConfig(path=str(tmp_path), use_smplx=True))


# --------------------------------------------------------------------------------------------- ARCTIC
def write_arctic(root, models, T=8, seed=0):
    rng = np.random.default_rng(seed)
    seqs = root / "raw_seqs" / "s01"
    seqs.mkdir(parents=True)
    mano, inputs = {}, {}
    for side in ("right", "left"):
        mano[side] = {
            "rot": Rotation.random(T, random_state=seed + len(side)).as_rotvec(),
            "pose": rng.normal(scale=0.3, size=(T, 45)),
            "trans": np.array([0.0, 0.1, 0.2]) + rng.normal(scale=0.01, size=(T, 3)),
            "shape": rng.normal(scale=0.5, size=10),
            "fitting_err": np.zeros(T),
        }
    inputs["mano"] = mano
    np.save(seqs / "box_grab_01.mano.npy", mano)
    obj = np.zeros((T, 7))
    obj[:, 0] = np.linspace(0.0, 1.2, T)  # articulation (rad)
    obj[:, 1:4] = Rotation.from_euler("xz", np.c_[np.linspace(0, 0.3, T), np.linspace(0, 1.0, T)]).as_rotvec()
    obj[:, 4:7] = np.array([100.0, -50.0, 40.0]) + np.linspace(0, 30.0, T)[:, None]  # mm
    inputs["object"] = obj
    np.save(seqs / "box_grab_01.object.npy", obj)
    np.save(seqs / "box_grab_01.smplx.npy", {"global_orient": np.tile([np.pi / 2, 0, 0], (T, 1))})  # z-up body
    tmpl = root / "meta" / "object_vtemplates" / "box"
    mesh = box([100.0, 80.0, 60.0], center=(0.0, 0.0, 30.0))  # mm
    save_mesh(tmpl / "mesh.obj", mesh)
    parts = (trimesh.load(tmpl / "mesh.obj", process=False, force="mesh").vertices[:, 2] > 30.0).astype(int)
    (tmpl / "parts.json").write_text(json.dumps(parts.tolist()))
    return seqs / "box_grab_01.mano.npy", inputs


def test_arctic_end_to_end(tmp_path, mano_dir, models):
    path, inp = write_arctic(tmp_path, models)
    cfg = ArcticDataConfig(path=str(tmp_path / "raw_seqs"), mano_model_dir=str(mano_dir), sequences=["box_*"])
    seq = load_raw(cfg)[0]
    assert seq.name == "s01/box_grab_01" and seq.fps == 30.0 and seq.num_frames == 8
    assert seq.sides == ["right", "left"] and seq.object_names == ["box"]
    o, obj = seq.objects["box"], inp["object"]
    np.testing.assert_allclose(o.articulation.numpy(), obj[:, 0], atol=1e-6)  # kept as is
    assert o.articulation_vel is not None
    # the mesh is the metre copy of the mm template
    m = trimesh.load(o.mesh_path, process=False, force="mesh")
    np.testing.assert_allclose(m.bounds, [[-0.05, -0.04, 0.0], [0.05, 0.04, 0.06]], atol=1e-9)
    # mm -> m, table (lowest object point over the sequence) at z = 0
    R = Rotation.from_rotvec(obj[:, 1:4]).as_matrix()
    z_low = (np.einsum("tj,nj->tn", R[:, 2], np.asarray(m.vertices)) + obj[:, 6:7] / 1000).min()
    shift = np.array([0.0, 0.0, z_low])
    np.testing.assert_allclose(o.pos.numpy(), obj[:, 4:7] / 1000 - shift, atol=1e-6)
    np.testing.assert_allclose(rotmat(o.quat), R, atol=1e-5)
    world = np.einsum("tij,nj->tni", rotmat(o.quat), np.asarray(m.vertices)) + o.pos.numpy()[:, None]
    assert abs(world[..., 2].min()) < 1e-5
    for side in ("right", "left"):
        p, h = inp["mano"][side], seq.hands[side]
        v = models[side]["v_template"] + models[side]["shapedirs"] @ p["shape"]
        rest = np.asarray(models[side]["J_regressor"] @ v)
        fingers = (p["pose"] + models[side]["hands_mean"]).reshape(-1, 15, 3)  # pose is relative to hands_mean
        e = S.fk16(rest, np.concatenate([p["rot"][:, None], fingers], 1), p["trans"] - shift)
        np.testing.assert_allclose(h.joints[:, 0].numpy(), rest[0] + p["trans"] - shift, atol=1e-5)
        got = h.joints[:, OP_NON_TIP].numpy()
        np.testing.assert_allclose(got, e[:, np.array(S.MANO_TO_OPENPOSE)[OP_NON_TIP]], atol=1e-5)
        np.testing.assert_allclose(rotmat(h.wrist_quat), Rotation.from_rotvec(p["rot"]).as_matrix(), atol=1e-5)


def test_an_arctic_template_with_top_and_bottom_loads_as_an_articulated_object(tmp_path, mano_dir, models):
    """Issue #16: the angle and both part meshes (base = bottom, part = top on ARCTIC's hinge), and fingertip
    distances to the lid at each frame's angle; the npz keeps it all."""
    from maniptrans.data.articulated import articulated_object_of, parse_joint
    from maniptrans.data.npz import load_sequence, save_sequence
    from maniptrans.data.preprocess import tip_object_distances

    path, inp = write_arctic(tmp_path, models)
    tmpl = tmp_path / "meta" / "object_vtemplates" / "box"
    save_mesh(tmpl / "bottom.obj", box([100.0, 80.0, 50.0], center=(0.0, 0.0, 25.0)))
    save_mesh(tmpl / "top.obj", box([100.0, 80.0, 10.0], center=(0.0, 0.0, 55.0)))
    cfg = ArcticDataConfig(path=str(tmp_path / "raw_seqs"), mano_model_dir=str(mano_dir))
    o = load_raw(cfg)[0].objects["box"]
    assert o.articulated
    np.testing.assert_allclose(o.articulation.numpy(), inp["object"][:, 0], atol=1e-6)
    base = trimesh.load(o.mesh_path, process=False, force="mesh")
    top = trimesh.load(o.part_mesh_path, process=False, force="mesh")
    np.testing.assert_allclose(base.bounds, [[-0.05, -0.04, 0.0], [0.05, 0.04, 0.05]], atol=1e-9)  # metres
    np.testing.assert_allclose(top.bounds, [[-0.05, -0.04, 0.05], [0.05, 0.04, 0.06]], atol=1e-9)
    spec = parse_joint(o.joint)
    assert spec["type"] == "hinge" and spec["axis"] == [0.0, 0.0, -1.0] and spec["anchor"] == [0.0, 0.0, 0.0]
    obj = articulated_object_of(o, max_hulls=2)
    assert obj.joint == "hinge" and len(obj.base.hulls) >= 1 and len(obj.part.hulls) >= 1
    # a fingertip placed on the rotated lid's corner at every frame is on the object's surface there
    seq = load_raw(cfg)[0]
    R = rotmat(seq.objects["box"].quat)
    corner_local = np.array([0.05, 0.04, 0.06])
    a = seq.objects["box"].articulation.numpy()
    hinge = Rotation.from_rotvec(-a[:, None] * np.array([[0.0, 0.0, 1.0]])).as_matrix()
    corner = np.einsum("tij,tj->ti", R, hinge @ corner_local) + seq.objects["box"].pos.numpy()
    seq.hands["right"].joints[:, 4] = torch.as_tensor(corner, dtype=torch.float32)
    d = tip_object_distances(seq, {"box": base}).hands["right"].tip_object_dist[:, 0]
    assert d.abs().max() < 1e-4, d
    back = load_sequence(save_sequence(seq, tmp_path / "art.npz"))
    assert back.objects["box"].joint == o.joint and back.objects["box"].part_mesh_path == o.part_mesh_path
    np.testing.assert_array_equal(back.objects["box"].articulation.numpy(), o.articulation.numpy())


def test_arctic_missing_key(tmp_path, mano_dir, models):
    path, inp = write_arctic(tmp_path, models)
    mano = inp["mano"]
    del mano["left"]["pose"]
    np.save(path, mano)
    with pytest.raises(ValueError, match=r"left\.pose") as e:
        load_raw(ArcticDataConfig(path=str(path), mano_model_dir=str(mano_dir)))
    assert str(path) in str(e.value)


def test_a_source_without_a_loader_or_with_a_bad_one_is_refused_naming_the_key():
    from omegaconf import OmegaConf

    from maniptrans.config import DataConfig
    from maniptrans.data.loaders import get_loader

    with pytest.raises(ValueError, match=r"^data.loader: missing for data 'mine'"):
        get_loader(OmegaConf.merge(OmegaConf.structured(DataConfig), {"name": "mine"}))
    with pytest.raises(ValueError, match=r"^data.loader: cannot import 'maniptrans.data.loaders.npz.load_nzp'"):
        get_loader(
            OmegaConf.merge(
                OmegaConf.structured(DataConfig), {"name": "mine", "loader": "maniptrans.data.loaders.npz.load_nzp"}
            )
        )
