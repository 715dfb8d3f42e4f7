import numpy as np
import pytest
import torch
import trimesh

from maniptrans.data.objects import (
    BPSEncoder,
    RigidObject,
    convex_parts,
    load_mesh,
    make_mesh,
    object_mesh,
    primitive_uri,
    signed_distance,
)


def test_primitive_uri_round_trip():
    mesh = object_mesh(primitive_uri("box", [0.04, 0.06, 0.1]))
    assert np.allclose(mesh.extents, [0.04, 0.06, 0.1])
    with pytest.raises(ValueError, match="bad primitive mesh reference"):
        object_mesh("primitive:box:a,b")


def test_mass_from_density_is_capped():
    small = RigidObject.from_mesh("s", make_mesh("box", [0.05, 0.05, 0.05]))
    assert np.isclose(small.mass, 200 * 0.05**3)
    big = RigidObject.from_mesh("b", make_mesh("box", [0.3, 0.3, 0.3]))
    assert big.mass == 0.5


def test_signed_distance_outside_positive():
    box = make_mesh("box", [0.1, 0.1, 0.1])
    d = signed_distance(box, np.array([[0.0, 0.0, 0.08], [0.0, 0.0, 0.04], [0.0, 0.0, 0.05]]))
    assert np.allclose(d, [0.03, -0.01, 0.0], atol=1e-6)


def test_bps_is_fixed_and_matches_brute_force():
    enc = BPSEncoder(seed=3)
    assert enc.basis.shape == (128, 3) and (enc.basis.norm(dim=-1) <= 0.2).all()
    assert torch.equal(enc.basis, BPSEncoder(seed=3).basis)
    sphere = make_mesh("sphere", [0.05])
    code = enc.encode(sphere)
    expected = (enc.basis.norm(dim=-1) - 0.05).abs()  # distance to a sphere surface
    assert code.shape == (128,) and (code - expected).abs().max() < 0.01


def test_not_a_mesh_is_reported(tmp_path):
    (tmp_path / "x.obj").write_text("this is not a mesh\n")
    with pytest.raises(ValueError, match="x.obj"):
        load_mesh(tmp_path / "x.obj")


def test_coacd_failure_falls_back_to_hull(tmp_path, monkeypatch):
    import coacd

    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path))

    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(coacd, "run_coacd", broken)
    torus = trimesh.creation.torus(0.05, 0.015, major_sections=16, minor_sections=8)
    with pytest.warns(UserWarning, match="CoACD failed"):
        hulls = convex_parts(torus)
    assert len(hulls) == 1 and hulls[0].is_convex


def test_repair_closes_a_mesh_with_a_hole(tmp_path):
    box = make_mesh("box", [0.05, 0.05, 0.05])
    holed = trimesh.Trimesh(box.vertices, box.faces[:-1])
    holed.export(tmp_path / "holed.obj")
    assert not holed.is_watertight
    assert load_mesh(tmp_path / "holed.obj").is_watertight


def test_damaged_convex_decomposition_cache_entry_is_recomputed(tmp_path, monkeypatch):
    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path))
    torus = trimesh.creation.torus(0.05, 0.015, major_sections=12, minor_sections=6)
    first = convex_parts(torus, max_hulls=4)
    (entry,) = (tmp_path / "coacd").glob("*.npz")
    entry.write_bytes(b"")  # a writer killed mid-way, or a full disk
    with pytest.warns(UserWarning, match=f"{entry.name}: damaged convex-decomposition cache entry"):
        again = convex_parts(torus, max_hulls=4)
    assert len(again) == len(first) and entry.stat().st_size > 0


def test_surface_sampling_is_quiet_and_topped_up(caplog, monkeypatch):
    """trimesh's even sampling can return fewer points and log "only got 626/1000 samples" (as some trimesh
    versions do on real meshes): the shortfall is expected and topped up, so the message is noise."""
    import logging

    from maniptrans.data.objects import surface_samples

    real = trimesh.sample.sample_surface_even

    def short(mesh, count, **kw):
        pts, faces = real(mesh, count, **kw)
        logging.getLogger("trimesh").warning("only got %d/%d samples!", 626, count)
        return pts[:626], faces[:626]

    monkeypatch.setattr(trimesh.sample, "sample_surface_even", short)
    with caplog.at_level("DEBUG"):
        pts = surface_samples(make_mesh("box", [0.05, 0.05, 0.05]), 1000)
    assert pts.shape == (1000, 3) and "samples" not in caplog.text


def test_convex_decomposition_is_quiet(tmp_path, monkeypatch, capfd):
    """CoACD logged about 20 info lines per mesh to stdout."""
    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path))
    torus = trimesh.creation.torus(0.05, 0.015, major_sections=12, minor_sections=6)
    assert len(convex_parts(torus, max_hulls=4)) > 1
    out = capfd.readouterr()
    assert "[CoACD]" not in out.out + out.err
