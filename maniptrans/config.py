"""Structured-config schemas for every config group, registered in Hydra's ConfigStore.

Each YAML in ``conf/<group>/`` starts with ``defaults: [<group>_schema, _self_]`` so that a misspelled key or
a wrong type fails when Hydra composes the config, with Hydra's message naming the key.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf

#: The 21 human hand keypoints, in the order used everywhere (REFERENCE.md section 1).
KEYPOINT_NAMES: tuple[str, ...] = (
    "wrist",
    *(
        f"{f}_{j}"
        for f in ("thumb", "index", "middle", "ring", "pinky")
        for j in ("proximal", "intermediate", "distal", "tip")
    ),
)
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "pinky")
SIDES: tuple[str, ...] = ("right", "left")


def project_root() -> Path:
    """The repository root when running from a checkout (it holds ``conf/``), else the working directory."""
    root = Path(__file__).resolve().parents[1]
    return root if (root / "conf" / "config.yaml").exists() else Path.cwd()


def conf_dir() -> Path:
    """Absolute path of the Hydra config root, so the app works from any working directory."""
    return Path(__file__).resolve().parents[1] / "conf"


# --------------------------------------------------------------------------------------------- embodiment
@dataclass
class BodyPoint:
    """A point fixed to a robot body: the body's frame origin plus a local offset (metres)."""

    body: str = MISSING
    offset: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclass
class AxisRotation:
    """A rotation by ``deg`` degrees about the frame axis ``axis`` (x, y or z)."""

    axis: str = MISSING
    deg: float = MISSING


@dataclass
class SideConfig:
    """One hand side: its URDF, the prefix of its link/joint names, and its alignment to the human wrist.

    The robot root orientation is ``R_human_wrist @ R``, with ``R`` the product of ``wrist_rotation`` in order
    (human wrist in MANO's frame: right hand fingers along -x, palm facing -y); ``wrist_translation`` is where
    the human wrist lies in the robot root frame: the root sits at ``p_wrist - R_root @ wrist_translation``.
    ``mirror_offsets`` (x, y or z) reflects the local offsets of the keypoint map and fingertips across that
    link-frame axis for this side, for mirrored hands whose offsets are declared once for the right side.
    """

    urdf: str = MISSING
    prefix: str = ""
    mirror_offsets: str | None = None
    wrist_rotation: list[AxisRotation] = field(default_factory=list)
    wrist_translation: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclass
class PDConfig:
    """Joint position-actuator gains.

    ``stiffness``/``damping`` (N m/rad, N m s/rad) apply to every joint when given; when null, each joint
    gets a critically damped loop at ``frequency`` Hz from its effective inertia at the mid pose.
    """

    stiffness: float | None = None
    damping: float | None = None
    frequency: float = 6.0
    damping_ratio: float = 1.0
    armature: float = 1e-4
    joint_damping: float = 0.0


@dataclass
class RewardGroupConfig:
    """A tracked keypoint group: reward ``weight * exp(-decay * mean distance)`` and termination threshold.

    ``threshold`` (m) is the hand-failure distance at curriculum scale 0.7 (REFERENCE.md section 6).
    """

    keypoints: list[str] = MISSING
    weight: float = MISSING
    decay: float = MISSING
    threshold: float = MISSING


def _default_groups() -> dict[str, RewardGroupConfig]:
    tips = {
        "thumb": (0.9, 100.0, 0.04),
        "index": (0.8, 90.0, 0.045),
        "middle": (0.75, 80.0, 0.05),
        "ring": (0.6, 60.0, 0.06),
        "pinky": (0.6, 60.0, 0.06),
    }
    groups = {f"{f}_tip": RewardGroupConfig([f"{f}_tip"], w, d, t) for f, (w, d, t) in tips.items()}
    groups["level_1"] = RewardGroupConfig([f"{f}_proximal" for f in FINGERS], 0.5, 50.0, 0.07)
    groups["level_2"] = RewardGroupConfig(
        [f"{f}_{j}" for f in FINGERS for j in ("intermediate", "distal")], 0.3, 40.0, 0.08
    )
    return groups


