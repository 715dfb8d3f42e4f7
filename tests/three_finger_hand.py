"""A small three-finger hand (URDF text + embodiment YAML) written by tests to check the plugin path."""

from __future__ import annotations

from pathlib import Path

#: finger -> knuckle position in the palm frame (m). The palm frame is MANO's right-hand wrist frame (fingers
#: along -x, palm facing -y, index on the +z side), so the right side needs no wrist rotation; flexion is about +z,
#: curling the fingers towards the palm (-y). a: thumb, b: index, c: middle.
FINGERS = {"a": (-0.02, -0.02, 0.03), "b": (-0.06, 0.0, 0.01), "c": (-0.06, 0.0, -0.01)}


def urdf_text(name: str = "tri") -> str:
    links = [
        '<link name="palm"><inertial><origin xyz="-0.03 0 0"/><mass value="0.2"/><inertia ixx="1e-4" iyy="1e-4" '
        'izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="-0.03 0 0"/><geometry>'
        '<box size="0.06 0.02 0.05"/></geometry></collision></link>'
    ]
    joints = []
    for f, (x, y, z) in FINGERS.items():
        parent = "palm"
        for k, (origin, lo, hi) in enumerate([((x, y, z), -0.3, 1.2), ((-0.03, 0, 0), 0.0, 1.5)]):
            link = f"{f}{k + 1}"
            links.append(
                f'<link name="{link}"><inertial><origin xyz="-0.015 0 0"/><mass value="0.02"/>'
                '<inertia ixx="1e-6" iyy="2e-6" izz="2e-6" ixy="0" ixz="0" iyz="0"/></inertial><collision>'
                '<origin xyz="-0.015 0 0" rpy="0 1.5708 0"/><geometry><capsule radius="0.007" length="0.02"/>'
                "</geometry></collision></link>"
            )
            joints.append(
                f'<joint name="{f}_j{k + 1}" type="revolute"><parent link="{parent}"/><child link="{link}"/>'
                f'<origin xyz="{origin[0]} {origin[1]} {origin[2]}"/><axis xyz="0 0 1"/>'
                f'<limit lower="{lo}" upper="{hi}" effort="5" velocity="10"/></joint>'
            )
            parent = link
        links.append(f'<link name="{f}_tip"/>')
        joints.append(
            f'<joint name="{f}_tip_joint" type="fixed"><parent link="{f}2"/><child link="{f}_tip"/>'
            '<origin xyz="-0.03 0 0"/></joint>'
        )
    return f'<?xml version="1.0"?>\n<robot name="{name}_right">' + "".join(links + joints) + "</robot>\n"


def yaml_text(name: str = "tri", body_typo: bool = False, mirror_left: bool = False) -> str:
    """The hand's YAML; ``mirror_left``: the left side is the right URDF mirrored (no left URDF at all)."""
    first = "a1x" if body_typo else "a1"
    left = (
        "{mirror_of: right, mirror_axis: x, mirror_offsets: x}"  # MANO's left hand is its right one mirrored in x
        if mirror_left
        else f"{{urdf: embodiments/{name}/right.urdf, wrist_rotation: [{{axis: y, deg: 180}}]}}"
    )
    return f"""defaults:
  - embodiment_schema
  - _self_

name: {name}
right: {{urdf: embodiments/{name}/right.urdf}}
left: {left}
root_body: palm
joints: [a_j1, a_j2, b_j1, b_j2, c_j1, c_j2]
keypoints:
  wrist: [{{body: palm}}]
  thumb_proximal: [{{body: {first}}}]
  thumb_intermediate: [{{body: a2}}]
  thumb_distal: []
  thumb_tip: [{{body: a_tip}}]
  index_proximal: [{{body: b1}}]
  index_intermediate: [{{body: b2}}]
  index_distal: []
  index_tip: [{{body: b_tip}}]
  middle_proximal: [{{body: c1}}]
  middle_intermediate: [{{body: c2}}]
  middle_distal: []
  middle_tip: [{{body: c_tip}}]
  ring_proximal: []
  ring_intermediate: []
  ring_distal: []
  ring_tip: []
  pinky_proximal: []
  pinky_intermediate: []
  pinky_distal: []
  pinky_tip: []
fingertips:
  thumb: {{body: a_tip}}
  index: {{body: b_tip}}
  middle: {{body: c_tip}}
  ring: {{body: c_tip}}
  pinky: {{body: c_tip}}
contact_bodies: [a2, b2, c2, c2, c2]
reward_groups:
  ring_tip: {{weight: 0.0}}
  pinky_tip: {{weight: 0.0}}
"""


def write_hand(project: Path, name: str = "tri", body_typo: bool = False, mirror_left: bool = False) -> Path:
    """Write ``<project>/conf/embodiment/<name>.yaml`` and ``<project>/embodiments/<name>/right.urdf``.

    Returns:
        The config root ``<project>/conf``.
    """
    (project / "conf" / "embodiment").mkdir(parents=True, exist_ok=True)
    (project / "embodiments" / name).mkdir(parents=True, exist_ok=True)
    (project / "embodiments" / name / "right.urdf").write_text(urdf_text(name))
    (project / "conf" / "embodiment" / f"{name}.yaml").write_text(yaml_text(name, body_typo, mirror_left))
    return project / "conf"
