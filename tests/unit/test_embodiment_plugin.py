import pytest

from maniptrans.embodiments import EmbodimentError, list_embodiments, load_embodiment, load_embodiment_yaml
from maniptrans.sim.scene import build_scene
from tests.three_finger_hand import write_hand


def test_new_hand_from_yaml_and_urdf_only(tmp_path):
    conf = write_hand(tmp_path)
    assert "tri" in list_embodiments([conf])
    emb = load_embodiment("tri", [conf])
    hand = emb.hand("right")
    assert hand.num_joints == 6
    assert hand.keypoint_mask.sum() == 10
    scene = build_scene(emb, ("right", "left"))
    assert scene.model.nu == 2 * (6 + 6)


def test_misspelled_body_names_file_key_and_body(tmp_path):
    conf = write_hand(tmp_path, body_typo=True)
    yaml = conf / "embodiment" / "tri.yaml"
    with pytest.raises(EmbodimentError) as err:
        load_embodiment_yaml(yaml)
    msg = str(err.value)
    assert str(yaml) in msg
    assert "keypoints.thumb_proximal[0].body" in msg
    assert "'a1x'" in msg and "did you mean 'a1'" in msg


def test_unknown_key_and_wrong_type_name_the_file(tmp_path):
    conf = write_hand(tmp_path)
    yaml = conf / "embodiment" / "tri.yaml"
    yaml.write_text(yaml.read_text().replace("root_body: palm", "root_bdy: palm"))
    with pytest.raises(EmbodimentError, match="root_bdy") as err:
        load_embodiment_yaml(yaml)
    assert str(yaml) in str(err.value)
    yaml.write_text(yaml.read_text().replace("root_bdy: palm", "root_body: palm\nself_collision: maybe"))
    with pytest.raises(EmbodimentError, match="self_collision"):
        load_embodiment_yaml(yaml)


def test_missing_urdf_lists_where_it_looked(tmp_path):
    conf = write_hand(tmp_path)
    (tmp_path / "embodiments" / "tri" / "right.urdf").unlink()
    with pytest.raises(EmbodimentError, match=r"right\.urdf.*not found; looked in"):
        load_embodiment_yaml(conf / "embodiment" / "tri.yaml")


def test_undeclared_movable_joint_is_reported(tmp_path):
    conf = write_hand(tmp_path)
    yaml = conf / "embodiment" / "tri.yaml"
    yaml.write_text(yaml.read_text().replace("joints: [a_j1, a_j2,", "joints: [a_j1,"))
    with pytest.raises(EmbodimentError, match="movable joint 'a_j2'"):
        load_embodiment_yaml(yaml)


def test_duplicate_registry_names_raise(tmp_path):
    conf = write_hand(tmp_path, name="shadow")
    with pytest.raises(ValueError, match="defined twice"):
        list_embodiments([conf])


def test_licence_files_name_every_bundled_hand():
    """The project licence and a NOTICE that names each bundled hand model's source and licence."""
    from maniptrans.config import project_root

    root = project_root()
    assert "Apache License" in (root / "LICENSE").read_text() and "Version 2.0" in (root / "LICENSE").read_text()
    notice = (root / "NOTICE").read_text()
    hands = sorted(p.parent.name for p in (root / "embodiments").glob("*/right.urdf"))
    assert hands, "no bundled hands found"
    for hand in hands:
        assert f"embodiments/{hand}:" in notice, hand


@pytest.mark.parametrize("key", ["root_body", "contact_bodies"])
def test_missing_required_key_names_the_file(tmp_path, key):
    """Used to surface as a 30-line OmegaConf traceback at run time, without the file."""
    conf = write_hand(tmp_path)
    yaml = conf / "embodiment" / "tri.yaml"
    text = yaml.read_text()
    yaml.write_text("\n".join(line for line in text.splitlines() if not line.startswith(f"{key}:")) + "\n")
    with pytest.raises(EmbodimentError, match=rf"tri\.yaml: missing required key\(s\) \['{key}'\]"):
        load_embodiment_yaml(yaml)


def test_contact_body_count_is_checked_at_load(tmp_path):
    """Three entries used to pass, then crash the residual env with a reshape error."""
    conf = write_hand(tmp_path)
    yaml = conf / "embodiment" / "tri.yaml"
    yaml.write_text(yaml.read_text().replace("contact_bodies: [a2, b2, c2, c2, c2]", "contact_bodies: [a2, b2, c2]"))
    with pytest.raises(EmbodimentError, match=r"(?s)tri\.yaml.*'contact_bodies': 3 entries; expected 5"):
        load_embodiment_yaml(yaml)


def test_left_hand_mirrored_from_the_right_urdf_by_yaml_alone(tmp_path, monkeypatch):
    """``left: {mirror_of: right, mirror_axis: x}``: no left URDF and no Python; the left hand is the right one
    reflected (same joint angles, reflected keypoints), with the right one's masses."""
    import torch

    monkeypatch.setenv("MANIPTRANS_CACHE", str(tmp_path / "cache"))
    conf = write_hand(tmp_path, mirror_left=True)
    assert not (tmp_path / "embodiments" / "tri" / "left.urdf").exists()
    emb = load_embodiment("tri", [conf])
    right, left = emb.hand("right"), emb.hand("left")
    assert left.urdf_path.parent.parent == tmp_path / "cache" / "mirrored_hands"
    q = right.joint_limits.mean(-1)[None]
    kr, kl = right.keypoints(q)[0], left.keypoints(q)[0]
    mask = right.keypoint_mask
    assert torch.allclose(kl[mask], kr[mask] * torch.tensor([-1.0, 1.0, 1.0]), atol=1e-6)
    assert abs(left.mass - right.mass) < 1e-9
    build_scene(emb, ("right", "left"))  # both compile together


def test_mirror_of_needs_the_other_side(tmp_path):
    conf = write_hand(tmp_path, mirror_left=True)
    yaml = conf / "embodiment" / "tri.yaml"
    yaml.write_text(yaml.read_text().replace("mirror_of: right", "mirror_of: left"))
    with pytest.raises(EmbodimentError, match=r"tri\.yaml: key 'left.mirror_of': expected the other side"):
        load_embodiment_yaml(yaml)