@dataclass
class EmbodimentConfig:
    """A robot hand plugin (``conf/embodiment/<name>.yaml``); see README "Adding a hand".

    Body and joint names are written without the side prefix; the loader prepends ``<side>.prefix``.
    """

    name: str = MISSING
    description: str = ""
    right: SideConfig = MISSING
    left: SideConfig = MISSING
    root_body: str = MISSING
    joints: list[str] = MISSING
    pd: PDConfig = field(default_factory=PDConfig)
    keypoints: dict[str, list[BodyPoint]] = MISSING
    fingertips: dict[str, BodyPoint] = MISSING
    contact_bodies: list[str] = MISSING
    reward_groups: dict[str, RewardGroupConfig] = field(default_factory=_default_groups)
    self_collision: bool = False


# --------------------------------------------------------------------------------------------- sim
@dataclass
class FrictionConfig:
    """Sliding friction per geom class.

    MuJoCo uses the larger of two geoms' values unless priorities differ; the table has priority, so
    object-table uses ``table``. Defaults reproduce PhysX's averaging of the official values (hand 4.0,
    object 2.0, table 0.1): hand-object 3.0, object-table 1.05.
    """

    hand: float = 3.0
    object: float = 2.0
    table: float = 1.05


@dataclass
class WristConfig:
    """The floating wrist: force/torque motors in the world frame (REFERENCE.md section 3)."""

    force_gear: float = 500.0 / 60.0
    torque_gear: float = 20.0 / 60.0
    linear_damping: float = 20.0
    angular_damping: float = 20.0


@dataclass
class SimConfig:
    """Physics settings shared by every backend."""

    backend: str = "cpu"
    timestep: float = 1.0 / 120.0
    substeps: int = 2
    integrator: str = "implicitfast"
    iterations: int = 20
    cone: str = "pyramidal"
    hand_gravity: bool = False
    hand_table_contact: bool = True
    table_size: list[float] = field(default_factory=lambda: [0.6, 0.8, 0.02])
    max_hull_vertices: int = 64
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    wrist: WristConfig = field(default_factory=WristConfig)


# --------------------------------------------------------------------------------------------- stages
@dataclass
class StageConfig:
    """Fields every stage has."""

    name: str = MISSING


@dataclass
class InfoStageConfig(StageConfig):
    """``stage=info``: print the embodiment."""

    name: str = "info"
    sides: list[str] = field(default_factory=lambda: list(SIDES))


@dataclass
class ObjectConfig:
    """A rigid object: a mesh file, or a primitive ``box``/``cylinder``/``sphere`` with ``size``.

    Sizes in metres: box full extents, cylinder ``[radius, height]``, sphere ``[radius]``).
    """

    mesh: str = "box"
    size: list[float] = field(default_factory=lambda: [0.06, 0.06, 0.10])
    pos: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.05])
    mass: float | None = None


@dataclass
class ViewStageConfig(StageConfig):
    """``stage=view``: render the scene offscreen to a PNG."""

    name: str = "view"
    sides: list[str] = field(default_factory=lambda: list(SIDES))
    objects: list[ObjectConfig] = field(default_factory=lambda: [ObjectConfig()])
    width: int = 640
    height: int = 480
    output: str = "scene.png"


@dataclass
class AppConfig:
    """The top-level config (``conf/config.yaml``)."""

    embodiment: EmbodimentConfig = MISSING
    sim: SimConfig = MISSING
    stage: Any = MISSING
    seed: int = 0


def register_configs() -> None:
    """Register every schema in Hydra's ConfigStore (idempotent)."""
    cs = ConfigStore.instance()
    cs.store(name="maniptrans_schema", node=AppConfig)
    cs.store(group="embodiment", name="embodiment_schema", node=EmbodimentConfig)
    cs.store(group="sim", name="sim_schema", node=SimConfig)
    cs.store(group="stage", name="info_schema", node=InfoStageConfig)
    cs.store(group="stage", name="view_schema", node=ViewStageConfig)
    if not OmegaConf.has_resolver("maniptrans_root"):
        OmegaConf.register_new_resolver("maniptrans_root", lambda: str(project_root()))
